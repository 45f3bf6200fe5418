#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/shell_dynamics.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace valvefsi
{
  namespace shell
  {
    ShellDynamics::ShellDynamics(std::vector<ShellModel *>     bodies,
                                 std::vector<Eigen::VectorXd>  vertex_mass,
                                 std::vector<Eigen::VectorXd>  vertex_damping,
                                 const ShellDynamicsSettings  &settings,
                                 std::function<double(double)> load_curve)
      : newmark(std::move(bodies),
                std::move(vertex_mass),
                std::move(vertex_damping),
                settings.newmark)
      , settings(settings)
      , load_curve(std::move(load_curve))
    {}

    void
    ShellDynamics::set_coupling(StepCoupling *c)
    {
      coupling = c;
      if (coupling && coupling->has_constraints())
        {
          StepCoupling *r = coupling;
          newmark.set_step_constraints(
            [r](const Eigen::VectorXd &u, std::vector<StepConstraint> &rows) {
              r->constraints(u, rows);
            },
            coupling->constraint_tolerance());
        }
      else
        newmark.set_step_constraints(StepConstraints(), 0.);
    }

    void
    ShellDynamics::set_log(std::ostream *warnings, std::ostream *newton)
    {
      warning_log = warnings;
      newton_log  = newton;
    }

    void
    ShellDynamics::initialize(const DynamicState    &s0,
                              const double           t0,
                              const Eigen::VectorXd *external_forces)
    {
      s = s0;
      t = t0;
      newmark.consistent_acceleration(s, load_curve(t0), external_forces);
      Eigen::VectorXd R;
      newmark.static_forces(s.u, load_curve(t0), R, &F_ext);
      n_steps       = 0;
      sums          = EnergyAccount();
      step_counters = StepCounters();
      if (external_forces)
        f_old = *external_forces;
      else
        f_old.resize(0);
      prepared = solved = false;
    }

    void
    ShellDynamics::set_time_and_step(const double time, const unsigned int step)
    {
      t       = time;
      n_steps = step;
    }

    void
    ShellDynamics::prepare_step(const double dt)
    {
      h   = dt;
      old = s;
      warm.resize(0);
      F_old      = F_ext;
      lambda     = load_curve(t + h);
      lambda_old = load_curve(t);
      prepare_work.clear();
      solve_work.clear();
      if (coupling)
        {
          coupling->begin_step(s.u, F_ext);
          if (coupling->predict(s.u, s.v, s.a, h))
            prepare_work.push_back(newmark.kinetic_energy(s.v) - newmark.kinetic_energy(old.v));
        }
      start          = s;
      prepared       = true;
      solves_in_step = 0;
      solved         = false;
    }

    bool
    ShellDynamics::solve_step(const Eigen::VectorXd *f)
    {
      if (!prepared)
        throw std::logic_error("ShellDynamics::solve_step() without prepare_step()");
      s     = start;
      F_ext = F_old;
      solve_work.clear();
      solve_iterations = solve_revisions = 0;
      travel                             = 0.;
      ++solves_in_step;
      const bool may_revise = solves_in_step == 1 || settings.revise_in_repeated_solves;
      solved                = false;
      report                = NewmarkSolver::StepReport();
      if (f)
        {
          if (f->size() != Eigen::Index(newmark.n_dofs()))
            throw std::logic_error("ShellDynamics::solve_step(): the external forces have " +
                                   std::to_string(f->size()) + " entries, not " +
                                   std::to_string(newmark.n_dofs()));
          f_step = *f;
        }
      else
        f_step.resize(0);
      // generalized-alpha takes the forces where the equation of motion holds, as lambda
      const double    af = settings.newmark.alpha_f;
      Eigen::VectorXd f_eval;
      if (f_step.size() > 0)
        f_eval = (af != 0. && f_old.size() > 0) ? Eigen::VectorXd((1. - af) * f_step + af * f_old)
                                                : f_step;
      CouplingForces forces;
      if (coupling || f_eval.size() > 0)
        forces = [&](const Eigen::VectorXd               &u,
                     Eigen::VectorXd                     &R,
                     std::vector<Eigen::Triplet<double>> *tr) {
          if (coupling)
            coupling->add_forces(u, R, tr);
          if (f_eval.size() > 0)
            R -= f_eval;
        };
      bool                   ok    = false;
      const Eigen::VectorXd *guess = settings.warm_start && warm.size() > 0 ? &warm : nullptr;
      for (unsigned int revision = 0;; ++revision)
        {
          ok = newmark.step(s, h, lambda, forces, report, newton_log, &F_ext, lambda_old, guess);
          if (!ok && revision == 0 && settings.retry_other_initial_states)
            {
              // Newton can diverge from one initial state and converge from another (a soft
              // membrane whose compressed parts have next to no stiffness): try the Taylor
              // predictor (if the warm start failed) and then the start of the step
              std::vector<const Eigen::VectorXd *> others;
              if (guess)
                others.push_back(nullptr);
              others.push_back(&start.u);
              for (const Eigen::VectorXd *other : others)
                {
                  ++step_counters.newton_restarts;
                  s      = start;
                  F_ext  = F_old;
                  report = NewmarkSolver::StepReport();
                  ok     = newmark
                         .step(s, h, lambda, forces, report, newton_log, &F_ext, lambda_old, other);
                  if (ok)
                    break;
                }
            }
          if (ok && coupling)
            coupling->take_multipliers(report.multipliers);
          // the coupling may choose other pairs for the converged state (penalty: a node that
          // ended behind a triangle other than its own; restitution: resting contacts that
          // pull or new penetrations); then solve the step again
          if (!ok || !coupling || !may_revise || revision >= settings.max_revisions ||
              !coupling->revise(s.u))
            break;
          solve_iterations += report.iterations;
          ++solve_revisions;
          s     = start;
          F_ext = F_old;
        }
      if (ok && coupling && coupling->has_constraints() && !report.multipliers.empty())
        {
          // work of the held gaps' forces over the step, mu (g_end - g_start): zero for a
          // pair held at zero gap throughout, mu d for one added within the step from a depth
          // d behind its triangle (the coupling's own energy changes come at the end of step)
          std::vector<double> at_start, at_end;
          coupling->constraint_values(start.u, at_start);
          coupling->constraint_values(s.u, at_end); // the coupling's surfaces back at s.u
          if (at_start.size() == report.multipliers.size() && at_end.size() == at_start.size())
            for (std::size_t j = 0; j < at_start.size(); ++j)
              solve_work.push_back(report.multipliers[j] * (at_end[j] - at_start[j]));
        }
      if (!ok)
        return false;
      solve_iterations += report.iterations;
      warm = s.u;
      for (unsigned int i = 0; i + 2 < s.u.size(); i += 3)
        if (newmark.mass()[i] > 0.)
          travel = std::max(travel, (s.u.segment<3>(i) - old.u.segment<3>(i)).norm());
      solved = true;
      return true;
    }

    void
    ShellDynamics::abandon_step()
    {
      for (const double w : prepare_work)
        sums.coupling_work += w;
      for (const double w : solve_work)
        sums.coupling_work += w;
      prepare_work.clear();
      solve_work.clear();
      step_counters.revisions += solve_revisions;
      solve_revisions = 0;
      s               = old;
      F_ext           = F_old;
      prepared = solved = false;
    }

    void
    ShellDynamics::accept_step()
    {
      accept_solved_step();
      ++n_steps;
    }

    void
    ShellDynamics::accept_solved_step()
    {
      if (!solved)
        throw std::logic_error("ShellDynamics::accept_step() without a converged solve_step()");
      for (const double w : prepare_work)
        sums.coupling_work += w;
      for (const double w : solve_work)
        sums.coupling_work += w;
      step_counters.revisions += solve_revisions;
      bool moved = false;
      if (coupling)
        {
          const double          ke0      = newmark.kinetic_energy(s.v);
          const Eigen::VectorXd u_before = s.u;
          coupling->end_step(s.u, s.v, s.a);
          sums.coupling_work += coupling->take_energy_jump();
          moved = s.u != u_before;
          if (moved)
            {
              newmark.enforce_linear_constraints(s); // ghosts follow projected nodes
              if (coupling->needs_consistent_acceleration())
                newmark.consistent_acceleration(s, lambda, f_step.size() ? &f_step : nullptr);
              // strain energies only when a projection changed them
              sums.coupling_work += newmark.strain_energy(s.u) - newmark.strain_energy(u_before);
            }
          sums.coupling_work += newmark.kinetic_energy(s.v) - ke0;
          if (!warned_travel && coupling->watch_distance() > 0. &&
              travel > coupling->watch_distance() && warning_log)
            {
              *warning_log << "  warning: a node moved " << travel
                           << " in one step at t = " << t + h
                           << ", more than the contact search distance "
                           << coupling->watch_distance()
                           << "; contacts may be missed (reduce the time step or raise the "
                              "search distance)"
                           << std::endl;
              warned_travel = true;
            }
        }
      if (!s.u.allFinite() || !s.v.allFinite())
        {
          std::ostringstream msg;
          msg << "shell dynamics: the solution is not finite at t = " << t + h << " (step "
              << n_steps + 1 << ")";
          throw SolverError(msg.str());
        }
      if (moved)
        {
          Eigen::VectorXd R;
          newmark.static_forces(s.u, lambda, R, &F_ext);
        }
      sums.external_work += 0.5 * (F_old + F_ext).dot(s.u - old.u);
      sums.damping_work += 0.5 * (newmark.damping().cwiseProduct(start.v + s.v)).dot(s.u - old.u);
      if (f_step.size() > 0 || f_old.size() > 0)
        {
          // a missing side of the trapezoid is no force
          Eigen::VectorXd f_sum = Eigen::VectorXd::Zero(newmark.n_dofs());
          if (f_old.size() > 0)
            f_sum += f_old;
          if (f_step.size() > 0)
            f_sum += f_step;
          sums.external_force_work += 0.5 * f_sum.dot(s.u - old.u);
        }
      f_old = f_step;
      newmark.accept(s.u);
      t += h;
      prepared = solved = false;
    }

    unsigned int
    ShellDynamics::advance(const double dt, const Eigen::VectorXd *f)
    {
      unsigned int iterations = 0;
      advance(dt, 0, f, iterations);
      ++n_steps;
      return iterations;
    }

    void
    ShellDynamics::advance(const double           dt,
                           const unsigned int     depth,
                           const Eigen::VectorXd *f,
                           unsigned int          &iterations)
    {
      prepare_step(dt);
      const bool ok = solve_step(f);
      iterations += solve_iterations;
      // back to the start of the step, then two half steps
      auto in_halves = [&]() {
        abandon_step();
        advance(0.5 * dt, depth + 1, f, iterations);
        advance(0.5 * dt, depth + 1, f, iterations);
      };
      if (!ok)
        {
          if (depth >= settings.max_cuts)
            {
              abandon_step(); // the caller reports the state at the start of the step
              std::ostringstream msg;
              msg << "shell dynamics: Newton's method failed at t = " << t + dt << " (step "
                  << n_steps + 1 << ") after " << settings.max_cuts << " step cuts (dt = " << dt
                  << ")";
              throw SolverError(msg.str());
            }
          ++step_counters.cuts;
          in_halves();
          return;
        }
      // pairs are watched from the start of the step: a node and a triangle that approach
      // each other by more than the watch distance could pass unseen
      // (a coupling without a watch distance, e.g. rigid walls alone, sets no travel limit)
      if (coupling && settings.max_travel > 0. && coupling->watch_distance() > 0. &&
          travel > settings.max_travel * coupling->watch_distance() && depth < settings.max_cuts)
        {
          ++step_counters.travel_cuts;
          in_halves();
          return;
        }
      accept_solved_step();
    }

    void
    ShellDynamics::set_displacement(const Eigen::VectorXd &u)
    {
      if (!prepared)
        throw std::logic_error("ShellDynamics::set_displacement() without prepare_step()");
      // the formulas of NewmarkSolver::step(), in the same form
      const double          beta = settings.newmark.beta, gamma = settings.newmark.gamma;
      const double          c0     = 1. / (beta * h * h);
      const Eigen::VectorXd a_star = -start.v / (beta * h) - (0.5 / beta - 1.) * start.a;
      s.u                          = u;
      s.a                          = c0 * (u - start.u) + a_star;
      s.v                          = start.v + h * ((1. - gamma) * start.a + gamma * s.a);
    }

    Eigen::VectorXd
    ShellDynamics::extrapolated_displacement() const
    {
      if (!prepared)
        throw std::logic_error("ShellDynamics::extrapolated_displacement() without prepare_step()");
      return start.u + h * start.v + (0.5 * h * h) * start.a;
    }

    EnergyAccount
    ShellDynamics::energy() const
    {
      EnergyAccount e = sums;
      e.kinetic       = newmark.kinetic_energy(s.v);
      e.strain        = newmark.strain_energy(s.u);
      e.stored        = coupling ? coupling->stored_energy() : 0.;
      return e;
    }

    void
    ShellDynamics::save(CheckpointWriter &out) const
    {
      out << s.u << s.v << s.a << F_ext << sums.external_work << sums.damping_work
          << sums.coupling_work;
    }

    void
    ShellDynamics::load(CheckpointReader &in)
    {
      in >> s.u >> s.v >> s.a >> F_ext >> sums.external_work >> sums.damping_work >>
        sums.coupling_work;
      if (s.u.size() != Eigen::Index(newmark.n_dofs()) || s.v.size() != s.u.size() ||
          s.a.size() != s.u.size() || F_ext.size() != s.u.size())
        throw InputError("checkpoint: its state does not have the " +
                         std::to_string(newmark.n_dofs()) + " unknowns of these bodies");
      newmark.accept(s.u);
      prepared = solved = false;
    }

    void
    ShellDynamics::save_external_forces(CheckpointWriter &out) const
    {
      out << f_old << sums.external_force_work;
    }

    void
    ShellDynamics::load_external_forces(CheckpointReader &in)
    {
      in >> f_old >> sums.external_force_work;
    }
  } // namespace shell
} // namespace valvefsi
