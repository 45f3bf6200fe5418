// Implicit Newmark time integration of one or more shells with lumped mass and damping.
#ifndef valvefsi_shell_newmark_h
#define valvefsi_shell_newmark_h

#include <valvefsi/shell/shell_model.h>
#include <valvefsi/shell/solver_statistics.h>
#include <valvefsi/shell/sparse_direct.h>
#include <valvefsi/shell/step_constraint.h>

#include <functional>
#include <limits>
#include <ostream>
#include <vector>

namespace valvefsi
{
  namespace shell
  {
    struct NewmarkSettings
    {
      double beta  = 0.25; // constant average acceleration (thesis 2.2.2)
      double gamma = 0.5;
      /**
       * Generalized-alpha (Chung and Hulbert 1993): the equation of motion holds at
       * a_{n+1-alpha_m}, v_{n+1-alpha_f}, u_{n+1-alpha_f} and lambda_{n+1-alpha_f}
       * (x_{n+1-alpha} = (1 - alpha) x_{n+1} + alpha x_n). 0, 0 is Newmark's method.
       */
      double alpha_m = 0., alpha_f = 0.;
      /// Generalized-alpha with spectral radius @p rho at infinite frequency (Chung and
      /// Hulbert): alpha_m = (2 rho - 1) / (rho + 1), alpha_f = rho / (rho + 1), and the
      /// beta, gamma of second order with the least dissipation at low frequency.
      void
      set_generalized_alpha(const double rho)
      {
        alpha_m = (2. * rho - 1.) / (rho + 1.);
        alpha_f = rho / (rho + 1.);
        gamma   = 0.5 - alpha_m + alpha_f;
        beta    = 0.25 * (1. - alpha_m + alpha_f) * (1. - alpha_m + alpha_f);
      }
      unsigned int max_iterations = 20;
      /// Converged when |R| <= tolerance * max(|F_int|, |F_ext|, |M a|, |C v|).
      double tolerance = 1e-8;
      /**
       * Backtracking: a Newton update whose residual grows by more than this factor (or whose
       * assembly fails, e.g. a Fung exponent out of range) is halved, up to max_backtracks
       * times per iteration. 0 switches it off.
       */
      double       backtrack_growth = 4.;
      unsigned int max_backtracks   = 8;
      /**
       * Modified Newton: keep the factorized effective stiffness of an earlier iteration (of
       * this or an earlier call with the same dt) and only assemble residuals, as long as each
       * iteration reduces the residual by at least the factor reuse_rate and no contact terms
       * (coupling tangents, step constraints) enter. A coupled structure solves the same step
       * many times with slightly different forces: its tangent barely changes.
       */
      bool   reuse_tangent = false;
      double reuse_rate    = 0.25;
    };

    /// Global state: displacement, velocity and acceleration of all bodies, concatenated.
    struct DynamicState
    {
      Eigen::VectorXd u, v, a;
    };

    /**
     * Extra forces that couple the bodies during the Newton iterations (penalty contact): they
     * add F to the residual R = M a + C v + F_int - F_ext + F and, when @p triplets is given,
     * dF/du to the tangent (global numbering).
     */
    using CouplingForces = std::function<void(const Eigen::VectorXd               &u,
                                              Eigen::VectorXd                     &residual,
                                              std::vector<Eigen::Triplet<double>> *triplets)>;

    /**
     * Newmark's method (thesis eqs. 2.19-2.25) for M a + C v + F_int(u) + F_cnt(u) =
     * lambda(t) F_ext(u), M and C diagonal (lumped: equal shares of the adjacent elements). The
     * unknown of each step is u^{n+1}; a^{n+1} and v^{n+1} follow from the Newmark formulas, and
     * Newton's method with the exact shell tangent plus M/(beta dt^2) + gamma C/(beta dt) solves
     * the step. With beta = 1/4, gamma = 1/2 the scheme is second order and conserves the energy
     * of linear undamped systems (but not always of nonlinear ones: the energy of a thin valve
     * leaflet can grow without bound); generalized-alpha (alpha_m, alpha_f of the settings)
     * stays second order and damps the highest frequencies. Control vertices of the ghost layer
     * carry no mass: their equations are quasi-static, which is what the boundary conditions
     * of 2.2.5 ask.
     */
    class NewmarkSolver
    {
    public:
      /// @p mass and @p damping per control vertex of each body.
      NewmarkSolver(std::vector<ShellModel *>    bodies,
                    std::vector<Eigen::VectorXd> vertex_mass,
                    std::vector<Eigen::VectorXd> vertex_damping,
                    const NewmarkSettings       &settings);

      unsigned int
      n_dofs() const
      {
        return total_dofs;
      }
      unsigned int
      offset(unsigned int body) const
      {
        return offsets[body];
      }
      /// Lumped mass per global degree of freedom.
      const Eigen::VectorXd &
      mass() const
      {
        return M;
      }
      const Eigen::VectorXd &
      damping() const
      {
        return C;
      }

      /// F_int(u) - lambda F_ext(u) (penalty supports included) and lambda F_ext(u) (global).
      void
      static_forces(const Eigen::VectorXd &u,
                    double                 lambda,
                    Eigen::VectorXd       &residual,
                    Eigen::VectorXd       *external    = nullptr,
                    double                *force_scale = nullptr) const;

      /// Accelerations consistent with the equation of motion at the state (u, v): for vertices
      /// with mass a = (lambda F_ext + f - F_int - C v) / m, zero elsewhere; f are optional
      /// external nodal forces (global numbering).
      void
      consistent_acceleration(DynamicState          &s,
                              double                 lambda,
                              const Eigen::VectorXd *external_forces = nullptr) const;

      struct StepReport
      {
        unsigned int iterations = 0;
        double       residual   = 0.;
        unsigned int backtracks = 0; ///< halved updates (see NewmarkSettings)
        /// Lagrange multipliers of the step's constraints at the converged state (N).
        std::vector<double> multipliers;
      };

      /**
       * Equality constraints for the following steps (resting contacts of the restitution
       * model): step() then solves the saddle-point system [K -G^T; G 0] [du; dmu] = [-R +
       * G^T mu; -g] in each Newton iteration and converges when also max |g| <= @p tolerance.
       * An empty function removes them.
       */
      void
      set_step_constraints(StepConstraints constraints, double tolerance)
      {
        step_constraints     = std::move(constraints);
        constraint_tolerance = tolerance;
      }

      /**
       * Advance @p s by @p dt to load factor @p lambda (prescribed displacements take
       * lambda times their value). Returns false if Newton fails (s is left unchanged). If
       * @p external is given, it receives lambda F_ext at the converged state (as
       * static_forces() would compute it there). @p lambda_old is the load factor at
       * the start of the step (generalized-alpha only; default: lambda). @p guess, if given,
       * is the first Newton iterate of u_{n+1} instead of the Newmark predictor (e.g. the
       * solution of the same step with slightly different forces).
       */
      bool
      step(DynamicState          &s,
           double                 dt,
           double                 lambda,
           const CouplingForces  &coupling,
           StepReport            &report,
           std::ostream          *log        = nullptr,
           Eigen::VectorXd       *external   = nullptr,
           double                 lambda_old = std::numeric_limits<double>::quiet_NaN(),
           const Eigen::VectorXd *guess      = nullptr);

      /// Number of factorizations of the effective stiffness since construction (the rest
      /// of the Newton iterations reused one, see NewmarkSettings::reuse_tangent).
      unsigned int
      n_factorizations() const
      {
        return factorizations;
      }

      /// Time spent in assembly (the bodies' residuals and tangents and the effective
      /// stiffness built from them), factorisations and solves since construction.
      const SolverStatistics &
      statistics() const
      {
        return stats;
      }

      /// Kinetic energy 1/2 v^T M v.
      double
      kinetic_energy(const Eigen::VectorXd &v) const;

      /// Strain energy of all bodies.
      double
      strain_energy(const Eigen::VectorXd &u) const;

      /// The bodies' parts of a global vector.
      Eigen::VectorXd
      body_part(const Eigen::VectorXd &global, unsigned int body) const
      {
        return global.segment(offsets[body], bodies[body]->n_dofs());
      }

      /// Tell the models that a state was accepted (edge moment rotation unwrapping).
      void
      accept(const Eigen::VectorXd &u);

      /// Impose the bodies' linear constraints (extrapolated ghost vertices) on u, v and a,
      /// e.g. after a contact response moved boundary nodes.
      void
      enforce_linear_constraints(DynamicState &s) const;

    private:
      std::vector<ShellModel *>           bodies;
      std::vector<unsigned int>           offsets;
      unsigned int                        total_dofs = 0;
      Eigen::VectorXd                     M, C;
      std::vector<std::pair<int, double>> constraints; // global dof, value at lambda = 1
      NewmarkSettings                     settings;
      bool                                symmetric = true;
      SparseDirectSolver                  solver;
      bool                                pattern_has_coupling = false;
      // the factorization held by solver: whether it is one of a plain effective stiffness
      // (no contact terms) that may be reused, and for which dt
      bool             tangent_reusable = false;
      double           tangent_dt       = 0.;
      unsigned int     factorizations   = 0;
      SolverStatistics stats;
      StepConstraints  step_constraints;
      double           constraint_tolerance = 0.;
      /// u = T u for the linear constraints (identity without them; constrained dofs have empty
      /// columns); the Newton system is T^T K T du = -T^T R with unit rows for them.
      Eigen::SparseMatrix<double> T, T_transpose;
      Eigen::SparseMatrix<double> unit_rows; // 1 on extrapolated and prescribed diagonals
      std::vector<bool>           linearly_constrained;
      /**
       * Where each entry of the bodies' tangents and of the mass and damping diagonal goes in
       * T^T K_eff T (prescribed rows and columns dropped, unit rows added), worked out once:
       * without contact terms an iteration fills the values of a fixed pattern instead of
       * sorting triplets and multiplying sparse matrices (the 20 x 12 valve: a fifth of the
       * step time went into those).
       */
      struct TangentPlan
      {
        struct Entry
        {
          int    source; ///< body value (concatenated over bodies) or dof of the diagonal
          int    target; ///< value index in the pattern
          double weight;
        };
        bool                        ready = false;
        Eigen::SparseMatrix<double> pattern;
        std::vector<int>            body_value_offsets;
        std::vector<std::size_t>    body_entry_offsets;
        std::vector<Entry>          body_entries, diagonal_entries;
        std::vector<int>            unit_entries;
      } plan;
      void
           build_plan(const std::vector<Eigen::SparseMatrix<double>> &body_tangents,
                      const std::vector<bool>                        &fixed);
      bool has_linear = false;
    };
  } // namespace shell
} // namespace valvefsi

#endif
