// Contact responses between and within shells (thesis 2.3 and eq. 3.6), on top of the
// node-to-triangle detection.
#ifndef valvefsi_contact_response_h
#define valvefsi_contact_response_h

#include <valvefsi/core/checkpoint.h>
#include <valvefsi/core/registry.h>

#include <valvefsi/contact/contact_bodies.h>
#include <valvefsi/contact/detection.h>
#include <valvefsi/shell/step_coupling.h>

#include <Eigen/Sparse>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace contact
  {
    struct ContactSettings
    {
      bool self_contact = false;
      /// Search distance of the detection; penetrations deeper than this are not seen.
      double search_distance = 0.;
      /// outer: a node contacts a triangle from the side its normal points to (the thesis);
      /// both: from the side where the node was at the start of the step (two-sided shells).
      bool two_sided = true;
      /// A node counts as touching (statistics, analysis::coaptation_area) within this
      /// distance.
      double touch_distance = 0.;
      double restitution    = 0.; // e
      /// shift: triangle vertices receive the change of the normal velocity of B (conserves
      /// kinetic energy for e = 1); equal: they all take B's new velocity (thesis eq. 2.40).
      bool   equal_velocities  = false;
      double penalty_stiffness = 0.; // k of eq. 3.6 (N/m)
    };

    /// Contact statistics of one step.
    struct ContactStatistics
    {
      unsigned int candidates            = 0;  // pairs returned by the detection
      unsigned int active                = 0;  // nodes in contact (penetrating or touching)
      unsigned int corrected             = 0;  // nodes projected (restitution) this step
      double       max_penetration       = 0.; // deepest penetration before the response (>= 0)
      double       max_penetration_after = 0.; // after it
      unsigned int held          = 0;  // resting contacts held for the next step (restitution)
      double       energy_change = 0.; // kinetic energy change by the response
      unsigned int predicted     = 0;  // impacts exchanged before the step
      /// Per node of the contact surfaces: within the touch distance of a watched triangle
      /// after the response (the coaptation, analysis/coaptation.h).
      std::vector<char> touching;
      /// The node positions after the response (only if a node touches).
      std::vector<Eigen::Vector3d> positions;
    };

    /**
     * A contact response, registered by name: the shell::StepCoupling of the contact module.
     * A step of the shell stepper (shell::ShellDynamics) calls begin_step() with the state at
     * t_n (pairs and sides), add_forces() inside every Newton iteration (penalty forces and
     * their tangent), and end_step() after convergence (projection and momentum exchange of
     * the restitution model; statistics for all, see statistics()).
     */
    class ContactResponse : public shell::StepCoupling
    {
    public:
      void
      initialize(const ContactBodies &bodies, const ContactSettings &settings);

      /// Pairs within the search distance at the start of the step and their sides.
      void
      begin_step(const Eigen::VectorXd &u_old, const Eigen::VectorXd &external_force) override;

      /// After begin_step(): responses that act before the step (velocities of impacts
      /// predicted within it). Returns true if v was changed. Default: none.
      bool
      predict(const Eigen::VectorXd &, Eigen::VectorXd &, const Eigen::VectorXd &, double) override
      {
        return false;
      }

      /// After a converged Newton solve of the step: may change the pairs that act in it
      /// (penalty: a node that ended behind another watched triangle than its own); returns
      /// true if it did, and the solver then solves the step again. Default: no change.
      bool
      revise(const Eigen::VectorXd &) override
      {
        return false;
      }

      /// Does the response hold contacts with constraints in the Newton solve (restitution
      /// with resting contacts)? Then the solver calls constraints() and take_multipliers().
      bool
      has_constraints() const override
      {
        return false;
      }

      /// The held gaps converge to 0.1 % of the touch distance.
      double
      constraint_tolerance() const override
      {
        return 1e-3 * settings.touch_distance;
      }

      /// The equality constraints of the step at displacements u (gaps held at zero).
      void
      constraints(const Eigen::VectorXd &, std::vector<shell::StepConstraint> &rows) override
      {
        rows.clear();
      }

      /// The values alone of constraints() at u (no gradients, no curvature).
      void
      constraint_values(const Eigen::VectorXd &, std::vector<double> &values) override
      {
        values.clear();
      }

      /// Multipliers (contact forces, N) of the constraints at the converged Newton solve.
      void
      take_multipliers(const std::vector<double> &) override
      {}

      /// Penalty forces and tangent (default: none).
      void
      add_forces(const Eigen::VectorXd               &u,
                 Eigen::VectorXd                     &residual,
                 std::vector<Eigen::Triplet<double>> *triplets) override;

      /// After the step: responses that act on the converged state (default: none), then the
      /// statistics (statistics()). Returns true if u, v or a were changed.
      bool
      end_step(Eigen::VectorXd &u, Eigen::VectorXd &v, Eigen::VectorXd &a) override;

      /// Statistics of the last end_step().
      const ContactStatistics &
      statistics() const
      {
        return step_statistics;
      }
      /// Deepest penetrations before and after the response over all end_step() calls.
      double
      max_penetration_before() const
      {
        return max_penetration_seen[0];
      }
      double
      max_penetration_after() const
      {
        return max_penetration_seen[1];
      }
      /// Statistics and maxima of a run being continued (they are kept in the problem's
      /// checkpoint).
      void
      set_statistics(const ContactStatistics &last, double max_before, double max_after)
      {
        step_statistics         = last;
        max_penetration_seen[0] = max_before;
        max_penetration_seen[1] = max_after;
      }

      /// The search distance: pairs are watched from the start of the step.
      double
      watch_distance() const override
      {
        return settings.search_distance;
      }

      /// Should the solver recompute accelerations from the equation of motion after
      /// end_step() changed the displacements?
      bool
      needs_consistent_acceleration() const override
      {
        return false;
      }

      /// Potential energy stored in the contact forces (penalty; 0 otherwise).
      double
      stored_energy() const override
      {
        return 0.;
      }

      /// Energy the model has put into the contact forces since the last call without work of
      /// any force (penalty: F0 = |F_ext| is taken anew at each step start, pairs are chosen
      /// anew, and revised pairs act from the start of their step; the stored energy at the
      /// same positions changes by this much). Called once per accepted step.
      double
      take_energy_jump() override
      {
        return 0.;
      }

      /// Does a pair watched at the last step keep its side (rather than take the sign of
      /// its distance at the start of this step)?
      virtual bool
      keeps_sides() const
      {
        return false;
      }

      /// Checkpoint of what carries from step to step (the sides of watched pairs, the step
      /// count and the response's own state); load() expects the same bodies, and takes the
      /// response's own state only if @p own_state (the checkpoint is of this response).
      void
      save(CheckpointWriter &out) const override;
      void
      load(CheckpointReader &in, bool own_state) override;

    protected:
      /// The response's own part of a checkpoint (default: none).
      virtual void
      save_state(CheckpointWriter &) const
      {}
      virtual void
      load_state(CheckpointReader &)
      {}

      virtual bool
      correct(Eigen::VectorXd &u, Eigen::VectorXd &v, Eigen::VectorXd &a, ContactStatistics &stats);

      /// A node-triangle pair of the step with the side the node comes from.
      struct Pair
      {
        int    node, triangle;
        double side; // +1: node in front of the triangle (normal side), -1: behind
      };
      /// Signed distance (along side * normal) of node to the plane of the triangle, the
      /// barycentric weights of its projection and the unit normal, at positions x.
      bool
      measure(const Pair                         &p,
              const std::vector<Eigen::Vector3d> &x,
              double                             &d,
              double                              w[3],
              Eigen::Vector3d                    &n) const;
      /// Per global dof of the control vertices of nodes[0..3] (a node and its triangle's
      /// vertices) the weight of that dof in sum_i g_i x_i (g = 1, -w_1, -w_2, -w_3 for the
      /// gap), in order of appearance: the coefficients of a pair's force and tangent.
      void
      gap_coefficients(const int                            nodes[4],
                       const double                         g[4],
                       std::vector<std::pair<int, double>> &coefficient) const;
      /// Depth behind a plane that counts for the revision of the penalty pairs (0.2 % of the
      /// search distance): a pair deeper by more than this than the node's own is added.
      double
      depth_margin() const
      {
        return 2e-3 * settings.search_distance;
      }
      /// Is this (node, triangle) candidate admissible (self-contact filters)?
      bool
      admissible(const Candidate &c) const;

      ContactBodies                         b;
      ContactSettings                       settings;
      std::vector<Pair>                     pairs;
      std::vector<double>                   nodal_external; // |F_ext| per node at the step start
      Eigen::VectorXd                       external_force; // F_ext at the step start (global)
      std::map<std::pair<int, int>, double> last_side;
      std::vector<Eigen::Vector3d>          x_old;
      unsigned int                          step_count = 0; // begin_step() calls so far
      ContactStatistics                     step_statistics;
      double                                max_penetration_seen[2] = {0., 0.};
    };

    using ContactResponseRegistry = Registry<ContactResponse>;
  } // namespace contact
} // namespace valvefsi

#define VALVEFSI_REGISTER_CONTACT_RESPONSE(classname, name, description) \
  VALVEFSI_REGISTER(::valvefsi::contact::ContactResponse, classname, name, description)

#endif
