#include <valvefsi/analysis/valve_measures.h>
#include <valvefsi/contact/detection.h>
#include <valvefsi/shell/newmark.h>

#include <algorithm>
#include <functional>
#include <limits>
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

    std::array<double, 5>
    free_edge_gaps(const std::vector<const shell::ShellModel *> &models,
                   const shell::NewmarkSolver                   &solver,
                   const Eigen::VectorXd                        &u,
                   const int                                     free_edge_id,
                   const bool                                    limit_surface_contact,
                   const double                                  touch)
    {
      // all physical triangles with their connected part, current positions
      struct Tri
      {
        Eigen::Vector3d x[3];
        int             part;
      };
      std::vector<Tri>                             tris;
      std::vector<std::pair<Eigen::Vector3d, int>> nodes; // free-edge node, part
      int                                          part_offset = 0;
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
          // on the surface where the contact acts: control vertices or their limit points
          // (each vertex once: a limit point is a stencil sum, and vertices share triangles)
          std::vector<Eigen::Vector3d> position(mesh.n_vertices());
          std::vector<char>            known(mesh.n_vertices(), 0);
          auto                         x = [&](int v) -> const Eigen::Vector3d                         &{
            if (!known[v])
              {
                position[v] = limit_surface_contact
                                                        ? models[b]->limit_point(v, ub)
                                                        : Eigen::Vector3d(mesh.vertices[v] + ub.segment<3>(3 * v));
                known[v]    = 1;
              }
            return position[v];
          };
          for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
            if (mesh.ghost_triangle.empty() || !mesh.ghost_triangle[t])
              tris.push_back(
                {{x(mesh.triangles[t][0]), x(mesh.triangles[t][1]), x(mesh.triangles[t][2])},
                 part_offset + find(mesh.triangles[t][0])});
          std::set<int> edge_nodes;
          for (const auto &e : mesh.boundary_edges)
            if (e.boundary_id == free_edge_id)
              edge_nodes.insert({e.a, e.b});
          for (const int v : edge_nodes)
            nodes.emplace_back(x(v), part_offset + find(v));
          part_offset += mesh.n_vertices();
        }
      std::vector<double> gaps;
      for (const auto &[p, part] : nodes)
        {
          double best = std::numeric_limits<double>::max();
          for (const auto &t : tris)
            if (t.part != part)
              {
                double xi, eta;
                best = std::min(
                  best,
                  (p - closest_point_on_triangle(p, t.x[0], t.x[1], t.x[2], xi, eta)).norm());
              }
          gaps.push_back(best);
        }
      if (gaps.empty())
        return {{0., 0., 0., 0., 0.}};
      std::vector<double> openings(gaps.size());
      for (unsigned int i = 0; i < nodes.size(); ++i)
        {
          double       nearest = std::numeric_limits<double>::max();
          unsigned int other   = i;
          for (unsigned int j = 0; j < nodes.size(); ++j)
            if (nodes[j].second != nodes[i].second &&
                (nodes[j].first - nodes[i].first).squaredNorm() < nearest)
              {
                nearest = (nodes[j].first - nodes[i].first).squaredNorm();
                other   = j;
              }
          openings[i] = std::min(gaps[i], gaps[other]);
        }
      std::sort(gaps.begin(), gaps.end());
      std::sort(openings.begin(), openings.end());
      const double within =
        std::count_if(gaps.begin(), gaps.end(), [&](double g) { return g <= touch; }) /
        double(gaps.size());
      return {{within,
               gaps[gaps.size() / 2],
               gaps.back(),
               openings[openings.size() / 2],
               openings.back()}};
    }
  } // namespace analysis
} // namespace valvefsi
