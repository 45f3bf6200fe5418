// The time stepper of one or more shells: Newmark / generalized-alpha steps with a coupling,
// step halving, a travel limit and the energy account.
#ifndef valvefsi_shell_shell_dynamics_h
#define valvefsi_shell_shell_dynamics_h

#include <valvefsi/core/checkpoint.h>

#include <valvefsi/shell/newmark.h>
#include <valvefsi/shell/step_coupling.h>

#include <functional>
#include <ostream>
#include <vector>

namespace valvefsi
{
  namespace shell
  {
    struct ShellDynamicsSettings
    {
      NewmarkSettings newmark;
      /// A step whose Newton iteration fails is done as two halves, at most this deep.
      unsigned int max_cuts = 4;
      /// A converged step in which a vertex with mass moved further than this fraction of the
      /// coupling's watch_distance() is done as two halves (0: no limit, a warning only).
      double max_travel = 0.5;
      /// Solves of one step with revised coupling pairs (StepCoupling::revise()).
      unsigned int max_revisions = 4;
      /// A repeated solve_step() of the same step starts Newton from the last solution
      /// (instead of the Newmark predictor): a coupling iteration changes the forces little.
      bool warm_start = false;
      /// When Newton fails in solve_step(), try again from the other initial states (the
      /// Taylor predictor after a failed warm start, then the start of the step) before giving
      /// up. For callers that cannot cut the step (max_cuts = 0: a coupling owns it).
      bool retry_other_initial_states = false;
      /// Are the coupling's pairs revised (StepCoupling::revise()) in every solve_step() of a
      /// step, or only in the first? A partitioned FSI iteration repeats the solve with new
      /// forces; a contact set that changes between those solves makes the coupled map jump
      /// and gives it a memory of earlier iterations. With false the
      /// later solves keep the set the first one ended with; what then penetrates is
      /// corrected at the end of the step (StepCoupling::end_step()).
      bool revise_in_repeated_solves = true;
    };

    /**
     * Sums of the energy balance since t = 0: the bodies' kinetic and strain energy plus the
     * energy stored in the coupling, minus the work of the loads and of the external nodal
     * forces, plus the work of the dampers, stays at its initial value (within the scheme's
     * drift). The work of the coupling counts the energy it put in without a force in the
     * balance (projections, momentum exchange, pairs chosen anew).
     */
    struct EnergyAccount
    {
      double kinetic = 0., strain = 0., stored = 0.; // at the current state
      /// Trapezoidal sums over the steps, e.g. 1/2 (F_n + F_{n+1}) . (u_{n+1} - u_n).
      double external_work       = 0.; // of the bodies' loads lambda F_ext
      double external_force_work = 0.; // of the external nodal forces of solve_step()
      double damping_work        = 0.;
      double coupling_work       = 0.;

      double
      total() const
      {
        return kinetic + strain + stored - external_work - external_force_work + damping_work;
      }
    };

    /// Counters of the step control since t = 0.
    struct StepCounters
    {
      unsigned int cuts            = 0; // halvings after a Newton failure
      unsigned int travel_cuts     = 0; // halvings for the travel limit
      unsigned int revisions       = 0; // solves repeated with revised coupling pairs
      unsigned int newton_restarts = 0; // Newton tried again from another initial state
    };

    /**
     * Dynamics of one or more shells in time (thesis 2.2.2): lumped masses and dampers,
     * Newmark's method or generalized-alpha (NewmarkSolver) with an optional StepCoupling
     * (contact). One step is split as in ExaDG's structure solver:
     *
     * - prepare_step(dt): keeps the state at t_n, lets the coupling begin the step;
     * - solve_step(f): the implicit solve from the prepared state, with external nodal forces f
     *   (acting on the bodies, global numbering; dead over the step). It can be repeated (a
     *   partitioned coupling iteration) and does not commit: two calls with the same f give
     *   the same state bit for bit, as long as the coupling's revise() changes nothing;
     * - accept_step(): the coupling's end of step, the energy sums, t += dt.
     *
     * advance(dt) composes them: a step whose solve fails is done as two halves (up to
     * max_cuts deep), and so is a step in which a vertex travelled further than max_travel
     * times the coupling's watch distance.
     */
    class ShellDynamics
    {
    public:
      /// @p mass and @p damping per control vertex of each body; @p load_curve is lambda(t),
      /// the factor on the bodies' loads and prescribed displacements.
      ShellDynamics(std::vector<ShellModel *>     bodies,
                    std::vector<Eigen::VectorXd>  vertex_mass,
                    std::vector<Eigen::VectorXd>  vertex_damping,
                    const ShellDynamicsSettings  &settings,
                    std::function<double(double)> load_curve);

      /// The coupling of the steps (not owned; nullptr: none). Set before initialize().
      void
      set_coupling(StepCoupling *coupling);

      /// Where warnings go and, if @p newton is given, every Newton residual.
      void
      set_log(std::ostream *warnings, std::ostream *newton = nullptr);

      /// Start at time @p t0 from @p s: the accelerations are made consistent with the
      /// equation of motion (with the external nodal forces @p external_forces acting at t0,
      /// if given; they also start the trapezoidal sum of their work), the energy sums and
      /// counters start at zero.
      void
      initialize(const DynamicState    &s,
                 double                 t0              = 0.,
                 const Eigen::VectorXd *external_forces = nullptr);

      /// Step of size @p dt from the current state (see the class documentation); returns
      /// the Newton iterations of all its solves. Throws SolverError when a step fails
      /// max_cuts deep (the state is then that of the start of the failed sub-step).
      unsigned int
      advance(double dt, const Eigen::VectorXd *external_forces = nullptr);

      /// Begin a step of size @p dt from the current state.
      void
      prepare_step(double dt);
      /// Solve the prepared step with external nodal forces @p external_forces (nullptr:
      /// none); returns false if Newton's method failed (the state is then the prepared one).
      /// The state afterwards is the step's trial state; repeatable, commits nothing.
      bool
      solve_step(const Eigen::VectorXd *external_forces = nullptr);
      /// Commit the solved step (throws SolverError if the state is not finite, after the
      /// coupling's end of step, as advance() does).
      void
      accept_step();
      /// Back to the start of the prepared step (a failed or abandoned coupling step); the
      /// work of the attempt's predictions and constraint forces stays in the sums, as it
      /// always has.
      void
      abandon_step();

      /// Newton iterations, residual and multipliers of the last solve.
      const NewmarkSolver::StepReport &
      last_report() const
      {
        return report;
      }
      /// Largest displacement of a vertex with mass in the last solve.
      double
      last_travel() const
      {
        return travel;
      }

      double
      time() const
      {
        return t;
      }
      /// Accepted steps of advance() (sub-steps not counted) and of accept_step() outside it.
      unsigned int
      step_number() const
      {
        return n_steps;
      }
      const DynamicState &
      state() const
      {
        return s;
      }
      const Eigen::VectorXd &
      displacement() const
      {
        return s.u;
      }
      const Eigen::VectorXd &
      velocity() const
      {
        return s.v;
      }
      const Eigen::VectorXd &
      acceleration() const
      {
        return s.a;
      }
      /// lambda F_ext of the bodies' loads at the current state.
      const Eigen::VectorXd &
      load_vector() const
      {
        return F_ext;
      }

      /// Trial displacement @p u of the prepared step, with velocity and acceleration from
      /// the Newmark formulas relative to the step's start (a partitioned coupling iteration
      /// that relaxes u sets it this way).
      void
      set_displacement(const Eigen::VectorXd &u);

      /// Predictor of the prepared step's displacement, u_n + dt v_n + dt^2/2 a_n (the start
      /// of the Newton iteration before prescribed values are imposed).
      Eigen::VectorXd
      extrapolated_displacement() const;

      /// The energy balance at the current state.
      EnergyAccount
      energy() const;
      const StepCounters &
      counters() const
      {
        return step_counters;
      }

      const NewmarkSolver &
      solver() const
      {
        return newmark;
      }
      const ShellDynamicsSettings &
      get_settings() const
      {
        return settings;
      }

      /**
       * The stepper's part of a shell dynamics checkpoint (format version 3): displacement,
       * velocity, acceleration, load vector and the sums of the work of the loads, the
       * dampers and the coupling. Time, step number and counters are stored where the
       * caller's format puts them (set_time_and_step(), set_counters()). load() leaves the
       * models in the loaded state.
       */
      void
      save(CheckpointWriter &out) const;
      void
      load(CheckpointReader &in);
      void
      set_time_and_step(double time, unsigned int step);
      void
      set_counters(const StepCounters &c)
      {
        step_counters = c;
      }
      /// The external nodal forces of the last accepted step and their work (not part of
      /// format version 3, which no problem with external forces writes yet).
      void
      save_external_forces(CheckpointWriter &out) const;
      void
      load_external_forces(CheckpointReader &in);

    private:
      void
      advance(double h, unsigned int depth, const Eigen::VectorXd *f, unsigned int &iterations);
      void
                                    accept_solved_step();
      NewmarkSolver                 newmark;
      ShellDynamicsSettings         settings;
      std::function<double(double)> load_curve;
      StepCoupling                 *coupling      = nullptr;
      std::ostream                 *warning_log   = nullptr;
      std::ostream                 *newton_log    = nullptr;
      bool                          warned_travel = false;

      DynamicState    s;
      Eigen::VectorXd F_ext; // lambda F_ext at the current state
      double          t       = 0.;
      unsigned int    n_steps = 0;
      EnergyAccount   sums;
      StepCounters    step_counters;
      /// External nodal forces of the last accepted step (empty: none).
      Eigen::VectorXd f_old;

      // the prepared step
      bool                      prepared = false, solved = false;
      double                    h = 0., lambda = 0., lambda_old = 0.;
      DynamicState              old, start; // at t_n; after the coupling's prediction
      Eigen::VectorXd           F_old, f_step;
      Eigen::VectorXd           warm; // the last solution of the prepared step (warm start)
      std::vector<double>       prepare_work, solve_work; // the coupling's work, in order
      NewmarkSolver::StepReport report;
      unsigned int              solve_iterations = 0, solve_revisions = 0;
      unsigned int              solves_in_step = 0; // solve_step() calls since prepare_step()
      double                    travel         = 0.;
    };
  } // namespace shell
} // namespace valvefsi

#endif
