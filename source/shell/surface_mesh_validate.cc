// Validation and simple queries of SurfaceMesh.
//
// validate() runs on every mesh before subdivision patches are built on it, so that a bad input
// file fails with a message naming the offending entity instead of a crash or a silently wrong
// patch far downstream.

#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace valvefsi
{
  namespace shell
  {
    namespace
    {
      using Point = SurfaceMesh::Point;

      std::string
      number_string(const double x)
      {
        std::ostringstream s;
        s.precision(3);
        s << x;
        return s.str();
      }

      std::string
      point_string(const Point &p)
      {
        std::ostringstream s;
        s.precision(8);
        s << '(' << p[0] << ", " << p[1] << ", " << p[2] << ')';
        return s.str();
      }

      // Names an entity by its 0-based index and by the 1-based number mesh files use.
      std::string
      numbered(const std::string &what, const long long i)
      {
        return what + ' ' + std::to_string(i) + " (1-based " + std::to_string(i + 1) + ')';
      }

      std::string
      vertex_string(const SurfaceMesh &mesh, const int v)
      {
        return numbered("vertex", v) + " at " + point_string(mesh.vertices[v]);
      }

      std::string
      index_list(const std::array<int, 3> &triangle)
      {
        std::string s0, s1;
        for (unsigned int c = 0; c < 3; ++c)
          {
            s0 += (c > 0 ? ", " : "") + std::to_string(triangle[c]);
            s1 += (c > 0 ? ", " : "") + std::to_string(triangle[c] + 1);
          }
        return s0 + " (1-based " + s1 + ')';
      }

      // A cell of a uniform grid; points closer than the cell size lie in the same or adjacent
      // cells, which makes the duplicate search O(n) instead of O(n^2).
      struct GridCell
      {
        std::int64_t i, j, k;

        bool
        operator==(const GridCell &other) const
        {
          return i == other.i && j == other.j && k == other.k;
        }
      };

      struct GridCellHash
      {
        std::size_t
        operator()(const GridCell &c) const
        {
          const std::uint64_t h = static_cast<std::uint64_t>(c.i) * 73856093u ^
                                  static_cast<std::uint64_t>(c.j) * 19349663u ^
                                  static_cast<std::uint64_t>(c.k) * 83492791u;
          return static_cast<std::size_t>(h);
        }
      };

      int
      find_root(std::vector<int> &parent, int i)
      {
        while (parent[i] != i)
          {
            parent[i] = parent[parent[i]];
            i         = parent[i];
          }
        return i;
      }

      void
      unite(std::vector<int> &parent, const int i, const int j)
      {
        const int ri = find_root(parent, i);
        const int rj = find_root(parent, j);
        if (ri != rj)
          parent[std::max(ri, rj)] = std::min(ri, rj);
      }
    } // namespace

    unsigned int
    SurfaceMesh::n_physical_triangles() const
    {
      if (ghost_triangle.empty())
        return triangles.size();
      return static_cast<unsigned int>(
        std::count(ghost_triangle.begin(), ghost_triangle.end(), false));
    }

    unsigned int
    SurfaceMesh::n_physical_vertices() const
    {
      if (ghost_vertex.empty())
        return vertices.size();
      return static_cast<unsigned int>(std::count(ghost_vertex.begin(), ghost_vertex.end(), false));
    }

    double
    SurfaceMesh::diameter() const
    {
      if (vertices.empty())
        return 0.;
      Point lower = vertices[0], upper = vertices[0];
      for (const Point &p : vertices)
        {
          lower = lower.cwiseMin(p);
          upper = upper.cwiseMax(p);
        }
      return (upper - lower).norm();
    }

    void
    SurfaceMesh::validate(const std::string &source) const
    {
      const std::string where = source + ": ";
      const long long   n_v   = vertices.size();

      if (!ghost_triangle.empty() && ghost_triangle.size() != triangles.size())
        throw InputError(where + "has " + std::to_string(ghost_triangle.size()) +
                         " ghost-triangle flags for " + std::to_string(triangles.size()) +
                         " triangles");
      if (!ghost_vertex.empty() && ghost_vertex.size() != vertices.size())
        throw InputError(where + "has " + std::to_string(ghost_vertex.size()) +
                         " ghost-vertex flags for " + std::to_string(vertices.size()) +
                         " vertices");

      std::vector<int> physical;
      for (unsigned int t = 0; t < triangles.size(); ++t)
        if (ghost_triangle.empty() || !ghost_triangle[t])
          physical.push_back(t);
      if (physical.empty())
        throw InputError(where + (triangles.empty()
                                    ? "mesh has no triangles"
                                    : "mesh has no physical (non-ghost) triangles"));

      const auto is_physical_vertex = [this](const int v) {
        return ghost_vertex.empty() || !ghost_vertex[v];
      };

      // Non-finite coordinates would poison the diameter and every tolerance below.
      for (long long v = 0; v < n_v; ++v)
        if (!vertices[v].allFinite())
          throw InputError(where + numbered("vertex", v) + " has a non-finite coordinate " +
                           point_string(vertices[v]));

      for (const int t : physical)
        for (const int v : triangles[t])
          if (v < 0 || v >= n_v)
            throw InputError(where + numbered("triangle", t) + " refers to " +
                             numbered("vertex", v) + ", but the mesh has only " +
                             std::to_string(n_v) + " vertices");

      const double diam = diameter();

      // Degenerate triangles have no normal, so the shell kinematics break down on them.
      const double min_area = 1e-14 * diam * diam;
      for (const int t : physical)
        {
          const std::array<int, 3> &tri = triangles[t];
          if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
            throw InputError(where + "degenerate " + numbered("triangle", t) +
                             " repeats a vertex: vertices " + index_list(tri));
          const double area =
            0.5 *
            (vertices[tri[1]] - vertices[tri[0]]).cross(vertices[tri[2]] - vertices[tri[0]]).norm();
          if (area <= min_area)
            throw InputError(where + "degenerate " + numbered("triangle", t) + " has area " +
                             number_string(area) + " <= 1e-14 * diameter^2 = " +
                             number_string(min_area) + ": " + vertex_string(*this, tri[0]) + ", " +
                             vertex_string(*this, tri[1]) + ", " + vertex_string(*this, tri[2]));
        }

      // Duplicate vertices: look for an earlier vertex in the 27 grid cells around each one.
      {
        const double tolerance = 1e-12 * diam;
        const double cell_size = tolerance > 0 ? tolerance : 1.;
        Point        lower     = vertices[0];
        for (const Point &p : vertices)
          lower = lower.cwiseMin(p);
        const auto cell_of = [&](const Point &p) {
          const Point x = (p - lower) / cell_size;
          return GridCell{static_cast<std::int64_t>(std::floor(x[0])),
                          static_cast<std::int64_t>(std::floor(x[1])),
                          static_cast<std::int64_t>(std::floor(x[2]))};
        };

        // Vertices of a grid cell as a linked list: first vertex per cell, next vertex per vertex.
        std::unordered_map<GridCell, int, GridCellHash> first_in_cell;
        std::vector<int>                                next_in_cell(n_v, -1);
        for (int v = 0; v < n_v; ++v)
          {
            if (!is_physical_vertex(v))
              continue;
            const GridCell c         = cell_of(vertices[v]);
            int            duplicate = -1;
            for (int di = -1; di <= 1; ++di)
              for (int dj = -1; dj <= 1; ++dj)
                for (int dk = -1; dk <= 1; ++dk)
                  {
                    const auto it = first_in_cell.find(GridCell{c.i + di, c.j + dj, c.k + dk});
                    if (it == first_in_cell.end())
                      continue;
                    for (int w = it->second; w >= 0; w = next_in_cell[w])
                      {
                        const double distance = (vertices[v] - vertices[w]).norm();
                        if ((distance < tolerance || distance == 0.) &&
                            (duplicate < 0 || w < duplicate))
                          duplicate = w;
                      }
                  }
            if (duplicate >= 0)
              throw InputError(
                where + "duplicate vertices " + std::to_string(duplicate) + " and " +
                std::to_string(v) + " (1-based " + std::to_string(duplicate + 1) + " and " +
                std::to_string(v + 1) + ") at " + point_string(vertices[duplicate]) + " and " +
                point_string(vertices[v]) + " are closer than 1e-12 * diameter; merge them");
            auto [it, inserted] = first_in_cell.emplace(c, v);
            if (!inserted)
              {
                next_in_cell[v] = it->second;
                it->second      = v;
              }
          }
      }

      // Unused vertices would be control points that no patch moves: singular stiffness.
      {
        std::vector<bool> used(n_v, false);
        for (const int t : physical)
          for (const int v : triangles[t])
            used[v] = true;
        for (int v = 0; v < n_v; ++v)
          if (!used[v] && is_physical_vertex(v))
            throw InputError(where + "unused " + vertex_string(*this, v) +
                             " belongs to no triangle; remove it");
      }

      // Duplicate triangles, in either orientation.
      {
        std::vector<std::pair<std::array<int, 3>, int>> sorted;
        sorted.reserve(physical.size());
        for (const int t : physical)
          {
            std::array<int, 3> key = triangles[t];
            std::sort(key.begin(), key.end());
            sorted.emplace_back(key, t);
          }
        std::sort(sorted.begin(), sorted.end());
        int first = -1, second = -1;
        for (std::size_t i = 1; i < sorted.size(); ++i)
          if (sorted[i].first == sorted[i - 1].first && (second < 0 || sorted[i].second < second))
            {
              // The group is sorted by triangle index, so its first element is the original.
              std::size_t j = i - 1;
              while (j > 0 && sorted[j - 1].first == sorted[i].first)
                --j;
              first  = sorted[j].second;
              second = sorted[i].second;
            }
        if (second >= 0)
          throw InputError(where + "duplicate " + numbered("triangle", second) +
                           " has the same vertices as " + numbered("triangle", first) + ": " +
                           index_list(triangles[second]));
      }

      // Half edges sorted by their undirected edge, so that the triangles of an edge are adjacent.
      struct HalfEdge
      {
        int  lo, hi;  // vertices, lo < hi
        int  k;       // index into physical
        bool forward; // traversed lo -> hi
      };
      std::vector<HalfEdge> half_edges;
      half_edges.reserve(3 * physical.size());
      for (unsigned int k = 0; k < physical.size(); ++k)
        for (unsigned int c = 0; c < 3; ++c)
          {
            const int a = triangles[physical[k]][c];
            const int b = triangles[physical[k]][(c + 1) % 3];
            half_edges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(k), a < b});
          }
      std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge &x, const HalfEdge &y) {
        return std::tie(x.lo, x.hi, x.k) < std::tie(y.lo, y.hi, y.k);
      });
      const auto same_edge = [](const HalfEdge &x, const HalfEdge &y) {
        return x.lo == y.lo && x.hi == y.hi;
      };

      for (std::size_t i = 0; i < half_edges.size();)
        {
          std::size_t j = i + 1;
          while (j < half_edges.size() && same_edge(half_edges[i], half_edges[j]))
            ++j;
          if (j - i > 2)
            {
              std::string list0, list1;
              for (std::size_t h = i; h < j; ++h)
                {
                  list0 += (h > i ? ", " : "") + std::to_string(physical[half_edges[h].k]);
                  list1 += (h > i ? ", " : "") + std::to_string(physical[half_edges[h].k] + 1);
                }
              throw InputError(where + "non-manifold edge between " +
                               vertex_string(*this, half_edges[i].lo) + " and " +
                               vertex_string(*this, half_edges[i].hi) + " is shared by " +
                               std::to_string(j - i) + " triangles " + list0 + " (1-based " +
                               list1 + "); at most 2 may share an edge");
            }
          i = j;
        }

      for (std::size_t i = 0; i + 1 < half_edges.size(); ++i)
        if (same_edge(half_edges[i], half_edges[i + 1]) &&
            half_edges[i].forward == half_edges[i + 1].forward)
          {
            const int t0   = physical[half_edges[i].k];
            const int t1   = physical[half_edges[i + 1].k];
            const int from = half_edges[i].forward ? half_edges[i].lo : half_edges[i].hi;
            const int to   = half_edges[i].forward ? half_edges[i].hi : half_edges[i].lo;
            throw InputError(where + "inconsistent orientation: triangles " + std::to_string(t0) +
                             " and " + std::to_string(t1) + " (1-based " + std::to_string(t0 + 1) +
                             " and " + std::to_string(t1 + 1) + ") both run from " +
                             vertex_string(*this, from) + " to " + vertex_string(*this, to) +
                             "; flip one of them so that neighbors agree");
          }

      // Non-manifold vertices: join the corners of neighboring triangles at a vertex across their
      // common edge; a vertex whose corners end up in more than one group has several fans.
      {
        const auto corner_of = [&](const int k, const int v) {
          const std::array<int, 3> &tri = triangles[physical[k]];
          return 3 * k + (tri[0] == v ? 0 : tri[1] == v ? 1 : 2);
        };
        std::vector<int> parent(3 * physical.size());
        std::iota(parent.begin(), parent.end(), 0);
        for (std::size_t i = 0; i + 1 < half_edges.size(); ++i)
          if (same_edge(half_edges[i], half_edges[i + 1]))
            for (const int v : {half_edges[i].lo, half_edges[i].hi})
              unite(parent, corner_of(half_edges[i].k, v), corner_of(half_edges[i + 1].k, v));

        std::vector<std::pair<int, int>> vertex_fan;
        vertex_fan.reserve(parent.size());
        for (unsigned int k = 0; k < physical.size(); ++k)
          for (unsigned int c = 0; c < 3; ++c)
            vertex_fan.emplace_back(triangles[physical[k]][c], find_root(parent, 3 * k + c));
        std::sort(vertex_fan.begin(), vertex_fan.end());
        vertex_fan.erase(std::unique(vertex_fan.begin(), vertex_fan.end()), vertex_fan.end());
        for (std::size_t i = 0; i + 1 < vertex_fan.size(); ++i)
          if (vertex_fan[i].first == vertex_fan[i + 1].first)
            {
              const int   v      = vertex_fan[i].first;
              std::size_t n_fans = 0;
              for (std::size_t j = i; j < vertex_fan.size() && vertex_fan[j].first == v; ++j)
                ++n_fans;
              throw InputError(where + "non-manifold " + vertex_string(*this, v) +
                               ": its triangles form " + std::to_string(n_fans) +
                               " separate fans instead of one (surfaces touching at a point)");
            }
      }
    }
  } // namespace shell
} // namespace valvefsi
