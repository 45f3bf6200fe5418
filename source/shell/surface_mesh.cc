#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/surface_mesh.h>

#include <map>
#include <sstream>

namespace valvefsi
{
  namespace shell
  {
    void
    SurfaceMesh::find_boundary_edges(const std::function<int(const Point &)> &id_of_edge)
    {
      ghost_triangle.assign(triangles.size(), false);
      ghost_vertex.assign(vertices.size(), false);
      std::map<std::pair<int, int>, int> directed;
      for (unsigned int t = 0; t < triangles.size(); ++t)
        for (int k = 0; k < 3; ++k)
          directed[{triangles[t][k], triangles[t][(k + 1) % 3]}] = t;
      boundary_edges.clear();
      for (const auto &[edge, t] : directed)
        if (directed.count({edge.second, edge.first}) == 0)
          {
            const Point midpoint = 0.5 * (vertices[edge.first] + vertices[edge.second]);
            boundary_edges.push_back({edge.first,
                                      edge.second,
                                      t,
                                      id_of_edge ? id_of_edge(midpoint) : default_boundary_id});
          }
    }

    void
    SurfaceMesh::add_ghost_layer()
    {
      if (!ghost_vertex.empty() &&
          std::find(ghost_vertex.begin(), ghost_vertex.end(), true) != ghost_vertex.end())
        throw std::logic_error("add_ghost_layer() called twice");
      ghost_triangle.assign(triangles.size(), false);
      ghost_vertex.assign(vertices.size(), false);
      if (!fiber_direction.empty())
        fiber_direction.resize(triangles.size(), Point::Zero());
      if (!triangle_tag.empty())
        triangle_tag.resize(triangles.size(), -1);

      ghost_stencil.assign(vertices.size(), {});
      ghost_boundary_ids.assign(vertices.size(), {});
      auto add_vertex = [&](const std::vector<std::pair<int, double>> &stencil,
                            const std::vector<int>                    &ids) {
        Point x = Point::Zero();
        for (const auto &[w, c] : stencil)
          x += c * vertices[w];
        vertices.push_back(x);
        ghost_vertex.push_back(true);
        ghost_stencil.push_back(stencil);
        ghost_boundary_ids.push_back(ids);
        return static_cast<int>(vertices.size() - 1);
      };
      auto add_triangle = [&](const int a, const int b, const int c) {
        triangles.push_back({{a, b, c}});
        ghost_triangle.push_back(true);
        if (!fiber_direction.empty())
          fiber_direction.push_back(Point::Zero());
        if (!triangle_tag.empty())
          triangle_tag.push_back(-1);
      };

      // one ghost vertex per boundary edge, by parallelogram completion across the edge
      std::map<int, int> ghost_of_outgoing, ghost_of_incoming; // boundary vertex -> ghost vertex
      std::map<int, int> outgoing_neighbour, incoming_neighbour;
      for (const auto &e : boundary_edges)
        {
          const auto &t = triangles[e.triangle];
          int         r = -1;
          for (const int v : t)
            if (v != e.a && v != e.b)
              r = v;
          const int g = add_vertex({{e.a, 1.}, {e.b, 1.}, {r, -1.}}, {e.boundary_id});
          add_triangle(e.b, e.a, g);
          if (ghost_of_outgoing.count(e.a) || ghost_of_incoming.count(e.b))
            {
              std::ostringstream msg;
              msg << "mesh: boundary vertex " << (ghost_of_outgoing.count(e.a) ? e.a : e.b)
                  << " lies on more than one boundary loop (non-manifold vertex)";
              throw InputError(msg.str());
            }
          ghost_of_outgoing[e.a]  = g;
          outgoing_neighbour[e.a] = e.b;
          ghost_of_incoming[e.b]  = g;
          incoming_neighbour[e.b] = e.a;
        }

      // close the fan of every boundary vertex; aim at valence 6
      std::vector<int> n_interior(vertices.size(), 0);
      for (unsigned int t = 0; t < triangles.size(); ++t)
        if (!ghost_triangle[t])
          for (const int v : triangles[t])
            ++n_interior[v];
      using Stencil = std::map<int, double>;
      auto combine  = [](const Stencil &p, const double a, const Stencil &q, const double b) {
        Stencil r = p;
        for (auto &[w, c] : r)
          c *= a;
        for (const auto &[w, c] : q)
          r[w] += b * c;
        return r;
      };
      for (const auto &[v, g_out] : ghost_of_outgoing)
        {
          const int              g_in       = ghost_of_incoming.at(v);
          const int              a          = incoming_neighbour.at(v);
          const int              n_private  = std::max(0, 3 - n_interior[v]);
          const Stencil          x          = {{v, 1.}};
          Stencil                d_previous = combine({{a, 1.}}, 1., x, -1.);
          Stencil                d          = combine({{g_in, 1.}}, 1., x, -1.);
          const std::vector<int> ids = {ghost_boundary_ids[g_in][0], ghost_boundary_ids[g_out][0]};
          int                    previous = g_in;
          for (int k = 0; k < n_private; ++k)
            {
              // next direction of a hexagonal lattice: d_{j+1} = d_j - d_{j-1}
              const Stencil                       d_next = combine(d, 1., d_previous, -1.);
              const Stencil                       q_at   = combine(x, 1., d_next, 1.);
              std::vector<std::pair<int, double>> stencil;
              for (const auto &[w, c] : q_at)
                if (c != 0.)
                  stencil.emplace_back(w, c);
              const int q = add_vertex(stencil, ids);
              add_triangle(v, previous, q);
              previous   = q;
              d_previous = d;
              d          = d_next;
            }
          add_triangle(v, previous, g_out);
        }
    }
  } // namespace shell
} // namespace valvefsi
