// Contact response "penalty" (thesis eq. 3.6).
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
     * Penalty contact, thesis eq. 3.6: a node at distance d from a triangle (positive on the
     * side it comes from) is pushed along the triangle normal with F = |F_ext| exp(-k d /
     * |F_ext|) for d > 0 and F = |F_ext| - k d for d <= 0, |F_ext| the external force on the
     * node at the start of the step (F = -k d, d <= 0, where there is none); the reaction goes
     * to the triangle's vertices with the barycentric weights of the projection. Forces and
     * their tangent enter the Newton iterations of the step. A node's pairs are fixed at the
     * start of the step: the triangle nearest to it then, and the pairs of the last accepted
     * step that still exert a force (so that no pair's stored energy is released or created
     * by a change of the nearest triangle); d is the distance to a triangle's plane and the
     * weights are clamped to the triangle, so that the force is smooth in the displacements
     * within a step. A watched pair keeps its side from step to step: at rest a penalty
     * contact penetrates by about F / k, and taking the side from the sign of d again would
     * push the node on through the surface.
     */
    class PenaltyResponse : public ContactResponse
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        prm.declare_entry("stiffness",
                          "1e3",
                          dealii::Patterns::Double(0.),
                          "Contact stiffness k of eq. 3.6 (N/m).");
      }
      explicit PenaltyResponse(dealii::ParameterHandler &prm)
        : k(prm.get_double("stiffness"))
      {}

      void
      add_forces(const Eigen::VectorXd               &u,
                 Eigen::VectorXd                     &R,
                 std::vector<Eigen::Triplet<double>> *triplets) override
      {
        if (step_count != chosen_step)
          choose_pairs();
        b.update(u);
        energy = 0.;
        for (const auto &p : chosen)
          {
            double          F, dF, E, w[3];
            Eigen::Vector3d n;
            if (!evaluate(p, b.surfaces.x, F, dF, E, w, n))
              continue;
            energy += E;
            // the force F n on the node and -F w_k n on the triangle's vertices, spread over
            // the control vertices of each (one each on the control net); the same
            // coefficients give the tangent
            const auto  &t        = b.surfaces.triangles[p.triangle];
            const int    nodes[4] = {p.node, t[0], t[1], t[2]};
            const double g[4]     = {1., -w[0], -w[1], -w[2]};
            gap_coefficients(nodes, g, coefficient);
            for (const auto &[dof, c] : coefficient)
              R.segment<3>(dof) -= (F * c) * n;
            if (triplets)
              for (const auto &[di, ci] : coefficient)
                for (const auto &[dj, cj] : coefficient)
                  for (int r = 0; r < 3; ++r)
                    for (int col = 0; col < 3; ++col)
                      triplets->emplace_back(di + r, dj + col, -dF * ci * cj * n[r] * n[col]);
          }
      }

      /// A node that ended behind another watched triangle, deeper (by more than a small
      /// margin) than behind any of its pairs of the step, gets that triangle as one more pair
      /// for this step: with one pair per node, a node that slides over an edge into a concave
      /// fold of the other surface can pass behind the neighbouring triangle unopposed, and
      /// where two nodes meet head on (the nearest point of each is the other, a vertex shared
      /// by several triangles) replacing the pair instead of adding one switched back and forth
      /// between the facets around that vertex while the node went through them.
      bool
      revise(const Eigen::VectorXd &u) override
      {
        if (step_count != chosen_step)
          choose_pairs();
        b.update(u);
        const double                                  margin = depth_margin();
        std::map<int, std::pair<double, std::size_t>> deepest; // node: (depth, pair index)
        for (std::size_t i = 0; i < pairs.size(); ++i)
          {
            double          d = std::numeric_limits<double>::quiet_NaN(), w[3];
            Eigen::Vector3d n;
            if (!measure(pairs[i], b.surfaces.x, d, w, n) || !(d < 0.) ||
                -d >= settings.search_distance)
              continue;
            const auto it = deepest.find(pairs[i].node);
            if (it == deepest.end() || -d > it->second.first)
              deepest[pairs[i].node] = {-d, i};
          }
        // per node the deepest effective penetration of its pairs (tapered beside a triangle)
        std::map<int, double>         own;
        std::set<std::pair<int, int>> have;
        for (const auto &p : chosen)
          {
            double          d = std::numeric_limits<double>::quiet_NaN(), w[3];
            Eigen::Vector3d n;
            const bool      in_own = measure(p, b.surfaces.x, d, w, n);
            const double    depth  = !std::isfinite(d) ? 0.
                                     : in_own          ? std::max(0., -d)
                                              : std::max(0., -d) * edge_taper(p, b.surfaces.x, d, n);
            own[p.node]            = std::max(own[p.node], depth);
            have.insert({p.node, p.triangle});
          }
        bool changed = false;
        for (const auto &[node, dp] : deepest)
          {
            const Pair &q = pairs[dp.second];
            if (have.count({node, q.triangle}) || dp.first <= own[node] + margin)
              continue;
            chosen.push_back(q);
            jump += pair_energy(q, x_old); // it acts from the start of the step
            changed = true;
          }
        return changed;
      }

      double
      stored_energy() const override
      {
        return energy;
      }

      /// Called after each accepted step: its stored energy is the reference for the next
      /// step's jump.
      double
      take_energy_jump() override
      {
        const double j  = jump;
        jump            = 0.;
        accepted_energy = energy;
        accepted_pairs.clear();
        for (const auto &p : chosen)
          accepted_pairs.insert({p.node, p.triangle});
        return j;
      }

      /// A penalty contact at rest penetrates by about F / k: the side of a watched pair must
      /// not be taken from the sign of its distance again at the next step.
      bool
      keeps_sides() const override
      {
        return true;
      }

    protected:
      void
      save_state(CheckpointWriter &out) const override
      {
        out << energy << std::uint64_t(accepted_pairs.size());
        for (const auto &[node, triangle] : accepted_pairs)
          out << node << triangle;
      }
      void
      load_state(CheckpointReader &in) override
      {
        std::uint64_t n = 0;
        in >> energy >> n;
        accepted_energy = energy;
        accepted_pairs.clear();
        for (std::uint64_t i = 0; i < n; ++i)
          {
            int node, triangle;
            in >> node >> triangle;
            accepted_pairs.insert({node, triangle});
          }
      }

    private:
      /**
       * Force F along n, its derivative dF in the gap and the stored energy E of pair p at
       * positions x (all with the edge taper); false if the pair exerts no force. The gap is
       * measured to the plane of the pair's triangle and the force spread with the barycentric
       * weights w of the projection clamped to the triangle: smooth in the positions (a node
       * that crosses a triangle edge within a step does not switch triangles).
       */
      bool
      evaluate(const Pair                         &p,
               const std::vector<Eigen::Vector3d> &x,
               double                             &F,
               double                             &dF,
               double                             &E,
               double                              w[3],
               Eigen::Vector3d                    &n) const
      {
        double     d      = std::numeric_limits<double>::quiet_NaN();
        const bool inside = measure(p, x, d, w, n); // d stays NaN: degenerate
        if (!std::isfinite(d) || -d >= settings.search_distance)
          return false;
        double taper = 1.;
        if (!inside)
          {
            taper = edge_taper(p, x, d, n);
            if (!(taper > 0.))
              return false;
            double sum = 0.;
            for (int i = 0; i < 3; ++i)
              sum += (w[i] = std::max(0., w[i]));
            if (!(sum > 0.))
              return false;
            for (int i = 0; i < 3; ++i)
              w[i] /= sum;
          }
        const double F0 = nodal_external[p.node];
        if (d > 0.)
          {
            // beyond 30 decay lengths F0 / k the force is below 1e-13 F0: such a pair adds
            // nothing but a dense block of zeros (up to 40 x 40 dofs on the limit surfaces)
            // to the tangent
            if (!(F0 > 0.) || k * d > 30. * F0)
              return false;
            const double decay = std::exp(-k * d / F0);
            F                  = F0 * decay;
            dF                 = -k * decay;
            E                  = F0 * F0 / k * decay;
          }
        else
          {
            F  = F0 - k * d;
            dF = -k;
            E  = (F0 > 0. ? F0 * F0 / k : 0.) - F0 * d + 0.5 * k * d * d;
          }
        // (the derivative of the taper is left out of the tangent)
        F *= taper;
        dF *= taper;
        E *= taper;
        return true;
      }

      /// Stored energy of pair p at positions x (0 if it exerts no force).
      double
      pair_energy(const Pair &p, const std::vector<Eigen::Vector3d> &x) const
      {
        double          F, dF, E, w[3];
        Eigen::Vector3d n;
        return evaluate(p, x, F, dF, E, w, n) ? E : 0.;
      }

      /**
       * Factor on the force of a node whose projection onto the plane of its triangle lies
       * outside the triangle, at in-plane distance s from it: (1 - (s / l)^2)^2, zero beyond
       * l = search distance / 4. The plane of one facet is not the surface beyond its edges:
       * on a tight fold a node beside the facet can be far behind that plane without being
       * behind the surface (the neighbouring facet it does penetrate is taken by revise()).
       */
      double
      edge_taper(const Pair                         &p,
                 const std::vector<Eigen::Vector3d> &x,
                 const double                        d,
                 const Eigen::Vector3d              &n) const
      {
        const auto           &t = b.surfaces.triangles[p.triangle];
        const Eigen::Vector3d q = x[p.node] - d * n; // projection onto the plane
        double                xi, eta;
        const double          s =
          (q - closest_point_on_triangle(q, x[t[0]], x[t[1]], x[t[2]], xi, eta)).norm();
        const double r = s / (0.25 * settings.search_distance);
        return r >= 1. ? 0. : (1. - r * r) * (1. - r * r);
      }

      /// Per node the pair of the step: the triangle whose closest point is nearest at the
      /// start of the step (a face, an edge or a vertex of it).
      void
      choose_pairs()
      {
        chosen_step = step_count;
        chosen.clear();
        const double                           tie = 1e-9 * settings.search_distance;
        std::map<int, std::pair<double, Pair>> nearest;
        for (const auto &p : pairs)
          {
            const auto  &t = b.surfaces.triangles[p.triangle];
            double       xi, eta;
            const double dist = (x_old[p.node] - closest_point_on_triangle(x_old[p.node],
                                                                           x_old[t[0]],
                                                                           x_old[t[1]],
                                                                           x_old[t[2]],
                                                                           xi,
                                                                           eta))
                                  .norm();
            // ties (symmetric nets give many) go to the lower triangle index, so that
            // rounding does not decide the pair
            const auto it = nearest.find(p.node);
            if (it == nearest.end() || dist < it->second.first - tie ||
                (dist <= it->second.first + tie && p.triangle < it->second.second.triangle))
              nearest[p.node] = {dist, p};
          }
        // the energy stored at the start of the step with its pairs and F0 against that at
        // the end of the last accepted step, at the same positions
        jump = -accepted_energy;
        for (const auto &[node, dp] : nearest)
          {
            chosen.push_back(dp.second);
            jump += pair_energy(dp.second, x_old);
          }
        // a pair that acted in the last accepted step (the nearest then, or a revised one)
        // stays while it still exerts a force at the start of this step: dropping it would
        // release, and taking it back later would create, its stored energy. Measured on the
        // closed valve: nodes at a crease between two facets alternated between their planes,
        // and a node squeezed between two leaflets at the centre lost and regained (by
        // revise) a pair 16 um deep every four steps; together 2e-3 J/s of contact work.
        for (const auto &p : pairs)
          if (accepted_pairs.count({p.node, p.triangle}) &&
              nearest.at(p.node).second.triangle != p.triangle)
            if (const double E = pair_energy(p, x_old); E > 0.)
              {
                chosen.push_back(p);
                jump += E;
              }
      }

      double                              k;
      double                              energy          = 0.;
      double                              accepted_energy = 0.; // at the last accepted step
      double                              jump            = 0.; // see take_energy_jump()
      std::vector<std::pair<int, double>> coefficient;
      std::vector<Pair>                   chosen;
      unsigned int                        chosen_step = 0;
      /// (node, triangle) of the pairs that acted in the last accepted step
      std::set<std::pair<int, int>> accepted_pairs;
    };

    VALVEFSI_REGISTER_CONTACT_RESPONSE(PenaltyResponse,
                                       "penalty",
                                       "penalty forces of thesis eq. 3.6 with stiffness k.")
  } // namespace contact
} // namespace valvefsi
