// Contact response "restitution" (thesis 2.3).
#include <valvefsi/core/exceptions.h>

#include <valvefsi/contact/response.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace valvefsi
{
  namespace contact
  {
    /**
     * Thesis 2.3: a node found behind a triangle at the end of the step is projected onto it
     * (impenetrability), then node A and the point B of the triangle exchange normal momentum
     * as two particles with coefficient of restitution e (eq. 2.35), m_B = m1 + m2 + m3 (eq.
     * 2.41) and v_B the mass-weighted normal velocity of the vertices (eq. 2.42); tangential
     * velocities are kept. The vertices then take B's new normal velocity (eq. 2.40, 'equal')
     * or all receive the change of B's velocity ('shift', the default: the same momentum, and
     * for e = 1 the kinetic energy of the vertices is conserved, which eq. 2.40 is not when they
     * move at different speeds).
     */
    class RestitutionResponse : public ContactResponse
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        prm.declare_entry("coefficient of restitution",
                          "0",
                          dealii::Patterns::Double(0., 1.),
                          "e: 0 perfectly inelastic (the valve studies), 1 elastic.");
        prm.declare_entry("triangle velocities",
                          "shift",
                          dealii::Patterns::Selection("shift|equal"),
                          "How the triangle's vertices receive B's new normal velocity: 'shift' "
                          "adds its change to each vertex, 'equal' sets each to it (thesis eq. "
                          "2.40).");
        prm.declare_entry("projection energy",
                          "exact",
                          dealii::Patterns::Selection("exact|estimate|ignore"),
                          "Projecting a node back onto the triangle moves it against the net "
                          "force on it and changes the potential energy (thesis 2.3). exact: "
                          "the change of strain energy of the body minus the work of the "
                          "external forces is taken from the kinetic energy of the impact (a "
                          "smaller effective e, never below 0); estimate: the same with the "
                          "first-order change -m_A a_A . dx_A; ignore: as in the thesis.");
        prm.declare_entry("unpaid projection energy",
                          "carry",
                          dealii::Patterns::Selection("carry|drop"),
                          "An impact can take at most its own e^2 mu v_rel^2 / 2 for a "
                          "projection's energy (e' = 0). drop: the rest stays in the system; "
                          "carry: it is asked of the following impacts (predicted or after a "
                          "projection) until paid. Only with 'projection energy' exact or "
                          "estimate, and only where e > 0.");
        prm.declare_entry("projection",
                          "node",
                          dealii::Patterns::Selection("node|shared"),
                          "node: a penetrating node is moved onto the triangle (thesis 2.3); "
                          "shared: node and triangle vertices move towards each other in "
                          "inverse proportion to their masses (barycentric weights for the "
                          "triangle; strongly prescribed vertices stay), which keeps the "
                          "centre of mass (measured: no better for the valve, a larger "
                          "energy drift for the sphere impacts; doc/contact-benchmarks.md).");
        prm.declare_entry("acceleration after projection",
                          "keep",
                          dealii::Patterns::Selection("consistent|contact|keep"),
                          "After a projection, accelerations are recomputed from the equation "
                          "of motion (consistent), or the normal acceleration of A into the "
                          "triangle is set to that of B (contact), or left (keep).");
        prm.declare_entry("impacts",
                          "predicted",
                          dealii::Patterns::Selection("predicted|end of step"),
                          "end of step: momenta are exchanged after the node has penetrated and "
                          "been projected back (thesis 2.3); predicted: also before a step, for "
                          "every approaching pair whose gap would close within it (d + dt v_n + "
                          "dt^2 a_n / 2 < 0), so that most impacts need no projection (which "
                          "changes the strain energy). Penetrations that remain are projected "
                          "either way.");
        prm.declare_entry("resting contact",
                          "none",
                          dealii::Patterns::Selection("none|constraint"),
                          "none: contact acts only through impacts and projections (thesis "
                          "2.3); a pressed contact (the closed valve) then penetrates in every "
                          "step and is projected back. constraint: a pair that met in a step "
                          "(projected, or held) is held at zero gap in the next step's Newton "
                          "solve by a Lagrange multiplier (the normal contact force) while that "
                          "force pushes; it is released when it would pull, a node that ends "
                          "the step behind another triangle is added and the step solved again "
                          "(a few times at most; what is left is projected), and the momentum "
                          "exchange with e acts on the held pairs at the end of the step.");
      }
      explicit RestitutionResponse(dealii::ParameterHandler &prm)
        : e(prm.get_double("coefficient of restitution"))
        , equal(prm.get("triangle velocities") == "equal")
        , predicted(prm.get("impacts") == "predicted")
        , compensate(prm.get("projection energy") != "ignore")
        , exact_energy(prm.get("projection energy") == "exact")
        , acceleration(prm.get("acceleration after projection"))
        , shared(prm.get("projection") == "shared")
        , carry_debt(prm.get("unpaid projection energy") == "carry" && compensate)
        , resting_mode(prm.get("resting contact") == "constraint")
      {}

      bool
      has_constraints() const override
      {
        return resting_mode;
      }

      /// A held pair sits at zero gap: its side must not be taken from the sign of a
      /// rounding-sized distance at the next step.
      bool
      keeps_sides() const override
      {
        return resting_mode;
      }

      void
      constraints(const Eigen::VectorXd &u, std::vector<shell::StepConstraint> &rows) override
      {
        gather_held();
        b.update(u);
        rows.resize(held.size());
        for (std::size_t j = 0; j < held.size(); ++j)
          {
            const Pair     &p = held[j];
            double          d = 0., w[3];
            Eigen::Vector3d n;
            // the distance to the triangle's plane, with the foot point's barycentric weights
            // not clamped: d is smooth in the positions and -w_k n is its exact derivative by
            // vertex k (clamping the weights of a node held head-on at a vertex of the other
            // leaflet gave a kink there, and Newton stalled at 1e-3 of the force scale in the
            // closed valve at t = 0.328 s, down to dt = 4e-7)
            measure(p, b.surfaces.x, d, w, n);
            auto &row = rows[j];
            row.value = d;
            row.gradient.clear();
            // d = n . (x_A - sum w_k x_k), each position a weighted sum of control vertices
            const auto  &t        = b.surfaces.triangles[p.triangle];
            const int    nodes[4] = {p.node, t[0], t[1], t[2]};
            const double g[4]     = {1., -w[0], -w[1], -w[2]};
            gap_coefficients(nodes, g, coefficient);
            for (const auto &[dof, c] : coefficient)
              for (int r = 0; r < 3; ++r)
                row.gradient.emplace_back(dof + r, c * n[r]);
            // curvature d^2 g / dx^2 of the 4 points (12 x 12, central differences of the exact
            // gradient), spread over the control vertices: without it Newton's tangent misses
            // the turn of a held facet under a large contact force (the asymmetric cycle
            // stalled at 2e-3 .. 4e-6 of the force scale at 0.7414 s)
            row.curvature.clear();
            Eigen::Vector3d X[4];
            for (int i = 0; i < 4; ++i)
              X[i] = b.surfaces.x[nodes[i]];
            const double                  h = 1e-6 * (X[2] - X[1]).norm();
            Eigen::Matrix<double, 12, 12> H;
            for (int c = 0; c < 12; ++c)
              {
                Eigen::Matrix<double, 12, 1> gp, gm;
                X[c / 3][c % 3] += h;
                plane_gap_gradient(X, p.side, gp);
                X[c / 3][c % 3] -= 2. * h;
                plane_gap_gradient(X, p.side, gm);
                X[c / 3][c % 3] += h;
                H.col(c) = (gp - gm) / (2. * h);
              }
            H = 0.5 * (H + H.transpose()).eval();
            for (int i = 0; i < 4; ++i)
              for (const auto &si : b.stencil[nodes[i]])
                for (int k = 0; k < 4; ++k)
                  for (const auto &sk : b.stencil[nodes[k]])
                    for (int r = 0; r < 3; ++r)
                      for (int q = 0; q < 3; ++q)
                        if (const double v = si.w * sk.w * H(3 * i + r, 3 * k + q); v != 0.)
                          row.curvature.emplace_back(si.dof + r, sk.dof + q, v);
          }
      }

      void
      constraint_values(const Eigen::VectorXd &u, std::vector<double> &values) override
      {
        gather_held();
        b.update(u);
        values.resize(held.size());
        for (std::size_t j = 0; j < held.size(); ++j)
          {
            double          w[3];
            Eigen::Vector3d n;
            measure(held[j], b.surfaces.x, values[j], w, n); // as constraints() does
          }
      }

      void
      take_multipliers(const std::vector<double> &mu) override
      {
        if (mu.size() == held.size())
          held_mu = mu;
      }

      /// Resting contacts: held pairs whose force would pull are released, and a node that
      /// ended behind a triangle it is not held on (by more than 1 % of the touch distance) is
      /// held on it; true if the set changed (the step is then solved again).
      bool
      revise(const Eigen::VectorXd &u) override
      {
        if (!resting_mode)
          return false;
        gather_held();
        b.update(u);
        const auto        released = pulling(b.surfaces.x);
        bool              changed  = false;
        std::vector<Pair> keep;
        for (std::size_t j = 0; j < held.size(); ++j)
          if (released[j])
            changed = true;
          else if (const int q = handover(held[j]); q >= 0)
            {
              keep.push_back(pairs[q]);
              changed = true;
            }
          else
            keep.push_back(held[j]);
        {
          // a pair handed over can be one the node holds already
          std::set<std::pair<int, int>> seen;
          std::vector<Pair>             unique;
          for (const auto &p : keep)
            if (seen.insert({p.node, p.triangle}).second)
              unique.push_back(p);
          keep.swap(unique);
        }
        const double                  tolerance = 1e-2 * settings.touch_distance;
        std::map<int, Hit>            hits      = penetrations(b.surfaces.x, tolerance);
        std::set<std::pair<int, int>> have;
        for (const auto &p : keep)
          have.insert({p.node, p.triangle});
        for (const auto &[node, hit] : hits)
          if (!have.count({node, hit.p.triangle}))
            {
              if (admissible_hold(hit.p, keep))
                keep.push_back(hit.p);
              else if (const int j = coplanar_hold(hit.p, keep); j >= 0)
                keep[j] = hit.p; // slid onto the next facet of a flat patch: held on that one
              else
                continue;
              changed = true;
            }
        held = keep;
        held_mu.assign(held.size(), 0.);
        return changed;
      }

      bool
      needs_consistent_acceleration() const override
      {
        return acceleration == "consistent";
      }

      bool
      predict(const Eigen::VectorXd &,
              Eigen::VectorXd       &v,
              const Eigen::VectorXd &a,
              const double           dt) override
      {
        if (!predicted)
          return false;
        // positions are those of begin_step (x_old)
        std::map<int, std::pair<Pair, double>> first; // node -> pair, gap
        for (const auto &p : pairs)
          {
            double          d, w[3];
            Eigen::Vector3d n;
            if (!measure(p, x_old, d, w, n) || d < 0.)
              continue;
            const auto &t    = b.surfaces.triangles[p.triangle];
            double      mB   = 0.;
            double      vrel = b.value(v, p.node).dot(n);
            double      arel = b.value(a, p.node).dot(n);
            for (const int k : t)
              mB += b.mass[k];
            if (!(mB > 0.))
              continue;
            for (const int k : t)
              {
                vrel -= b.mass[k] / mB * b.value(v, k).dot(n);
                arel -= b.mass[k] / mB * b.value(a, k).dot(n);
              }
            if (!(vrel < 0.) || d + dt * vrel + 0.5 * dt * dt * arel >= 0.)
              continue;
            auto it = first.find(p.node);
            if (it == first.end() || d < it->second.second)
              first[p.node] = {p, d};
          }
        unsigned int n_exchanged = 0;
        for (const auto &[node, pd] : first)
          {
            double          d, w[3];
            Eigen::Vector3d n;
            measure(pd.first, x_old, d, w, n);
            if (exchange(node, b.surfaces.triangles[pd.first.triangle], n, v, step_energy))
              ++n_exchanged;
          }
        n_predicted = n_exchanged;
        return n_exchanged > 0;
      }

    protected:
      /// Normal momentum exchange of node A with point B of triangle t (eqs. 2.35, 2.41, 2.42);
      /// false if they separate already.
      bool
      exchange(const int                 node,
               const std::array<int, 3> &t,
               const Eigen::Vector3d    &n,
               Eigen::VectorXd          &v,
               double                   &energy_change,
               const double              projection_energy = 0.)
      {
        const double mA = b.mass[node];
        double       mB = 0., pB = 0.;
        for (const int k : t)
          {
            mB += b.mass[k];
            pB += b.mass[k] * b.value(v, k).dot(n);
          }
        if (!(mA > 0.) || !(mB > 0.))
          return false;
        const double vA = b.value(v, node).dot(n), vB = pB / mB;
        if (vA - vB >= 0.)
          {
            if (carry_debt)
              energy_debt += std::max(0., projection_energy);
            return false; // already separating
          }
        // an impact with restitution e loses mu (1 - e^2) v_rel^2 / 2 of kinetic energy; a
        // projection that raised the potential energy by E_p asks for the loss to grow by E_p,
        // at most to e' = 0; with 'carry' what this impact cannot take is asked of later ones
        double       e_eff   = e;
        const double mu      = mA * mB / (mA + mB);
        const double w_rel   = 0.5 * mu * (vA - vB) * (vA - vB);
        double       request = std::max(0., projection_energy);
        if (carry_debt)
          request += energy_debt;
        if (request > 0.) // w_rel > 0: A and B approach each other
          {
            const double taken = std::min(request, e * e * w_rel);
            e_eff              = std::sqrt(std::max(0., e * e - taken / w_rel));
            if (carry_debt)
              energy_debt = request - taken;
          }
        const double vA_new = ((mA - e_eff * mB) * vA + mB * (1. + e_eff) * vB) / (mA + mB);
        const double vB_new = (mA * (1. + e_eff) * vA + (mB - e_eff * mA) * vB) / (mA + mB);
        double       ke0    = 0.5 * mA * b.value(v, node).squaredNorm(), ke1;
        for (const int k : t)
          ke0 += 0.5 * b.mass[k] * b.value(v, k).squaredNorm();
        b.shift(v, node, (vA_new - vA) * n);
        ke1 = 0.5 * mA * b.value(v, node).squaredNorm();
        for (const int k : t)
          {
            const double vk = b.value(v, k).dot(n);
            b.shift(v, k, (equal ? vB_new - vk : vB_new - vB) * n);
            ke1 += 0.5 * b.mass[k] * b.value(v, k).squaredNorm();
          }
        energy_change += ke1 - ke0;
        return true;
      }

      bool
      correct(Eigen::VectorXd   &u,
              Eigen::VectorXd   &v,
              Eigen::VectorXd   &a,
              ContactStatistics &stats) override
      {
        stats.predicted     = n_predicted;
        stats.energy_change = step_energy;
        n_predicted         = 0;
        step_energy         = 0.;
        // Projections are done node by node; a later one can move a triangle that an earlier
        // node was put on (three leaflets meeting at the valve's centre), so the pass is
        // repeated on what is left, a few times at most.
        for (unsigned int pass = 0; pass < 20; ++pass)
          {
            const unsigned int corrected_before = stats.corrected;
            // per node the penetrated triangle closest to the surface
            // (held pairs end within the solver's tolerance of zero gap: not projected)
            std::map<int, Hit> hits =
              penetrations(b.surfaces.x, resting_mode ? 1e-3 * settings.touch_distance : 0.);
            auto      &x     = b.surfaces.x;
            const bool exact = exact_energy && b.strain_energy;
            for (const auto &[node, hit] : hits)
              {
                double          d, w[3];
                Eigen::Vector3d n;
                // re-measure: an earlier correction may have moved this triangle
                if (!measure(hit.p, x, d, w, n) || !(d < 0.))
                  continue;
                const auto &tri = b.surfaces.triangles[hit.p.triangle];
                // impenetrability: the node (and with 'shared' the triangle) moves along n
                // until the gap closes; moves[k] = (contact node, displacement)
                std::array<std::pair<int, Eigen::Vector3d>, 4> moves;
                unsigned int                                   n_moves = 0;
                if (shared)
                  {
                    // shares inversely proportional to the masses (the centre of mass stays;
                    // a strongly prescribed vertex does not move): the linearised constraint
                    // d + dx_A.n - sum w_k dx_k.n = 0 with dx = lambda grad C / m
                    auto inverse_mass = [&](const int k) {
                      return b.fixed[k] || !(b.mass[k] > 0.) ? 0. : 1. / b.mass[k];
                    };
                    double denominator = inverse_mass(node);
                    for (int k = 0; k < 3; ++k)
                      denominator += w[k] * w[k] * inverse_mass(tri[k]);
                    if (!(denominator > 0.))
                      continue;
                    const double lambda = -d / denominator;
                    moves[n_moves++]    = {node, lambda * inverse_mass(node) * n};
                    for (int k = 0; k < 3; ++k)
                      if (inverse_mass(tri[k]) > 0.)
                        moves[n_moves++] = {tri[k], -lambda * w[k] * inverse_mass(tri[k]) * n};
                  }
                else
                  moves[n_moves++] = {node, -d * n};
                // vertices per body whose elements' strain energy the moves change
                std::map<int, std::vector<int>> patch;
                if (exact)
                  for (unsigned int k = 0; k < n_moves; ++k)
                    for (const auto &sw : b.stencil[moves[k].first])
                      patch[b.surfaces.node_body[moves[k].first]].push_back(sw.vertex);
                auto patch_energy = [&]() {
                  double E = 0.;
                  for (const auto &[body, vertices] : patch)
                    E += b.strain_energy(u, body, vertices);
                  return E;
                };
                const double E_before = exact ? patch_energy() : 0.;
                // at a converged step the net force on a node is -(m a + c v): a move dx
                // raises the potential energy by about -m a . dx (the estimate), or exactly by
                // the change of strain energy minus the work of the external forces
                double Ep = 0.;
                for (unsigned int k = 0; k < n_moves; ++k)
                  {
                    const auto &[j, dx] = moves[k];
                    if (compensate && !exact)
                      Ep -= b.mass[j] * b.value(a, j).dot(dx);
                    if (exact && external_force.size())
                      Ep -= b.shift_work(external_force, j, dx);
                    b.shift(u, j, dx);
                    if (!b.limit_surface)
                      x[j] += dx;
                  }
                if (b.limit_surface)
                  b.update(u); // the stencils overlap: neighbouring nodes moved too
                if (exact)
                  Ep += patch_energy() - E_before;
                ++stats.corrected;
                projected.push_back(hit.p);
                exchange(node, tri, n, v, stats.energy_change, Ep);
                // the contact force cancels the normal acceleration of A into the triangle
                double mB = 0., aB = 0.;
                for (const int k : tri)
                  {
                    mB += b.mass[k];
                    aB += b.mass[k] * b.value(a, k).dot(n);
                  }
                if (mB > 0. && acceleration == "contact")
                  {
                    aB /= mB;
                    const double aA = b.value(a, node).dot(n);
                    if (aA < aB)
                      b.shift(a, node, (aB - aA) * n);
                  }
              }
            if (stats.corrected == corrected_before)
              break;
          }
        bool held_exchange = false;
        if (resting_mode)
          {
            // the held pairs meet as an impact with e (relative normal velocity 0 for e = 0),
            // and stay held at the next step with those put on a triangle now
            gather_held();
            if (stats.corrected > 0)
              b.update(u);
            std::vector<Pair> next;
            const auto        pull = pulling(b.surfaces.x);
            for (std::size_t j = 0; j < held.size(); ++j)
              if (!pull[j])
                {
                  double          d = 0., w[3];
                  Eigen::Vector3d n;
                  plane_gap(held[j], b.surfaces.x, d, w, n);
                  const auto &tri = b.surfaces.triangles[held[j].triangle];
                  held_exchange |= exchange(held[j].node, tri, n, v, stats.energy_change);
                  // and a common normal acceleration (momentum kept): with the gap held at
                  // zero, a relative one left in a_n would make the Newmark update of the next
                  // step overshoot and its contact force alternate in sign
                  const double mA = b.mass[held[j].node];
                  double       mB = 0., aB = 0.;
                  for (const int k : tri)
                    {
                      mB += b.mass[k];
                      aB += b.mass[k] * b.value(a, k).dot(n);
                    }
                  if (mA > 0. && mB > 0.)
                    {
                      aB /= mB;
                      const double aA     = b.value(a, held[j].node).dot(n);
                      const double common = (mA * aA + mB * aB) / (mA + mB);
                      b.shift(a, held[j].node, (common - aA) * n);
                      for (const int k : tri)
                        b.shift(a, k, (common - aB) * n);
                    }
                  next.push_back(held[j]);
                }
            for (const auto &p : projected)
              if (admissible_hold(p, next))
                next.push_back(p);
            resting.clear();
            for (const auto &p : next)
              resting.insert({p.node, p.triangle});
            stats.held = next.size();
          }
        projected.clear();
        return stats.corrected > 0 || stats.predicted > 0 || held_exchange;
      }

    private:
      double       e;
      bool         equal, predicted, compensate, exact_energy;
      std::string  acceleration;
      bool         shared, carry_debt, resting_mode;
      double       energy_debt = 0.; // projection energy no impact could take yet (J)
      unsigned int n_predicted = 0;
      double       step_energy = 0.;

      struct Hit
      {
        Pair   p;
        double d;
      };
      /// Per node the triangle it is behind (deeper than @p tolerance, projection inside the
      /// triangle) that is closest to the surface.
      std::map<int, Hit>
      penetrations(const std::vector<Eigen::Vector3d> &x, const double tolerance) const
      {
        std::map<int, Hit> hits;
        for (const auto &p : pairs)
          {
            double          d, w[3];
            Eigen::Vector3d n;
            if (!measure(p, x, d, w, n) || !(d < -tolerance) || -d >= settings.search_distance)
              continue;
            auto it = hits.find(p.node);
            if (it == hits.end() || d > it->second.d)
              hits[p.node] = {p, d};
          }
        return hits;
      }

      /// Gap of pair p to its triangle's plane with the projection's weights clamped to the
      /// triangle (for spreading impulses and forces over its vertices); false for a
      /// degenerate triangle.
      bool
      plane_gap(const Pair                         &p,
                const std::vector<Eigen::Vector3d> &x,
                double                             &d,
                double                              w[3],
                Eigen::Vector3d                    &n) const
      {
        d = std::numeric_limits<double>::quiet_NaN();
        if (!measure(p, x, d, w, n))
          {
            if (!std::isfinite(d))
              {
                d    = 0.;
                w[0] = w[1] = w[2] = 1. / 3.;
                n.setZero();
                return false;
              }
            double sum = 0.;
            for (int i = 0; i < 3; ++i)
              sum += (w[i] = std::max(0., w[i]));
            for (int i = 0; i < 3; ++i)
              w[i] = sum > 0. ? w[i] / sum : 1. / 3.;
          }
        return true;
      }

      /// Can pair p be held besides the held pairs @p others? Its node must move (not
      /// strongly prescribed), and its triangle's plane must differ from those of the node's
      /// other held pairs by more than 0.8 degree (equal planes give dependent constraints).
      bool
      admissible_hold(const Pair &p, const std::vector<Pair> &others) const
      {
        if (!(b.weight_norm[p.node] > 0.))
          return false;
        for (const auto &q : others)
          if (q.node == p.node && q.triangle == p.triangle)
            return false;
        return coplanar_hold(p, others) < 0;
      }

      /// A held node whose foot point left its triangle by more than 5 % of the weights is
      /// handed over to the triangle of the step it is now over (the plane of the old one
      /// extends beyond its edges): index in pairs of that pair (nearest plane, within the
      /// touch distance), or -1 if it stays.
      int
      handover(const Pair &p) const
      {
        double          d, w[3];
        Eigen::Vector3d n;
        measure(p, b.surfaces.x, d, w, n);
        if (std::min({w[0], w[1], w[2]}) >= -0.05)
          return -1;
        int    best   = -1;
        double best_d = settings.touch_distance;
        for (std::size_t i = 0; i < pairs.size(); ++i)
          if (pairs[i].node == p.node && pairs[i].triangle != p.triangle)
            {
              double          di, wi[3];
              Eigen::Vector3d ni;
              if (measure(pairs[i], b.surfaces.x, di, wi, ni) && std::abs(di) < best_d)
                {
                  best   = i;
                  best_d = std::abs(di);
                }
            }
        return best;
      }

      /// Gradient of the signed distance of X[0] to the plane of X[1..3] (normal times side)
      /// with respect to the 12 coordinates: n, -w_1 n, -w_2 n, -w_3 n.
      static void
      plane_gap_gradient(const Eigen::Vector3d         X[4],
                         const double                  side,
                         Eigen::Matrix<double, 12, 1> &g)
      {
        const Eigen::Vector3d e1 = X[2] - X[1], e2 = X[3] - X[1];
        Eigen::Vector3d       n = e1.cross(e2);
        n *= side / n.norm();
        const Eigen::Vector3d r = X[0] - X[1];
        const Eigen::Vector3d q = r - r.dot(n) * n;
        const double          a = e1.dot(e1), bb = e1.dot(e2), c = e2.dot(e2);
        const double          r1 = q.dot(e1), r2 = q.dot(e2), det = a * c - bb * bb;
        const double          xi = (c * r1 - bb * r2) / det, eta = (a * r2 - bb * r1) / det;
        g.segment<3>(0) = n;
        g.segment<3>(3) = -(1. - xi - eta) * n;
        g.segment<3>(6) = -xi * n;
        g.segment<3>(9) = -eta * n;
      }

      /// Index in @p others of a held pair of p's node whose plane is within 0.8 degree of
      /// p's (-1 if none).
      int
      coplanar_hold(const Pair &p, const std::vector<Pair> &others) const
      {
        const auto &x      = b.surfaces.x;
        auto        normal = [&](const Pair &q) {
          const auto &t = b.surfaces.triangles[q.triangle];
          return (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).normalized();
        };
        const Eigen::Vector3d n = normal(p);
        for (std::size_t j = 0; j < others.size(); ++j)
          if (others[j].node == p.node && others[j].triangle != p.triangle &&
              std::abs(normal(others[j]).dot(n)) > 0.9999)
            return j;
        return -1;
      }

      /// Per held pair: is it to be released? The normal contact force each node takes from
      /// all held pairs, as the held node and as a vertex of a held triangle (weighted), is
      /// summed (> 0 pushing). Where two surfaces are pressed together and held both ways
      /// (each node on the other's facets) the multipliers alternate in sign from node to
      /// node while these sums are compressive; releasing every pair with a pulling
      /// multiplier took and released the same pairs every few steps (the coarse band
      /// valve: 634 releases in 300 steps). A pair goes only if its own multiplier and its
      /// node's sum both pull.
      std::vector<char>
      pulling(const std::vector<Eigen::Vector3d> &x) const
      {
        std::map<int, double> net;
        for (std::size_t j = 0; j < held.size(); ++j)
          {
            double          d, w[3];
            Eigen::Vector3d n;
            plane_gap(held[j], x, d, w, n);
            net[held[j].node] += held_mu[j];
            for (int k = 0; k < 3; ++k)
              net[b.surfaces.triangles[held[j].triangle][k]] += w[k] * held_mu[j];
          }
        std::vector<char> release(held.size(), 0);
        for (std::size_t j = 0; j < held.size(); ++j)
          release[j] = held_mu[j] < 0. && net[held[j].node] < 0.;
        return release;
      }

      /// The held pairs of this step: the pairs of the resting set that the detection still
      /// sees (once per step).
      void
      gather_held()
      {
        if (held_step == step_count)
          return;
        held_step = step_count;
        held.clear();
        for (const auto &p : pairs)
          if (resting.count({p.node, p.triangle}))
            {
              double          d, w[3];
              Eigen::Vector3d n;
              if (plane_gap(p, x_old, d, w, n) && admissible_hold(p, held))
                held.push_back(p);
            }
        held_mu.assign(held.size(), 0.);
      }

      std::set<std::pair<int, int>>       resting; // (node, triangle) held after the last step
      std::vector<Pair>                   held;    // held in this step
      std::vector<double>                 held_mu; // their multipliers (N) at the last solve
      unsigned int                        held_step = 0;
      std::vector<Pair>                   projected; // put on a triangle in this step
      std::vector<std::pair<int, double>> coefficient;

      void
      save_state(CheckpointWriter &out) const override
      {
        out << energy_debt;
        if (resting_mode)
          {
            out << std::uint64_t(resting.size());
            for (const auto &[node, triangle] : resting)
              out << node << triangle;
          }
      }
      void
      load_state(CheckpointReader &in) override
      {
        in >> energy_debt;
        resting.clear();
        if (resting_mode)
          {
            std::uint64_t n = 0;
            in >> n;
            for (std::uint64_t i = 0; i < n; ++i)
              {
                int node, triangle;
                in >> node >> triangle;
                resting.insert({node, triangle});
              }
          }
      }
    };

    VALVEFSI_REGISTER_CONTACT_RESPONSE(
      RestitutionResponse,
      "restitution",
      "projection of penetrating nodes and exchange of normal momentum with a coefficient of "
      "restitution (thesis 2.3).")
  } // namespace contact
} // namespace valvefsi
