#include <valvefsi/contact/detection.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace valvefsi
{
  namespace contact
  {
    Eigen::Vector3d
    closest_point_on_triangle(const Eigen::Vector3d &p,
                              const Eigen::Vector3d &a,
                              const Eigen::Vector3d &b,
                              const Eigen::Vector3d &c,
                              double                &xi,
                              double                &eta)
    {
      // regions of the plane of (a, b, c): the three vertices, the three edges, the interior;
      // decided by the signs of projections onto the edges (Voronoi regions of the features)
      const Eigen::Vector3d ab = b - a, ac = c - a;
      const Eigen::Vector3d ap = p - a;
      const double          d1 = ab.dot(ap), d2 = ac.dot(ap);
      if (d1 <= 0 && d2 <= 0)
        {
          xi = eta = 0;
          return a;
        }
      const Eigen::Vector3d bp = p - b;
      const double          d3 = ab.dot(bp), d4 = ac.dot(bp);
      if (d3 >= 0 && d4 <= d3)
        {
          xi  = 1;
          eta = 0;
          return b;
        }
      const double vc = d1 * d4 - d3 * d2;
      if (vc <= 0 && d1 >= 0 && d3 <= 0)
        {
          xi  = d1 / (d1 - d3);
          eta = 0;
          return a + xi * ab;
        }
      const Eigen::Vector3d cp = p - c;
      const double          d5 = ab.dot(cp), d6 = ac.dot(cp);
      if (d6 >= 0 && d5 <= d6)
        {
          xi  = 0;
          eta = 1;
          return c;
        }
      const double vb = d5 * d2 - d1 * d6;
      if (vb <= 0 && d2 >= 0 && d6 <= 0)
        {
          xi  = 0;
          eta = d2 / (d2 - d6);
          return a + eta * ac;
        }
      const double va = d3 * d6 - d5 * d4;
      if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
        {
          const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
          xi             = 1 - w;
          eta            = w;
          return b + w * (c - b);
        }
      const double scale = 1 / (va + vb + vc);
      xi                 = vb * scale;
      eta                = vc * scale;
      return a + xi * ab + eta * ac;
    }

    namespace
    {
      struct Sphere
      {
        Eigen::Vector3d centre;
        double          radius; // enlarged by the search distance
      };

      std::vector<Sphere>
      bounding_spheres(const SurfaceSet &s, const double search_distance)
      {
        std::vector<Sphere> spheres(s.triangles.size());
        for (std::size_t t = 0; t < s.triangles.size(); ++t)
          {
            const auto           &tri = s.triangles[t];
            const Eigen::Vector3d c   = (s.x[tri[0]] + s.x[tri[1]] + s.x[tri[2]]) / 3;
            double                r2  = 0;
            for (const int v : tri)
              r2 = std::max(r2, (s.x[v] - c).squaredNorm());
            spheres[t] = {c, std::sqrt(r2) + search_distance};
          }
        return spheres;
      }

      /// The exact test of one pair; appends to @p out if the node is near the triangle.
      inline void
      test_pair(const SurfaceSet       &s,
                const int               node,
                const int               t,
                const double            search_distance,
                std::vector<Candidate> &out,
                DetectionStatistics    &stats)
      {
        ++stats.exact_tests;
        const auto &tri = s.triangles[t];
        const auto &a = s.x[tri[0]], &b = s.x[tri[1]], &c = s.x[tri[2]];
        const auto &p = s.x[node];
        Candidate   k;
        k.closest = closest_point_on_triangle(p, a, b, c, k.xi, k.eta);
        k.gap     = (p - k.closest).norm();
        if (k.gap > search_distance)
          return;
        const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
        k.node                  = node;
        k.triangle              = t;
        k.distance              = (p - k.closest).dot(n);
        // inside: the closest point is interior (not on an edge or vertex), i.e. the normal
        // projection of the node falls into the triangle
        constexpr double eps = 1e-12;
        k.inside             = k.xi > eps && k.eta > eps && k.xi + k.eta < 1 - eps;
        out.push_back(k);
      }

      inline bool
      excluded(const SurfaceSet &s, const int node, const int t, const bool self_contact)
      {
        const auto &tri = s.triangles[t];
        if (tri[0] == node || tri[1] == node || tri[2] == node)
          return true;
        return !self_contact && s.node_body[node] == s.triangle_body[t];
      }

      /// Excluded pairs, then the sphere test, then the exact test.
      inline void
      consider_pair(const SurfaceSet          &s,
                    const std::vector<Sphere> &spheres,
                    const int                  node,
                    const int                  t,
                    const double               search_distance,
                    const bool                 self_contact,
                    std::vector<Candidate>    &out,
                    DetectionStatistics       &stats)
      {
        if (excluded(s, node, t, self_contact))
          return;
        ++stats.sphere_tests;
        if ((s.x[node] - spheres[t].centre).squaredNorm() > spheres[t].radius * spheres[t].radius)
          return;
        test_pair(s, node, t, search_distance, out, stats);
      }

      /// Sort by (node, triangle) and keep one candidate per pair.
      void
      sort_candidates(std::vector<Candidate> &c)
      {
        std::sort(c.begin(), c.end(), [](const Candidate &a, const Candidate &b) {
          return a.node != b.node ? a.node < b.node : a.triangle < b.triangle;
        });
        c.erase(std::unique(c.begin(),
                            c.end(),
                            [](const Candidate &a, const Candidate &b) {
                              return a.node == b.node && a.triangle == b.triangle;
                            }),
                c.end());
      }
    } // namespace

    std::vector<Candidate>
    find_contacts(const SurfaceSet       &s,
                  const double            search_distance,
                  const bool              self_contact,
                  DetectionStatistics    *statistics,
                  const std::vector<int> *query_nodes)
    {
      DetectionStatistics    stats;
      std::vector<Candidate> out;
      if (s.triangles.empty() || s.x.empty())
        return out;
      const auto spheres = bounding_spheres(s, search_distance);

      // control cells: hashed uniform grid with the mean enlarged sphere diameter as cell size
      double h = 0;
      for (const auto &sp : spheres)
        h += 2 * sp.radius;
      h /= spheres.size();
      if (!(h > 0))
        h = 1; // degenerate triangles and zero search distance: any cell size will do
      Eigen::Vector3d origin = s.x[0];
      for (const auto &x : s.x)
        origin = origin.cwiseMin(x);
      origin.array() -= h;
      const auto cell_of = [&](const Eigen::Vector3d &x) {
        return std::array<std::int64_t, 3>{
          {static_cast<std::int64_t>(std::floor((x[0] - origin[0]) / h)),
           static_cast<std::int64_t>(std::floor((x[1] - origin[1]) / h)),
           static_cast<std::int64_t>(std::floor((x[2] - origin[2]) / h))}};
      };
      // cell (i, j, k) packed into 21 bits each: exact below 2^21 cells per direction; beyond,
      // distinct cells may share a bucket, which only adds tests (duplicates are removed below)
      const auto key = [](const std::int64_t i, const std::int64_t j, const std::int64_t k) {
        constexpr std::uint64_t mask = (std::uint64_t(1) << 21) - 1;
        return (static_cast<std::uint64_t>(i) & mask) |
               (static_cast<std::uint64_t>(j) & mask) << 21 |
               (static_cast<std::uint64_t>(k) & mask) << 42;
      };
      // two passes (count, fill) into one array: cell -> triangles (compressed rows)
      std::unordered_map<std::uint64_t, std::uint32_t> cell_index;
      cell_index.reserve(2 * spheres.size());
      std::vector<std::uint32_t>               count;
      std::vector<std::array<std::int64_t, 6>> boxes(spheres.size());
      for (std::size_t t = 0; t < spheres.size(); ++t)
        {
          const auto lo = cell_of(spheres[t].centre.array() - spheres[t].radius);
          const auto hi = cell_of(spheres[t].centre.array() + spheres[t].radius);
          boxes[t]      = {{lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]}};
          for (auto i = lo[0]; i <= hi[0]; ++i)
            for (auto j = lo[1]; j <= hi[1]; ++j)
              for (auto k = lo[2]; k <= hi[2]; ++k)
                {
                  const auto [it, inserted] =
                    cell_index.emplace(key(i, j, k), static_cast<std::uint32_t>(count.size()));
                  if (inserted)
                    count.push_back(0);
                  ++count[it->second];
                }
        }
      std::vector<std::uint32_t> start(count.size() + 1, 0);
      for (std::size_t c = 0; c < count.size(); ++c)
        start[c + 1] = start[c] + count[c];
      std::vector<std::uint32_t> members(start.back());
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t t = 0; t < spheres.size(); ++t)
        {
          const auto &b = boxes[t];
          for (auto i = b[0]; i <= b[3]; ++i)
            for (auto j = b[1]; j <= b[4]; ++j)
              for (auto k = b[2]; k <= b[5]; ++k)
                members[fill[cell_index.at(key(i, j, k))]++] = static_cast<std::uint32_t>(t);
        }
      stats.control_cells = count.size();

      // bounding box of every body's triangles, enlarged by the search distance: without
      // self-contact a node outside the boxes of all other bodies has nothing to test
      int n_bodies = 0;
      for (const int b : s.triangle_body)
        n_bodies = std::max(n_bodies, b + 1);
      for (const int b : s.node_body)
        n_bodies = std::max(n_bodies, b + 1);
      std::vector<Eigen::AlignedBox3d> body_box(n_bodies);
      for (std::size_t t = 0; t < s.triangles.size(); ++t)
        for (const int v : s.triangles[t])
          body_box[s.triangle_body[t]].extend(s.x[v]);
      for (auto &box : body_box)
        if (!box.isEmpty())
          {
            box.min().array() -= search_distance;
            box.max().array() += search_distance;
          }

      const int n_queries =
        query_nodes ? static_cast<int>(query_nodes->size()) : static_cast<int>(s.x.size());
      for (int q = 0; q < n_queries; ++q)
        {
          const int node = query_nodes ? (*query_nodes)[q] : q;
          if (!self_contact)
            {
              bool near_other = false;
              for (int b = 0; b < n_bodies && !near_other; ++b)
                near_other = b != s.node_body[node] && !body_box[b].isEmpty() &&
                             body_box[b].contains(s.x[node]);
              if (!near_other)
                {
                  ++stats.box_rejections;
                  continue;
                }
            }
          const auto c  = cell_of(s.x[node]);
          const auto it = cell_index.find(key(c[0], c[1], c[2]));
          if (it == cell_index.end())
            continue;
          for (auto m = start[it->second]; m < start[it->second + 1]; ++m)
            {
              consider_pair(s,
                            spheres,
                            node,
                            static_cast<int>(members[m]),
                            search_distance,
                            self_contact,
                            out,
                            stats);
            }
        }
      // shared buckets (see key) can list a triangle twice for a node: sorting keeps one
      sort_candidates(out);
      if (statistics)
        *statistics = stats;
      return out;
    }

    std::vector<Candidate>
    find_contacts_brute_force(const SurfaceSet    &s,
                              const double         search_distance,
                              const bool           self_contact,
                              DetectionStatistics *statistics)
    {
      DetectionStatistics    stats;
      std::vector<Candidate> out;
      const auto             spheres = bounding_spheres(s, search_distance);
      for (int node = 0; node < static_cast<int>(s.x.size()); ++node)
        for (int t = 0; t < static_cast<int>(s.triangles.size()); ++t)
          consider_pair(s, spheres, node, t, search_distance, self_contact, out, stats);
      sort_candidates(out);
      if (statistics)
        *statistics = stats;
      return out;
    }
  } // namespace contact
} // namespace valvefsi
