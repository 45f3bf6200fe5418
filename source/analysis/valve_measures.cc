#include <valvefsi/analysis/valve_measures.h>
#include <valvefsi/contact/detection.h>
#include <valvefsi/shell/newmark.h>
#include <valvefsi/shell/shell_model.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>

namespace valvefsi
{
  namespace analysis
  {
    using contact::closest_point_on_triangle;

    std::map<std::pair<unsigned int, int>, std::array<double, 3>>
    region_strains(const std::vector<const shell::ShellModel *> &models,
                   const shell::NewmarkSolver                   &solver,
                   const Eigen::VectorXd                        &u)
    {
      std::map<std::pair<unsigned int, int>, std::array<double, 3>> r;
      for (unsigned int b = 0; b < models.size(); ++b)
        {
          const auto &mesh = models[b]->get_mesh();
          if (mesh.triangle_tag.empty())
            continue;
          const auto  states = models[b]->element_states(solver.body_part(u, b));
          const auto  areas  = models[b]->element_areas();
          const auto &tri    = models[b]->physical_triangles();
          for (unsigned int e = 0; e < states.size(); ++e)
            {
              const int tag = mesh.triangle_tag[tri[e]];
              if (tag < 0 || tag % 10 == 0)
                continue;
              auto &x = r[{b, tag % 10}];
              x[0] += areas[e] * states[e].major_strain;
              x[1] += areas[e] * states[e].minor_strain;
              x[2] += areas[e];
            }
        }
      for (auto &[key, x] : r)
        x[0] /= x[2], x[1] /= x[2];
      return r;
    }

    namespace
    {
      /**
       * For every node of @p nodes the distance to the nearest triangle of another part
       * (body of @p set), by the contact detection with a search distance r that doubles
       * until it exceeds twice the distance found: every triangle within r is tested exactly,
       * so a distance d <= r / 2 is the minimum over all triangles (with a margin of r / 2
       * for the rounding of the bounding-sphere and cell tests). Once r exceeds twice the
       * diameter of the set all triangles are within r / 2; a node without any triangle of
       * another part keeps the largest double, as the brute force over all triangles did.
       * The distance of a pair is computed by the same closest_point_on_triangle() call and
       * the minimum does not depend on the order of the pairs, so the result is that of the
       * brute-force loop bit for bit.
       */
      std::vector<double>
      nearest_other_part(const contact::SurfaceSet &set, const std::vector<int> &nodes)
      {
        std::vector<double> best(nodes.size(), std::numeric_limits<double>::max());
        if (nodes.empty() || set.triangles.empty())
          return best;
        Eigen::AlignedBox3d box;
        for (const auto &x : set.x)
          box.extend(x);
        const double diameter = box.diagonal().norm();
        // a start at the mean edge length: closed valves find their gaps in the first round
        double r = 0.;
        for (const auto &t : set.triangles)
          r += (set.x[t[1]] - set.x[t[0]]).norm();
        r = std::max(r / set.triangles.size(), 1e-12 * diameter);
        std::vector<int>            pending(nodes.size());
        std::map<int, unsigned int> position; // node of the set -> index in nodes
        for (unsigned int i = 0; i < nodes.size(); ++i)
          position[nodes[i]] = i;
        std::iota(pending.begin(), pending.end(), 0);
        while (!pending.empty())
          {
            std::vector<int> query;
            for (const int i : pending)
              query.push_back(nodes[i]);
            for (const auto &c : contact::find_contacts(set, r, false, nullptr, &query))
              {
                double &b = best[position.at(c.node)];
                b         = std::min(b, c.gap);
              }
            const bool       all_within = r >= 2. * diameter;
            std::vector<int> next;
            for (const int i : pending)
              if (!(best[i] <= 0.5 * r) && !all_within)
                {
                  best[i] = std::numeric_limits<double>::max();
                  next.push_back(i);
                }
            pending.swap(next);
            r *= 2.;
          }
        return best;
      }
    } // namespace

    std::array<double, 5>
    free_edge_gaps(const std::vector<const shell::ShellModel *> &models,
                   const shell::NewmarkSolver                   &solver,
                   const Eigen::VectorXd                        &u,
                   const int                                     free_edge_id,
                   const bool                                    limit_surface_contact,
                   const double                                  touch)
    {
      // all physical triangles with their connected part (numbered 0, 1, ... over all
      // bodies), at their current positions, as one surface set of the contact detection
      contact::SurfaceSet set;
      std::vector<int>    nodes; // free-edge nodes (indices of the set)
      std::map<long, int> part_number;
      long                part_offset = 0;
      for (unsigned int b = 0; b < models.size(); ++b)
        {
          const auto           &mesh = models[b]->get_mesh();
          const Eigen::VectorXd ub   = solver.body_part(u, b);
          // connected parts by union-find over physical triangles
          std::vector<int> parent(mesh.n_vertices());
          std::iota(parent.begin(), parent.end(), 0);
          std::function<int(int)> find = [&](int v) {
            return parent[v] == v ? v : parent[v] = find(parent[v]);
          };
          for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
            if (mesh.ghost_triangle.empty() || !mesh.ghost_triangle[t])
              for (int k = 1; k < 3; ++k)
                parent[find(mesh.triangles[t][k])] = find(mesh.triangles[t][0]);
          const auto part = [&](const int v) {
            return part_number.emplace(part_offset + find(v), int(part_number.size()))
              .first->second;
          };
          // on the surface where the contact acts: control vertices or their limit points
          // (each vertex once: a limit point is a stencil sum, and vertices share triangles)
          std::vector<int> index(mesh.n_vertices(), -1);
          const auto       node = [&](const int v) {
            if (index[v] < 0)
              {
                index[v] = int(set.x.size());
                set.x.push_back(limit_surface_contact
                                  ? models[b]->limit_point(v, ub)
                                  : Eigen::Vector3d(mesh.vertices[v] + ub.segment<3>(3 * v)));
                set.node_body.push_back(part(v));
              }
            return index[v];
          };
          for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
            if (mesh.ghost_triangle.empty() || !mesh.ghost_triangle[t])
              {
                const auto &tri = mesh.triangles[t];
                set.triangles.push_back({{node(tri[0]), node(tri[1]), node(tri[2])}});
                set.triangle_body.push_back(part(tri[0]));
              }
          std::set<int> edge_nodes;
          for (const auto &e : mesh.boundary_edges)
            if (e.boundary_id == free_edge_id)
              edge_nodes.insert({e.a, e.b});
          for (const int v : edge_nodes)
            nodes.push_back(node(v));
          part_offset += mesh.n_vertices();
        }
      const std::vector<double> gaps = nearest_other_part(set, nodes);
      if (gaps.empty())
        return {{0., 0., 0., 0., 0.}};
      std::vector<double> openings(gaps.size());
      for (unsigned int i = 0; i < nodes.size(); ++i)
        {
          const Eigen::Vector3d &xi      = set.x[nodes[i]];
          double                 nearest = std::numeric_limits<double>::max();
          unsigned int           other   = i;
          for (unsigned int j = 0; j < nodes.size(); ++j)
            if (set.node_body[nodes[j]] != set.node_body[nodes[i]] &&
                (set.x[nodes[j]] - xi).squaredNorm() < nearest)
              {
                nearest = (set.x[nodes[j]] - xi).squaredNorm();
                other   = j;
              }
          openings[i] = std::min(gaps[i], gaps[other]);
        }
      std::vector<double> sorted = gaps;
      std::sort(sorted.begin(), sorted.end());
      std::sort(openings.begin(), openings.end());
      const double within =
        std::count_if(sorted.begin(), sorted.end(), [&](double g) { return g <= touch; }) /
        double(sorted.size());
      return {{within,
               sorted[sorted.size() / 2],
               sorted.back(),
               openings[openings.size() / 2],
               openings.back()}};
    }

    double
    projected_opening_area(const shell::ShellModel             &model,
                           const Eigen::VectorXd               &u,
                           const shell::generators::ValveFrame &frame,
                           const unsigned int                   n)
    {
      std::vector<char>            covered;
      const Eigen::Vector3d        a    = frame.axis.normalized();
      Eigen::Vector3d              e1   = a.unitOrthogonal();
      const Eigen::Vector3d        e2   = a.cross(e1);
      const double                 R    = frame.radius;
      const double                 h    = 2. * R / n;
      const auto                  &mesh = model.get_mesh();
      std::vector<Eigen::Vector2d> p(mesh.n_vertices());
      const int                    n_physical = mesh.n_physical_vertices(); // counts a mask
      for (int v = 0; v < n_physical; ++v)
        {
          const Eigen::Vector3d x = model.limit_point(v, u) - frame.origin;
          p[v]                    = Eigen::Vector2d(x.dot(e1), x.dot(e2));
        }
      covered.assign(std::size_t(n) * n, 0);
      for (const int t : model.physical_triangles())
        {
          const auto            &tri = mesh.triangles[t];
          const Eigen::Vector2d &A = p[tri[0]], &B = p[tri[1]], &C = p[tri[2]];
          const double           det = (B - A).x() * (C - A).y() - (B - A).y() * (C - A).x();
          if (std::abs(det) < 1e-30)
            continue; // seen edge-on: covers nothing
          const Eigen::Vector2d lo = A.cwiseMin(B).cwiseMin(C), hi = A.cwiseMax(B).cwiseMax(C);
          const int             i0 = std::max(0, int(std::floor((lo.x() + R) / h - 0.5)));
          const int             i1 = std::min(int(n) - 1, int(std::ceil((hi.x() + R) / h - 0.5)));
          const int             j0 = std::max(0, int(std::floor((lo.y() + R) / h - 0.5)));
          const int             j1 = std::min(int(n) - 1, int(std::ceil((hi.y() + R) / h - 0.5)));
          for (int i = i0; i <= i1; ++i)
            for (int j = j0; j <= j1; ++j)
              {
                const Eigen::Vector2d c(-R + (i + 0.5) * h, -R + (j + 0.5) * h);
                const Eigen::Vector2d d = c - A;
                const double          s = (d.x() * (C - A).y() - d.y() * (C - A).x()) / det;
                const double          r = ((B - A).x() * d.y() - (B - A).y() * d.x()) / det;
                if (s >= 0 && r >= 0 && s + r <= 1)
                  covered[std::size_t(i) * n + j] = 1;
              }
        }
      std::size_t open = 0;
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = 0; j < n; ++j)
          {
            const double x = -R + (i + 0.5) * h, y = -R + (j + 0.5) * h;
            if (x * x + y * y < R * R && !covered[std::size_t(i) * n + j])
              ++open;
          }
      return open * h * h;
    }
  } // namespace analysis
} // namespace valvefsi
