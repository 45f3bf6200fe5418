// Newton's method with load stepping or arc-length continuation for static shell problems.
#ifndef valvefsi_shell_static_solver_h
#define valvefsi_shell_static_solver_h

#include <valvefsi/shell/shell_model.h>
#include <valvefsi/shell/solver_statistics.h>
#include <valvefsi/shell/sparse_direct.h>

#include <functional>
#include <memory>
#include <ostream>

namespace valvefsi
{
  namespace shell
  {
    struct StaticSolverSettings
    {
      /// Load factors to reach in turn (load control). Empty: n_steps equal increments to 1.
      std::vector<double> load_factors;
      unsigned int        n_steps        = 10;
      unsigned int        max_iterations = 25;
      /// Converged when |R| <= tolerance * max(|F_int|, |lambda F_ext|), or when the residual
      /// stagnates at its round-off floor (below 1e-6 of that scale).
      double tolerance = 1e-9;
      /// Halve a load step that fails to converge, at most this many times in a row.
      unsigned int max_cutbacks = 8;

      bool         arc_length           = false;
      double       arc_length_increment = 0.; // initial; 0: from the first load increment
      double       lambda_max           = 1.;
      unsigned int max_arc_length_steps = 200;
      unsigned int desired_iterations   = 6;  // arc length adapts to this
      double       max_growth           = 2.; // largest increase of an increment per step
      /// Load control: adapt the increment to the Newton iteration count instead of taking
      /// every load step (explicit load factors are still reached exactly).
      bool adaptive_load_steps = false;
    };

    struct StepInfo
    {
      unsigned int        step;
      double              lambda;
      unsigned int        iterations;
      std::vector<double> residual_history;
    };

    /**
     * Solves R(u, lambda) = 0 of a ShellModel along a load path. Load control: Newton at fixed
     * lambda, with step cutting on divergence. Arc length: Riks' method with an updated normal
     * plane (Crisfield 1991, ch. 9), which follows the path through limit points (snap-through).
     * The sparse tangent is factorised by SparseDirectSolver (CHOLMOD or UMFPACK); its pattern is
     * analysed once.
     */
    class StaticSolver
    {
    public:
      StaticSolver(ShellModel                 &model,
                   const StaticSolverSettings &settings,
                   std::ostream               &log,
                   bool                        verbose_iterations);

      /// Run to the end of the path; on_step is called after every converged step.
      void
      run(Eigen::VectorXd                                                      &u,
          const std::function<void(const StepInfo &, const Eigen::VectorXd &)> &on_step);

      /// Time spent in assembly, factorisation and solves so far.
      const SolverStatistics &
      statistics() const
      {
        return stats;
      }

    private:
      bool
      newton(Eigen::VectorXd &u, double lambda, StepInfo &info);
      bool
      riks_step(Eigen::VectorXd &u,
                double          &lambda,
                double           ds,
                Eigen::VectorXd &direction_u,
                double          &direction_lambda,
                StepInfo        &info);
      /// Identity rows and columns for strongly prescribed dofs (their update is zero).
      void
      constrain(Eigen::SparseMatrix<double> &K, Eigen::VectorXd &R) const;
      /// Factor for the next increment after a step converged in @p iterations.
      double
      step_factor(unsigned int iterations) const;
      /// model.assemble(), timed
      void
      assemble(const Eigen::VectorXd       &u,
               double                       lambda,
               Eigen::VectorXd             &R,
               Eigen::SparseMatrix<double> *K,
               Eigen::VectorXd             *R_lambda,
               double                      *force_scale = nullptr);
      void
      factorize(const Eigen::SparseMatrix<double> &K);
      Eigen::VectorXd
      solve(const Eigen::VectorXd &b);

      ShellModel                         &model;
      StaticSolverSettings                settings;
      std::ostream                       &log;
      bool                                verbose;
      std::shared_ptr<SparseDirectSolver> lu;
      double                              psi_squared = 0.; // weight of lambda in the arc length
      SolverStatistics                    stats;
    };
  } // namespace shell
} // namespace valvefsi

#endif
