// Rigid bodies with one rotational degree of freedom about a hinge axis (the leaflets of a
// mechanical valve, thesis 5.2): I theta'' + c theta' + k (theta - theta_r) = M_fluid, integrated
// with the trapezoidal rule, with inelastic stops at the minimum and maximum angle.
#ifndef valvefsi_fsi_rigid_bodies_h
#define valvefsi_fsi_rigid_bodies_h

#include <valvefsi/fsi/fsi_parameters.h>
#include <valvefsi/fsi/structure.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

namespace valvefsi
{
  namespace fsi
  {
    /**
     * The interface state of body b is (theta_b, dt omega_b) at the end of the step (both in
     * radians, so that one tolerance fits both). A solve takes the fluid's torque M^{n+1}
     * about the hinge at the current iterate and integrates
     *   omega^{n+1} = omega^n + dt / (2 I) (M^n + M^{n+1} - c (omega^n + omega^{n+1})
     *                                        - k (theta^n + theta^{n+1} - 2 theta_r)),
     *   theta^{n+1} = theta^n + dt / 2 (omega^n + omega^{n+1}),
     * (linear in omega^{n+1}); an angle past a stop is set to the stop with omega = 0.
     */
    template <int dim>
    class RigidBodies : public Structure<dim>
    {
    public:
      explicit RigidBodies(const std::vector<RigidBodyParameters> &bodies);

      void
      initialize(immersed::ImmersedBoundaries<dim> &surfaces, double t0) override;
      void
      prepare_step(double dt) override;
      Eigen::VectorXd
      predictor() const override;
      void
      apply(const Eigen::VectorXd &x, immersed::ImmersedBoundaries<dim> &surfaces) override;
      /// Angles clamped to the stops; a body on a stop is at rest.
      void
      project(Eigen::VectorXd &x) const override;
      Eigen::VectorXd
      solve(const immersed::ImmersedBoundaries<dim> &surfaces) override;
      void
      accept_step() override;
      void
      abandon_step() override;
      void
      place(immersed::ImmersedBoundaries<dim> &surfaces) const override;
      std::string
      description() const override;
      std::vector<std::string>
      columns() const override;
      void
      add_values(std::vector<double> &row) const override;
      StructureEnergy
      energy() const override;
      void
      save(std::ostream &out) const override;
      void
      load(std::istream &in) override;

      unsigned int
      n_bodies() const
      {
        return bodies.size();
      }
      double
      angle(const unsigned int b) const
      {
        return state[b].theta;
      }
      double
      angular_velocity(const unsigned int b) const
      {
        return state[b].omega;
      }
      /// Fluid torque about the hinge axis at the accepted state.
      double
      torque(const unsigned int b) const
      {
        return state[b].torque;
      }

    private:
      struct State
      {
        double theta = 0, omega = 0, torque = 0;
        bool   at_stop = false;
      };
      /// Torque of the fluid about body @p b's hinge axis from the point tractions.
      double
      fluid_torque(unsigned int b, const immersed::ImmersedBoundaries<dim> &surfaces) const;
      /// Surfaces at the angles and angular velocities @p s.
      void
      place(const std::vector<State> &s, immersed::ImmersedBoundaries<dim> &surfaces) const;
      /// Positions of surface vertices turned by @p angle about the hinge.
      void
      configuration(unsigned int                           b,
                    double                                 theta,
                    double                                 omega,
                    const std::vector<dealii::Point<dim>> &reference,
                    std::vector<dealii::Point<dim>>       &x,
                    std::vector<dealii::Tensor<1, dim>>   &v) const;

      std::vector<RigidBodyParameters> bodies;
      std::vector<unsigned int>        surface_index;
      std::vector<State>               state, trial;
      std::vector<bool>                latched;       // held on a stop for this step
      std::vector<unsigned int>        hits;          // iterates of this step beyond a stop
      std::vector<double>              latched_angle; // ... that stop
      double                           dt         = 0;
      double                           fluid_work = 0, dissipation = 0;
      double                           trial_work = 0, trial_dissipation = 0;
    };
  } // namespace fsi
} // namespace valvefsi

#endif
