#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/newmark.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <tuple>

namespace valvefsi
{
  namespace shell
  {
    NewmarkSolver::NewmarkSolver(std::vector<ShellModel *>    bodies_in,
                                 std::vector<Eigen::VectorXd> vertex_mass,
                                 std::vector<Eigen::VectorXd> vertex_damping,
                                 const NewmarkSettings       &settings)
      : bodies(std::move(bodies_in))
      , settings(settings)
    {
      if (!(settings.beta > 0.) || !(settings.gamma >= 0.5))
        throw InputError("Newmark: beta must be > 0 and gamma >= 1/2 (got beta = " +
                         std::to_string(settings.beta) +
                         ", gamma = " + std::to_string(settings.gamma) + ")");
      for (const auto *b : bodies)
        {
          offsets.push_back(total_dofs);
          total_dofs += b->n_dofs();
          symmetric = symmetric && b->has_symmetric_tangent();
        }
      M.setZero(total_dofs);
      C.setZero(total_dofs);
      for (unsigned int b = 0; b < bodies.size(); ++b)
        {
          for (unsigned int v = 0; v < vertex_mass[b].size(); ++v)
            for (int c = 0; c < 3; ++c)
              {
                M[offsets[b] + 3 * v + c] = vertex_mass[b][v];
                C[offsets[b] + 3 * v + c] = vertex_damping[b][v];
              }
          for (const auto &[dof, value] : bodies[b]->constrained_dofs())
            constraints.emplace_back(offsets[b] + dof, value);
        }
      linearly_constrained.assign(total_dofs, false);
      std::vector<Eigen::Triplet<double>> t;
      for (unsigned int b = 0; b < bodies.size(); ++b)
        for (const auto &[dof, masters] : bodies[b]->linear_constraints())
          {
            linearly_constrained[offsets[b] + dof] = true;
            for (const auto &[m, c] : masters)
              t.emplace_back(offsets[b] + dof, offsets[b] + m, c);
            has_linear = true;
          }
      for (unsigned int i = 0; i < total_dofs; ++i)
        if (!linearly_constrained[i])
          t.emplace_back(i, i, 1.);
      T.resize(total_dofs, total_dofs);
      T.setFromTriplets(t.begin(), t.end());
      T_transpose = T.transpose();
      std::vector<Eigen::Triplet<double>> unit;
      std::vector<bool>                   prescribed(total_dofs, false);
      for (const auto &c : constraints)
        prescribed[c.first] = true;
      for (unsigned int i = 0; i < total_dofs; ++i)
        if (linearly_constrained[i] || prescribed[i])
          unit.emplace_back(i, i, 1.);
      unit_rows.resize(total_dofs, total_dofs);
      unit_rows.setFromTriplets(unit.begin(), unit.end());
    }

    void
    NewmarkSolver::enforce_linear_constraints(DynamicState &s) const
    {
      if (!has_linear)
        return;
      s.u = T * s.u;
      s.v = T * s.v;
      s.a = T * s.a;
    }

    void
    NewmarkSolver::static_forces(const Eigen::VectorXd &u,
                                 const double           lambda,
                                 Eigen::VectorXd       &residual,
                                 Eigen::VectorXd       *external,
                                 double                *force_scale) const
    {
      residual.setZero(total_dofs);
      if (external)
        external->setZero(total_dofs);
      double scale = 0.;
      for (unsigned int b = 0; b < bodies.size(); ++b)
        {
          Eigen::VectorXd R, Rl;
          double          s = 0.;
          bodies[b]->assemble(body_part(u, b), lambda, R, nullptr, external ? &Rl : nullptr, &s);
          residual.segment(offsets[b], R.size()) = R;
          if (external)
            external->segment(offsets[b], R.size()) = -lambda * Rl;
          scale = std::max(scale, s);
        }
      if (force_scale)
        *force_scale = scale;
    }

    void
    NewmarkSolver::consistent_acceleration(DynamicState          &s,
                                           const double           lambda,
                                           const Eigen::VectorXd *external_forces) const
    {
      // the forces of the constrained state (an initial displacement may not satisfy u = T u)
      if (has_linear)
        {
          s.u = T * s.u;
          s.v = T * s.v;
        }
      Eigen::VectorXd R;
      static_forces(s.u, lambda, R);
      if (external_forces)
        R -= *external_forces;
      s.a.setZero(total_dofs);
      for (unsigned int i = 0; i < total_dofs; ++i)
        if (M[i] > 0.)
          s.a[i] = -(R[i] + C[i] * s.v[i]) / M[i];
      for (const auto &[dof, value] : constraints)
        s.a[dof] = 0.;
      if (has_linear)
        s.a = T * s.a;
    }

    bool
    NewmarkSolver::step(DynamicState          &s,
                        const double           dt,
                        const double           lambda,
                        const CouplingForces  &coupling,
                        StepReport            &report,
                        std::ostream          *log,
                        Eigen::VectorXd       *external,
                        const double           lambda_old,
                        const Eigen::VectorXd *guess)
    {
      enforce_linear_constraints(s);
      const double beta = settings.beta, gamma = settings.gamma;
      const double c0 = 1. / (beta * dt * dt), c1 = gamma / (beta * dt);
      // generalized-alpha: the equation of motion at the intermediate point (1 - alpha)
      // x_{n+1} + alpha x_n; its tangent with respect to u_{n+1} carries the factors 1 - alpha
      const double am = settings.alpha_m, af = settings.alpha_f, kf = 1. - af;
      const bool   alpha = am != 0. || af != 0.;
      const double lambda_eval =
        alpha ? kf * lambda + af * (std::isfinite(lambda_old) ? lambda_old : lambda) : lambda;
      // Newmark: a = c0 (u - u_n) - v_n / (beta dt) - (1/(2 beta) - 1) a_n,
      //          v = v_n + dt ((1 - gamma) a_n + gamma a)
      const Eigen::VectorXd a_star = -s.v / (beta * dt) - (0.5 / beta - 1.) * s.a;
      Eigen::VectorXd       u      = guess && guess->size() == Eigen::Index(total_dofs)
                                       ? *guess
                                       : Eigen::VectorXd(s.u + dt * s.v + (0.5 * dt * dt) * s.a);
      for (const auto &[dof, value] : constraints)
        u[dof] = lambda * value;
      if (has_linear)
        u = T * u;
      std::vector<bool> fixed(total_dofs, false);
      for (const auto &c : constraints)
        fixed[c.first] = true;

      // force scale of the step's own motion: a body in free flight has no other forces
      const double motion_scale =
        std::max(M.cwiseProduct(s.v).norm() / dt, M.cwiseProduct(s.a).norm());
      std::vector<double> history;
      Eigen::VectorXd     a, v, R, Rb, Rl, F, u_eval;
      // damped Newton: take back half of the last update when it made things much worse
      Eigen::VectorXd du;
      unsigned int    backtracks = 0;
      auto            backtrack  = [&]() {
        if (du.size() == 0 || backtracks >= settings.max_backtracks ||
            settings.backtrack_growth <= 0.)
          return false;
        ++backtracks;
        ++report.backtracks;
        du *= 0.5;
        u -= du;
        if (log)
          *log << "      backtrack: update halved (" << backtracks << ")" << std::endl;
        return true;
      };
      std::vector<Eigen::Triplet<double>>      triplets, coupling_triplets;
      std::vector<Eigen::SparseMatrix<double>> body_tangents(bodies.size());
      // constraints of the step (resting contacts) and their multipliers
      std::vector<StepConstraint> rows;
      Eigen::VectorXd             mu;
      report.multipliers.clear();
      // modified Newton (settings.reuse_tangent): a stored plain tangent of this dt is used
      // until an iteration converges too slowly or contact terms appear
      bool refresh = !(settings.reuse_tangent && tangent_reusable && tangent_dt == dt);
      for (unsigned int it = 0; it <= settings.max_iterations; ++it)
        {
          const bool with_tangent = refresh;
          a                       = c0 * (u - s.u) + a_star;
          v                       = s.v + dt * ((1. - gamma) * s.a + gamma * a);
          if (alpha)
            u_eval = kf * u + af * s.u;
          const Eigen::VectorXd &x = alpha ? u_eval : u;
          R.setZero(total_dofs);
          if (external)
            F.setZero(total_dofs);
          triplets.clear();
          double scale = 0.;
          try
            {
              ScopedTimer timer(stats.assembly, stats.n_assemblies);
              for (unsigned int b = 0; b < bodies.size(); ++b)
                {
                  Eigen::SparseMatrix<double> &Kb = body_tangents[b];
                  double                       sb = 0.;
                  bodies[b]->assemble(body_part(x, b),
                                      lambda_eval,
                                      Rb,
                                      with_tangent ? &Kb : nullptr,
                                      external ? &Rl : nullptr,
                                      &sb);
                  R.segment(offsets[b], Rb.size()) = Rb;
                  if (external)
                    F.segment(offsets[b], Rb.size()) = -lambda_eval * Rl;
                  scale = std::max(scale, sb);
                }
            }
          catch (const SolverError &e)
            {
              if (log)
                *log << "      newton " << it << ": " << e.what() << std::endl;
              if (backtrack())
                {
                  --it; // a backtrack is not a Newton iteration
                  continue;
                }
              return false;
            }
          // (with alpha_m = alpha_f = 0 exactly M a and C v)
          const Eigen::VectorXd inertia = M.cwiseProduct((1. - am) * a + am * s.a),
                                dashpot = C.cwiseProduct(kf * v + af * s.v);
          R += inertia + dashpot;
          coupling_triplets.clear();
          if (coupling)
            coupling(x, R, &coupling_triplets);
          if (alpha)
            for (auto &t : coupling_triplets)
              t = Eigen::Triplet<double>(t.row(), t.col(), kf * t.value());
          // the multipliers' forces mu dg/du (a contact force pushes the gap open)
          double violation = 0.;
          if (step_constraints)
            {
              step_constraints(u, rows);
              if (mu.size() != Eigen::Index(rows.size()))
                mu = Eigen::VectorXd::Zero(rows.size());
              for (std::size_t j = 0; j < rows.size(); ++j)
                {
                  for (const auto &[dof, c] : rows[j].gradient)
                    R[dof] -= c * mu[j];
                  violation = std::max(violation, std::abs(rows[j].value));
                }
            }
          if (!with_tangent && (!coupling_triplets.empty() || !rows.empty()))
            {
              // contact terms: the stored tangent lacks them; assemble this iterate again
              refresh = true;
              --it;
              continue;
            }
          for (const auto &c : constraints)
            R[c.first] = 0.;
          if (has_linear)
            {
              R = T_transpose * R; // extrapolated dofs drop out (empty columns of T)
              for (const auto &c : constraints)
                R[c.first] = 0.;
            }
          const double r = R.norm();
          scale          = std::max({scale, inertia.norm(), dashpot.norm(), motion_scale, 1e-300});
          if (log)
            *log << "      newton " << std::setw(2) << it << "  |R| = " << std::scientific
                 << std::setprecision(3) << r << " (scale " << scale << ")" << std::defaultfloat
                 << std::endl;
          if (!std::isfinite(r) || (settings.backtrack_growth > 0. && !history.empty() &&
                                    r > settings.backtrack_growth * history.back()))
            {
              if (backtrack())
                {
                  --it;
                  continue;
                }
              if (!std::isfinite(r))
                return false;
            }
          // a reused tangent that converges too slowly is refreshed for the next iteration
          if (!with_tangent && !history.empty() && r > settings.reuse_rate * history.back())
            refresh = true;
          history.push_back(r);
          backtracks       = 0;
          const bool floor = it >= 2 && r > 0.3 * history[it - 1] && r < 1e-6 * scale;
          if ((r <= settings.tolerance * scale || floor) && violation <= constraint_tolerance)
            {
              report.iterations = it;
              report.residual   = r / scale;
              report.multipliers.assign(mu.data(), mu.data() + mu.size());
              s.u = u;
              s.v = v;
              s.a = a;
              if (external && alpha)
                {
                  // F_ext where the step ends (the work of a moving or follower load)
                  Eigen::VectorXd R_end;
                  static_forces(u, lambda, R_end, external);
                }
              else if (external)
                *external = F;
              return true;
            }
          if (it == settings.max_iterations)
            break;
          if (!with_tangent)
            {
              // the stored factorization (rows is empty: a plain effective stiffness)
              {
                ScopedTimer timer(stats.solve, stats.n_solves);
                du = solver.solve(-R);
              }
              if (has_linear)
                du = T * du;
              if (!du.allFinite())
                return false;
              u += du;
              continue;
            }
          // the effective stiffness is part of the assembly time (the timer stops before the
          // factorisation)
          std::optional<Stopwatch>    build_timer(std::in_place, stats.assembly);
          Eigen::SparseMatrix<double> K;
          if (coupling_triplets.empty() && rows.empty())
            {
              // no contact terms: the values of the planned pattern
              if (!plan.ready)
                build_plan(body_tangents, fixed);
              K         = plan.pattern;
              double *k = K.valuePtr();
              for (unsigned int b = 0; b < bodies.size(); ++b)
                {
                  const double *kb = body_tangents[b].valuePtr() - plan.body_value_offsets[b];
                  for (std::size_t j = plan.body_entry_offsets[b];
                       j < plan.body_entry_offsets[b + 1];
                       ++j)
                    {
                      const auto &e = plan.body_entries[j];
                      k[e.target] += kf * e.weight * kb[e.source];
                    }
                }
              for (const auto &e : plan.diagonal_entries)
                k[e.target] += e.weight * ((1. - am) * c0 * M[e.source] + kf * c1 * C[e.source]);
              for (const int i : plan.unit_entries)
                k[i] += 1.;
            }
          else
            {
              for (unsigned int b = 0; b < bodies.size(); ++b)
                {
                  const auto &Kb = body_tangents[b];
                  for (int col = 0; col < Kb.outerSize(); ++col)
                    for (Eigen::SparseMatrix<double>::InnerIterator e(Kb, col); e; ++e)
                      triplets.emplace_back(offsets[b] + e.row(),
                                            offsets[b] + e.col(),
                                            kf * e.value());
                }
              for (unsigned int i = 0; i < total_dofs; ++i)
                triplets.emplace_back(i, i, (1. - am) * c0 * M[i] + kf * c1 * C[i]);
              triplets.insert(triplets.end(), coupling_triplets.begin(), coupling_triplets.end());
              // the curvature of the constraints: R - G^T mu has the tangent K - mu d^2g/du^2
              for (std::size_t j = 0; j < rows.size(); ++j)
                for (const auto &[i, k, h] : rows[j].curvature)
                  triplets.emplace_back(i, k, -mu[j] * h);
              for (auto &t : triplets)
                if (fixed[t.row()] || fixed[t.col()])
                  t = Eigen::Triplet<double>(t.row(), t.col(), 0.);
              for (const auto &c : constraints)
                triplets.emplace_back(c.first, c.first, 1.);
              K.resize(total_dofs, total_dofs);
              K.setFromTriplets(triplets.begin(), triplets.end());
              if (has_linear)
                {
                  // T^T K T mixes the extrapolated rows into their masters, prescribed ones too:
                  // drop the prescribed rows and columns and add the unit rows built once
                  Eigen::SparseMatrix<double> KT = K * T;
                  K                              = T_transpose * KT;
                  K.prune([&](const Eigen::Index i, const Eigen::Index j, const double) {
                    return !(fixed[i] || fixed[j]);
                  });
                  K += unit_rows;
                }
            }
          const Eigen::Index m = rows.size();
          if (m > 0)
            {
              // saddle point [K -G^T; G 0]: G's columns in the solved numbering (G T), none
              // at prescribed dofs
              std::vector<Eigen::Triplet<double>> g;
              for (Eigen::Index j = 0; j < m; ++j)
                for (const auto &[dof, c] : rows[j].gradient)
                  g.emplace_back(j, dof, c);
              Eigen::SparseMatrix<double> G(m, total_dofs);
              G.setFromTriplets(g.begin(), g.end());
              if (has_linear)
                G = G * T;
              G.prune(
                [&](const Eigen::Index, const Eigen::Index j, const double) { return !fixed[j]; });
              g.clear();
              double diagonal = 0.;
              for (int col = 0; col < K.outerSize(); ++col)
                for (Eigen::SparseMatrix<double>::InnerIterator e(K, col); e; ++e)
                  {
                    g.emplace_back(e.row(), e.col(), e.value());
                    if (e.row() == e.col())
                      diagonal = std::max(diagonal, std::abs(e.value()));
                  }
              // G du + eps dmu = -g: a compliance far below G K^-1 G^T (about 1 / K_ii) that
              // keeps dependent rows (two nodes held on each other's facets) solvable; it
              // vanishes with dmu at convergence, where g = 0
              const double eps = diagonal > 0. ? 1e-6 / diagonal : 0.;
              for (Eigen::Index j = 0; j < m; ++j)
                g.emplace_back(total_dofs + j, total_dofs + j, eps);
              for (int col = 0; col < G.outerSize(); ++col)
                for (Eigen::SparseMatrix<double>::InnerIterator e(G, col); e; ++e)
                  {
                    g.emplace_back(total_dofs + e.row(), e.col(), e.value());
                    g.emplace_back(e.col(), total_dofs + e.row(), -e.value());
                  }
              K.resize(total_dofs + m, total_dofs + m);
              K.setFromTriplets(g.begin(), g.end());
            }
          // contact terms change the pattern from step to step
          const bool has_coupling = !coupling_triplets.empty() || m > 0;
          if (has_coupling || pattern_has_coupling)
            solver.reanalyse();
          pattern_has_coupling = has_coupling;
          build_timer.reset();
          try
            {
              ScopedTimer timer(stats.factorization, stats.n_factorizations);
              tangent_reusable = false;
              solver.factorize(K,
                               symmetric && m == 0,
                               "Newmark: the effective stiffness is singular");
              ++factorizations;
              stats.n_indefinite = solver.n_cholesky_refused();
            }
          catch (const SolverError &)
            {
              return false;
            }
          tangent_reusable = !has_coupling;
          tangent_dt       = dt;
          refresh          = !settings.reuse_tangent;
          ScopedTimer solve_timer(stats.solve, stats.n_solves);
          if (m > 0)
            {
              Eigen::VectorXd rhs(total_dofs + m);
              rhs.head(total_dofs) = -R;
              for (Eigen::Index j = 0; j < m; ++j)
                rhs[total_dofs + j] = -rows[j].value;
              const Eigen::VectorXd x_mu = solver.solve(rhs);
              du                         = x_mu.head(total_dofs);
              mu += x_mu.tail(m);
            }
          else
            du = solver.solve(-R);
          if (has_linear)
            du = T * du;
          if (!du.allFinite())
            return false;
          if (log)
            {
              Eigen::Index where;
              const double largest = du.cwiseAbs().maxCoeff(&where);
              unsigned int body    = 0;
              while (body + 1 < bodies.size() && offsets[body + 1] <= where)
                ++body;
              *log << "               largest update " << std::scientific << std::setprecision(2)
                   << largest << std::defaultfloat << " at body " << body << " vertex "
                   << (where - offsets[body]) / 3 << std::endl;
            }
          u += du;
        }
      return false;
    }

    void
    NewmarkSolver::build_plan(const std::vector<Eigen::SparseMatrix<double>> &body_tangents,
                              const std::vector<bool>                        &fixed)
    {
      // K_red(a, b) = sum T_ia K_ij T_jb over the free rows and columns (the general path
      // zeroes the prescribed ones before and prunes them after the product)
      auto spread = [&](const int i, const int j, auto &&add) {
        if (fixed[i] || fixed[j])
          return;
        for (Eigen::SparseMatrix<double>::InnerIterator ta(T_transpose, i); ta; ++ta)
          for (Eigen::SparseMatrix<double>::InnerIterator tb(T_transpose, j); tb; ++tb)
            if (!fixed[ta.row()] && !fixed[tb.row()])
              add(ta.row(), tb.row(), ta.value() * tb.value());
      };
      std::vector<std::tuple<int, int, int, double>> body, diagonal;
      plan.body_value_offsets.assign(1, 0);
      plan.body_entry_offsets.assign(1, 0);
      for (unsigned int b = 0; b < bodies.size(); ++b)
        {
          const auto &Kb   = body_tangents[b];
          const int   base = plan.body_value_offsets.back();
          for (int col = 0; col < Kb.outerSize(); ++col)
            for (int k = Kb.outerIndexPtr()[col]; k < Kb.outerIndexPtr()[col + 1]; ++k)
              spread(offsets[b] + Kb.innerIndexPtr()[k],
                     offsets[b] + col,
                     [&](const int a, const int c, const double w) {
                       body.emplace_back(a, c, base + k, w);
                     });
          plan.body_value_offsets.push_back(base + Kb.nonZeros());
          plan.body_entry_offsets.push_back(body.size());
        }
      for (unsigned int i = 0; i < total_dofs; ++i)
        spread(i, i, [&](const int a, const int c, const double w) {
          diagonal.emplace_back(a, c, i, w);
        });
      std::vector<Eigen::Triplet<double>> t;
      for (const auto &[a, c, src, w] : body)
        t.emplace_back(a, c, 0.);
      for (const auto &[a, c, src, w] : diagonal)
        t.emplace_back(a, c, 0.);
      std::vector<int> units;
      for (unsigned int i = 0; i < total_dofs; ++i)
        if (linearly_constrained[i] || fixed[i])
          {
            t.emplace_back(i, i, 0.);
            units.push_back(i);
          }
      plan.pattern.resize(total_dofs, total_dofs);
      plan.pattern.setFromTriplets(t.begin(), t.end());
      plan.pattern.makeCompressed();
      const auto index = [&](const int a, const int c) {
        const int *first = plan.pattern.innerIndexPtr() + plan.pattern.outerIndexPtr()[c];
        const int *last  = plan.pattern.innerIndexPtr() + plan.pattern.outerIndexPtr()[c + 1];
        return int(std::lower_bound(first, last, a) - plan.pattern.innerIndexPtr());
      };
      plan.body_entries.clear();
      plan.diagonal_entries.clear();
      plan.unit_entries.clear();
      for (const auto &[a, c, src, w] : body)
        plan.body_entries.push_back({src, index(a, c), w});
      for (const auto &[a, c, src, w] : diagonal)
        plan.diagonal_entries.push_back({src, index(a, c), w});
      for (const int i : units)
        plan.unit_entries.push_back(index(i, i));
      plan.ready = true;
    }

    double
    NewmarkSolver::kinetic_energy(const Eigen::VectorXd &v) const
    {
      return 0.5 * v.dot(M.cwiseProduct(v));
    }

    double
    NewmarkSolver::strain_energy(const Eigen::VectorXd &u) const
    {
      double e = 0.;
      for (unsigned int b = 0; b < bodies.size(); ++b)
        e += bodies[b]->strain_energy(body_part(u, b));
      return e;
    }

    void
    NewmarkSolver::accept(const Eigen::VectorXd &u)
    {
      for (unsigned int b = 0; b < bodies.size(); ++b)
        bodies[b]->accept_state(body_part(u, b));
    }
  } // namespace shell
} // namespace valvefsi
