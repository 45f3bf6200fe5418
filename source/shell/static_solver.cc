#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/static_solver.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace valvefsi
{
  namespace shell
  {
    StaticSolver::StaticSolver(ShellModel                 &model,
                               const StaticSolverSettings &settings,
                               std::ostream               &log,
                               const bool                  verbose_iterations)
      : model(model)
      , settings(settings)
      , log(log)
      , verbose(verbose_iterations)
      , lu(std::make_shared<SparseDirectSolver>())
    {
      if (!model.linear_constraints().empty())
        throw InputError("shell: 'free edge ghosts = extrapolated' is implemented for the "
                         "'shell dynamics' problem only; use 'free' with the static solver");
    }

    void
    StaticSolver::constrain(Eigen::SparseMatrix<double> &K, Eigen::VectorXd &R) const
    {
      const auto &c = model.constrained_dofs();
      if (c.empty())
        return;
      std::vector<bool> fixed(K.rows(), false);
      for (const auto &[dof, value] : c)
        {
          fixed[dof] = true;
          R[dof]     = 0.;
        }
      for (int col = 0; col < K.outerSize(); ++col)
        for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it)
          if (fixed[it.row()] || fixed[it.col()])
            it.valueRef() = it.row() == it.col() ? 1. : 0.;
    }

    void
    StaticSolver::assemble(const Eigen::VectorXd       &u,
                           const double                 lambda,
                           Eigen::VectorXd             &R,
                           Eigen::SparseMatrix<double> *K,
                           Eigen::VectorXd             *R_lambda,
                           double                      *force_scale)
    {
      ScopedTimer timer(stats.assembly, stats.n_assemblies);
      model.assemble(u, lambda, R, K, R_lambda, force_scale);
    }

    void
    StaticSolver::factorize(const Eigen::SparseMatrix<double> &K)
    {
      {
        ScopedTimer timer(stats.factorization, stats.n_factorizations);
        lu->factorize(K,
                      model.has_symmetric_tangent(),
                      "shell static solver: the tangent matrix is singular (is the shell "
                      "supported against rigid-body motion?)");
      }
      stats.n_indefinite = lu->n_cholesky_refused();
    }

    Eigen::VectorXd
    StaticSolver::solve(const Eigen::VectorXd &b)
    {
      ScopedTimer timer(stats.solve, stats.n_solves);
      return lu->solve(b);
    }

    bool
    StaticSolver::newton(Eigen::VectorXd &u, const double lambda, StepInfo &info)
    {
      Eigen::VectorXd             R, q;
      Eigen::SparseMatrix<double> K;
      info.residual_history.clear();
      for (const auto &[dof, value] : model.constrained_dofs())
        u[dof] = lambda * value;
      double scale = 0., force = 0., last_update = 0.;
      for (unsigned int it = 0; it <= settings.max_iterations; ++it)
        {
          try
            {
              assemble(u, lambda, R, &K, &q, &force);
              constrain(K, R);
            }
          catch (const SolverError &e)
            {
              // an inverted element or a material out of range: this iterate is unusable
              if (verbose)
                log << "      newton " << std::setw(2) << it << "  " << e.what() << std::endl;
              return false;
            }
          const double r = R.norm();
          // physical force scale: internal or applied forces, not penalty forces
          scale = std::max(force, 1e-300);
          info.residual_history.push_back(r);
          if (verbose)
            log << "      newton " << std::setw(2) << it << "  |R| = " << std::scientific
                << std::setprecision(3) << r << std::defaultfloat << std::endl;
          if (!std::isfinite(r))
            return false;
          if (r <= settings.tolerance * scale)
            {
              info.iterations = it;
              return true;
            }
          // round-off floor: the residual has stopped decreasing many orders below its start
          const auto &hist = info.residual_history;
          // (the floor is set by penalty stiffness times machine precision; the last update
          // being negligible against u tells it from a stalled iteration)
          if (it >= 2 && r > 0.3 * hist[it - 1] &&
              (r < 1e-6 * scale || last_update <= 1e-9 * std::max(u.norm(), 1e-300)))
            {
              info.iterations = it;
              if (verbose)
                log << "      (residual at its round-off floor)" << std::endl;
              return true;
            }
          if (it == settings.max_iterations)
            break;
          factorize(K);
          const Eigen::VectorXd du = solve(-R);
          if (!du.allFinite())
            return false;
          u += du;
          last_update = du.norm();
          // round-off floor: a Newton correction at machine precision of u ends the iteration
          if (it > 0 && du.norm() <= 1e-13 * std::max(u.norm(), 1e-300))
            {
              assemble(u, lambda, R, nullptr, nullptr);
              for (const auto &[dof, value] : model.constrained_dofs())
                R[dof] = 0.;
              info.residual_history.push_back(R.norm());
              info.iterations = it + 1;
              if (verbose)
                log << "      newton " << std::setw(2) << it + 1 << "  |R| = " << std::scientific
                    << std::setprecision(3) << R.norm() << std::defaultfloat
                    << "  (update at round-off level)" << std::endl;
              return std::isfinite(R.norm());
            }
        }
      return false;
    }

    bool
    StaticSolver::riks_step(Eigen::VectorXd &u,
                            double          &lambda,
                            const double     ds,
                            Eigen::VectorXd &direction_u,
                            double          &direction_lambda,
                            StepInfo        &info)
    {
      Eigen::VectorXd             R, q;
      Eigen::SparseMatrix<double> K;
      assemble(u, lambda, R, &K, &q);
      factorize(K);
      const Eigen::VectorXd t    = solve(-q); // du/dlambda along the path
      const double          psi2 = psi_squared > 0 ? psi_squared : (psi_squared = t.squaredNorm());
      double                dl   = ds / std::sqrt(t.squaredNorm() + psi2);
      if (t.dot(direction_u) + psi2 * direction_lambda < 0.)
        dl = -dl;
      Eigen::VectorXd Du = dl * t;
      double          Dl = dl;
      Eigen::VectorXd x  = u + Du;
      double          l  = lambda + Dl;
      info.residual_history.clear();
      double force = 0., last_update = 0.;
      for (unsigned int it = 0; it <= settings.max_iterations; ++it)
        {
          try
            {
              assemble(x, l, R, &K, &q, &force);
            }
          catch (const SolverError &e)
            {
              if (verbose)
                log << "      riks " << std::setw(2) << it << "  " << e.what() << std::endl;
              return false;
            }
          const double r = R.norm();
          info.residual_history.push_back(r);
          if (verbose)
            log << "      riks " << std::setw(2) << it << "  lambda = " << std::setprecision(6) << l
                << "  |R| = " << std::scientific << std::setprecision(3) << r << std::defaultfloat
                << std::endl;
          if (!std::isfinite(r))
            return false;
          const auto &hist      = info.residual_history;
          const bool  round_off = it >= 2 && r > 0.3 * hist[it - 1] &&
                                 (r < 1e-6 * force || last_update <= 1e-9 * x.norm());
          if (r <= settings.tolerance * std::max(force, 1e-300) || round_off)
            {
              info.iterations  = it;
              direction_u      = Du;
              direction_lambda = Dl;
              u                = x;
              lambda           = l;
              return true;
            }
          if (it == settings.max_iterations)
            break;
          factorize(K);
          const Eigen::VectorXd a = solve(-R), b = solve(-q);
          // updated normal plane: (Du, Dl) . (du, dl) = 0 in the psi-weighted metric
          const double          dlam = -Du.dot(a) / (Du.dot(b) + psi2 * Dl);
          const Eigen::VectorXd du   = a + dlam * b;
          Du += du;
          Dl += dlam;
          x += du;
          l += dlam;
          last_update = du.norm();
        }
      return false;
    }

    double
    StaticSolver::step_factor(const unsigned int iterations) const
    {
      const double ratio =
        std::sqrt(double(settings.desired_iterations) / std::max(1u, iterations));
      return std::min(settings.max_growth, std::max(0.5, ratio));
    }

    void
    StaticSolver::run(Eigen::VectorXd                                                      &u,
                      const std::function<void(const StepInfo &, const Eigen::VectorXd &)> &on_step)
    {
      if (u.size() != model.n_dofs())
        u = Eigen::VectorXd::Zero(model.n_dofs());
      std::vector<double> targets = settings.load_factors;
      if (targets.empty())
        for (unsigned int k = 1; k <= settings.n_steps; ++k)
          targets.push_back(double(k) / settings.n_steps);
      // adaptive load control: the first increment as given, then by the iteration count;
      // only explicit load factors (or the final one) are reached exactly
      double first_increment = targets.front();
      if (settings.adaptive_load_steps && settings.load_factors.empty())
        targets = {1.};
      unsigned int step   = 0;
      double       lambda = 0.;

      auto load_control_to = [&](const double target) {
        const double start     = lambda;
        double       increment = target - lambda;
        if (settings.adaptive_load_steps)
          increment = std::min(increment, first_increment);
        unsigned int cutbacks = 0;
        while (std::abs(target - lambda) > 1e-14 * std::max(1., std::abs(target)))
          {
            const double next =
              std::abs(increment) > std::abs(target - lambda) ? target : lambda + increment;
            // tangent predictor u + dlambda du/dlambda (K du/dlambda = -dR/dlambda); if Newton
            // fails from there, start again from the last converged state before cutting
            Eigen::VectorXd trial = u;
            {
              Eigen::VectorXd             R, q;
              Eigen::SparseMatrix<double> K;
              assemble(u, lambda, R, &K, &q);
              constrain(K, q); // constrained dofs are set by newton()
              factorize(K);
              const Eigen::VectorXd t = solve(-q);
              if (t.allFinite())
                trial += (next - lambda) * t;
            }
            StepInfo info;
            bool     converged = newton(trial, next, info);
            if (!converged)
              {
                trial     = u;
                converged = newton(trial, next, info);
              }
            if (converged)
              {
                u      = trial;
                lambda = next;
                model.accept_state(u);
                info.step   = ++step;
                info.lambda = lambda;
                on_step(info, u);
                cutbacks = 0;
                if (settings.adaptive_load_steps)
                  {
                    increment *= step_factor(info.iterations);
                    first_increment = increment; // carried to the next explicit target
                  }
                else
                  increment = std::min(2. * increment, target - start);
              }
            else
              {
                if (++cutbacks > settings.max_cutbacks)
                  {
                    std::ostringstream msg;
                    msg << "shell static solver: Newton did not converge at load factor " << next
                        << " after " << settings.max_cutbacks
                        << " step cuts; the last converged load factor is " << lambda;
                    throw SolverError(msg.str());
                  }
                increment *= 0.5;
                if (std::abs(increment) < 1e-8 * std::max(std::abs(target), 1e-300))
                  {
                    std::ostringstream msg;
                    msg << "shell static solver: the load increment fell below 1e-8 of the target "
                           "at load factor "
                        << lambda
                        << " (a limit point? try 'arc length = true' in subsection static solver)";
                    throw SolverError(msg.str());
                  }
                log << "    step cut: load increment halved to " << increment << std::endl;
              }
          }
      };

      if (settings.arc_length && !model.constrained_dofs().empty())
        throw InputError("shell/static solver: arc length does not support prescribed "
                         "displacements; use load control");
      if (!settings.arc_length)
        {
          for (const double target : targets)
            load_control_to(target);
          return;
        }

      // arc length: the first increment sets the arc-length scale
      double          ds               = settings.arc_length_increment;
      Eigen::VectorXd direction_u      = Eigen::VectorXd::Zero(u.size());
      double          direction_lambda = 1.;
      psi_squared                      = 0.;
      if (ds <= 0.)
        {
          Eigen::VectorXd             R, q;
          Eigen::SparseMatrix<double> K;
          assemble(u, 0., R, &K, &q);
          factorize(K);
          const Eigen::VectorXd t = solve(-q);
          psi_squared             = t.squaredNorm();
          ds                      = targets.front() * std::sqrt(t.squaredNorm() + psi_squared);
        }
      unsigned int cutbacks = 0;
      while (lambda < settings.lambda_max * (1. - 1e-12) && step < settings.max_arc_length_steps)
        {
          Eigen::VectorXd x  = u;
          double          l  = lambda;
          Eigen::VectorXd du = direction_u;
          double          dl = direction_lambda;
          StepInfo        info;
          if (riks_step(x, l, ds, du, dl, info))
            {
              if (l > settings.lambda_max)
                {
                  // finish exactly at the requested load with load control
                  load_control_to(settings.lambda_max);
                  break;
                }
              u = x, lambda = l, direction_u = du, direction_lambda = dl;
              model.accept_state(u);
              info.step   = ++step;
              info.lambda = lambda;
              on_step(info, u);
              cutbacks = 0;
              ds *= step_factor(info.iterations);
            }
          else
            {
              if (++cutbacks > settings.max_cutbacks)
                {
                  std::ostringstream msg;
                  msg << "shell arc-length solver: no convergence after " << settings.max_cutbacks
                      << " reductions of the arc length; last converged load factor " << lambda;
                  throw SolverError(msg.str());
                }
              ds *= 0.5;
              log << "    arc length halved to " << ds << std::endl;
            }
        }
    }
  } // namespace shell
} // namespace valvefsi
