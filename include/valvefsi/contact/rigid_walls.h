// Rigid walls the shells cannot pass: analytic obstacles (a plane, the inside or outside of a
// circular cylinder) acting on the contact nodes by a penalty, next to the contact response.
#ifndef valvefsi_contact_rigid_walls_h
#define valvefsi_contact_rigid_walls_h

#include <valvefsi/contact/contact_bodies.h>
#include <valvefsi/shell/step_coupling.h>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace valvefsi
{
  namespace contact
  {
    /// One wall of `subsection contact/wall`.
    struct WallSettings
    {
      /// none | plane | cylinder inside (nodes held inside, a vessel wall) | cylinder outside
      /// (nodes held outside, a rod).
      std::string     shape = "none";
      Eigen::Vector3d point = Eigen::Vector3d::Zero();
      /// Plane: the normal pointing to the free side; cylinder: its axis.
      Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
      double          radius    = 0.; // cylinder radius (m)
      /// Penalty per unit area and unit penetration (Pa/m): a node of lumped area A behind
      /// the wall by g is pushed out by k A g.
      double stiffness = 0.;
      /// The wall acts this far in front of its surface (m; e.g. to keep an immersed shell a
      /// fluid cell away from a no-slip wall).
      double clearance = 0.;
      /// Nodes are the limit points of the control vertices (else the control vertices).
      bool limit_surface = true;

      bool
      active() const
      {
        return shape != "none";
      }
    };

    /// Declare `subsection wall` (inside `subsection contact`).
    void
    declare_wall_parameters(dealii::ParameterHandler &prm);
    /// Parse it (inside `subsection contact`); throws InputError naming the entry.
    WallSettings
    parse_wall_parameters(dealii::ParameterHandler &prm);

    /**
     * The penalty of a rigid wall on the contact nodes, wrapped around the contact response of
     * the step (which may be absent): a node whose position x is behind the wall's active
     * surface by g(x) > 0 stores the energy k A g^2 / 2 and feels the force -k A g grad g, with
     * the tangent k A (grad g grad g^T + g Hess g), spread to the control vertices of its
     * stencil (for limit points, the Loop limit weights). The plane and cylinder gaps are
     * smooth, so the force is continuous in the displacements and Newton converges as for a
     * spring that switches on at g = 0. Everything else of the step lifecycle is forwarded to
     * the inner coupling; the walls themselves have no state between steps (their stored
     * energy follows from the displacements, set_displacement() after a restart).
     */
    class RigidWalls : public shell::StepCoupling
    {
    public:
      /// @p bodies: the contact nodes (their stencils, lumped areas and fixed flags); nodes
      /// whose own vertex is prescribed are left out. @p inner: the contact response (not
      /// owned; may be nullptr).
      RigidWalls(const WallSettings &settings, ContactBodies bodies, shell::StepCoupling *inner);

      /// Gap of a position: > 0 behind the active surface (penetrating); its gradient and
      /// Hessian in x.
      double
      gap(const Eigen::Vector3d &x, Eigen::Vector3d &gradient, Eigen::Matrix3d &hessian) const;

      /// Stored energy and statistics at displacements u.
      void
      set_displacement(const Eigen::VectorXd &u);

      struct Statistics
      {
        unsigned int active          = 0;  // nodes behind the active surface
        double       max_penetration = 0.; // deepest of them (m)
        double       stored          = 0.; // energy of the penalty (J)
      };
      /// At the last accepted state (or set_displacement()).
      const Statistics &
      statistics() const
      {
        return stats;
      }
      /// Deepest penetration over all accepted states.
      double
      max_penetration_seen() const
      {
        return deepest;
      }
      void
      set_max_penetration_seen(const double d)
      {
        deepest = d;
      }
      unsigned int
      n_nodes() const
      {
        return nodes.size();
      }
      /// "plane through (..) with normal (..), k = .., clearance .., N nodes".
      std::string
      description() const;

      // shell::StepCoupling, forwarded to the inner coupling where it has one
      void
      begin_step(const Eigen::VectorXd &u_old, const Eigen::VectorXd &external_force) override;
      bool
      predict(const Eigen::VectorXd &u,
              Eigen::VectorXd       &v,
              const Eigen::VectorXd &a,
              double                 dt) override;
      void
      add_forces(const Eigen::VectorXd               &u,
                 Eigen::VectorXd                     &residual,
                 std::vector<Eigen::Triplet<double>> *triplets) override;
      bool
      has_constraints() const override;
      double
      constraint_tolerance() const override;
      void
      constraints(const Eigen::VectorXd &u, std::vector<shell::StepConstraint> &rows) override;
      void
      constraint_values(const Eigen::VectorXd &u, std::vector<double> &values) override;
      void
      take_multipliers(const std::vector<double> &multipliers) override;
      bool
      revise(const Eigen::VectorXd &u) override;
      bool
      end_step(Eigen::VectorXd &u, Eigen::VectorXd &v, Eigen::VectorXd &a) override;
      bool
      needs_consistent_acceleration() const override;
      double
      stored_energy() const override;
      double
      take_energy_jump() override;
      double
      watch_distance() const override;
      void
      save(CheckpointWriter &out) const override;
      void
      load(CheckpointReader &in, bool own_state) override;

    private:
      /// The energy, and with @p residual / @p triplets its gradient and Hessian, at u.
      double
      evaluate(const Eigen::VectorXd               &u,
               Eigen::VectorXd                     *residual,
               std::vector<Eigen::Triplet<double>> *triplets,
               Statistics                          *statistics) const;

      enum class Shape
      {
        plane,
        cylinder_inside,
        cylinder_outside
      };
      WallSettings         settings;
      Shape                shape; // settings.shape, parsed once (gap() runs per node)
      Eigen::Vector3d      unit;  // normalised direction
      ContactBodies        bodies;
      std::vector<int>     nodes; // the nodes the wall acts on
      shell::StepCoupling *inner;
      Statistics           stats;
      double               deepest = 0.;
    };
    /// The walls of @p settings on the contact nodes of @p models (nullptr for shape none),
    /// wrapped around @p inner (may be nullptr); the stepper's coupling is then the walls.
    std::unique_ptr<RigidWalls>
    make_rigid_walls(const WallSettings                           &settings,
                     const std::vector<const shell::ShellModel *> &models,
                     const std::vector<std::string>               &body_names,
                     const shell::NewmarkSolver                   &solver,
                     shell::StepCoupling                          *inner);
  } // namespace contact
} // namespace valvefsi

#endif
