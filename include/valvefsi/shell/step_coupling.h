// What acts on the shells within a time step besides their own loads: the lifecycle of a step
// that the shell stepper calls (contact responses implement it).
#ifndef valvefsi_shell_step_coupling_h
#define valvefsi_shell_step_coupling_h

#include <valvefsi/core/checkpoint.h>

#include <valvefsi/shell/step_constraint.h>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include <vector>

namespace valvefsi
{
  namespace shell
  {
    /**
     * Forces, constraints and state changes that act on the bodies of a ShellDynamics step
     * from outside the shell models (today the contact responses of the contact module; a
     * dead-load fluid traction fits too). ShellDynamics calls, per step attempt:
     *
     * - prepare_step(): begin_step() with the state and the load vector at t_n, then
     *   predict() (a response that acts before the step may change the velocities);
     * - solve_step(): every Newton iteration adds add_forces() (forces and their tangent, the
     *   penalty contact of thesis eq. 3.6) and, if has_constraints(), solves with the
     *   equality constraints() held to constraint_tolerance() (Lagrange multipliers); after
     *   a converged solve take_multipliers() and revise(), which may ask for the step to be
     *   solved again with revised pairs;
     * - accept_step(): end_step() on the converged state (projections, momentum exchange),
     *   then take_energy_jump(); stored_energy() enters the energy balance.
     *
     * A step attempt that is cut (Newton failure, travel limit) is abandoned after
     * solve_step(): the next attempt starts with begin_step() again. watch_distance() bounds the
     * travel of a vertex per step (0: no bound). save() / load() carry what passes from step to
     * step into a checkpoint.
     *
     * This interface lives in shell/ so that the shell stepper knows nothing of the contact
     * module; it replaces the separate CouplingForces / StepConstraints closures the problem
     * used to build around the contact response.
     */
    class StepCoupling
    {
    public:
      virtual ~StepCoupling() = default;

      /// Start of a step attempt from displacements @p u_old at t_n, where the bodies' loads
      /// are @p external_force (global numbering).
      virtual void
      begin_step(const Eigen::VectorXd &u_old, const Eigen::VectorXd &external_force) = 0;

      /// After begin_step(): act before the step of size @p dt (may change @p v). Returns
      /// true if it did. Default: nothing.
      virtual bool
      predict(const Eigen::VectorXd &u, Eigen::VectorXd &v, const Eigen::VectorXd &a, double dt)
      {
        (void)u;
        (void)v;
        (void)a;
        (void)dt;
        return false;
      }

      /// Add the coupling forces F(u) to the residual R = M a + C v + F_int - F_ext + F and,
      /// when @p triplets is given, dF/du to the tangent (global numbering). Default: none.
      virtual void
      add_forces(const Eigen::VectorXd               &u,
                 Eigen::VectorXd                     &residual,
                 std::vector<Eigen::Triplet<double>> *triplets)
      {
        (void)u;
        (void)residual;
        (void)triplets;
      }

      /// Does the coupling hold equality constraints in the Newton solve? It must give the
      /// same answer for the life of the object (the stepper asks once).
      virtual bool
      has_constraints() const
      {
        return false;
      }

      /// Largest |g| accepted at convergence of a constrained step.
      virtual double
      constraint_tolerance() const
      {
        return 0.;
      }

      /// The equality constraints of the step at displacements u (the same set, in the same
      /// order, at every Newton iteration of a solve).
      virtual void
      constraints(const Eigen::VectorXd &u, std::vector<StepConstraint> &rows)
      {
        (void)u;
        rows.clear();
      }

      /// The values alone of constraints() at u (no gradients, no curvature).
      virtual void
      constraint_values(const Eigen::VectorXd &u, std::vector<double> &values)
      {
        (void)u;
        values.clear();
      }

      /// Multipliers (forces, N) of the constraints at the converged Newton solve.
      virtual void
      take_multipliers(const std::vector<double> &multipliers)
      {
        (void)multipliers;
      }

      /// After a converged solve: may change what acts in the step; returns true if it did,
      /// and the stepper then solves the step again from its start. Default: no change.
      virtual bool
      revise(const Eigen::VectorXd &u)
      {
        (void)u;
        return false;
      }

      /// On the accepted state: may change u, v and a (returns true if it did).
      virtual bool
      end_step(Eigen::VectorXd &u, Eigen::VectorXd &v, Eigen::VectorXd &a) = 0;

      /// Should the stepper recompute accelerations from the equation of motion after
      /// end_step() changed the displacements?
      virtual bool
      needs_consistent_acceleration() const
      {
        return false;
      }

      /// Potential energy stored in the coupling forces.
      virtual double
      stored_energy() const
      {
        return 0.;
      }

      /// Energy put into the coupling without work of any force since the last call (counted
      /// as the coupling's work); called once per accepted step.
      virtual double
      take_energy_jump()
      {
        return 0.;
      }

      /// Largest distance a vertex may travel in one step for the coupling to see everything
      /// (the contact search distance; 0: no bound).
      virtual double
      watch_distance() const
      {
        return 0.;
      }

      /// Checkpoint of what carries from step to step; load() takes the coupling's own state
      /// only if @p own_state (the checkpoint was written by the same kind of coupling).
      virtual void
      save(CheckpointWriter &out) const = 0;
      virtual void
      load(CheckpointReader &in, bool own_state) = 0;
    };
  } // namespace shell
} // namespace valvefsi

#endif
