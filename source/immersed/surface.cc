// Immersed surfaces: generators, checks, prescribed motion and the surface quadrature.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fluid/functions.h>
#include <valvefsi/immersed/surface.h>
#include <valvefsi/shell/loop_basis.h>
#include <valvefsi/shell/mesh_generators.h>
#include <valvefsi/shell/mesh_io.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>

namespace valvefsi
{
  namespace immersed
  {
    using namespace dealii;

    namespace
    {

      /// Rotation of e_z onto the unit vector @p a.
      Tensor<2, 3>
      rotation_from_z(const Tensor<1, 3> &a)
      {
        Tensor<2, 3> R;
        for (unsigned int d = 0; d < 3; ++d)
          R[d][d] = 1;
        const Tensor<1, 3> z({0., 0., 1.});
        const Tensor<1, 3> k = cross_product_3d(z, a);
        const double       s = k.norm(), c = z * a;
        if (s < 1e-14)
          {
            if (c < 0) // half turn about x
              {
                R[1][1] = -1;
                R[2][2] = -1;
              }
            return R;
          }
        const Tensor<1, 3> u = k / s;
        Tensor<2, 3>       K;
        K[0][1] = -u[2];
        K[0][2] = u[1];
        K[1][0] = u[2];
        K[1][2] = -u[0];
        K[2][0] = -u[1];
        K[2][1] = u[0];
        return R + s * K + (1 - c) * (K * K);
      }

      SurfaceGeometry<3>
      from_shell_mesh(const shell::SurfaceMesh &mesh,
                      const Tensor<2, 3>       &R,
                      const Point<3>           &c,
                      const double              scale,
                      const bool                limit_surface)
      {
        SurfaceGeometry<3> g;
        if (limit_surface)
          {
            // all vertices in the net's order (ghosts appended), physical triangles as elements
            auto net = std::make_shared<shell::SurfaceMesh>(mesh);
            net->add_ghost_layer();
            for (const auto &x : net->vertices)
              g.vertices.push_back(c +
                                   R * Tensor<1, 3>({scale * x[0], scale * x[1], scale * x[2]}));
            for (unsigned int t = 0; t < net->n_triangles(); ++t)
              if (!net->ghost_triangle[t])
                g.elements.push_back({{unsigned(net->triangles[t][0]),
                                       unsigned(net->triangles[t][1]),
                                       unsigned(net->triangles[t][2])}});
            g.closed   = net->boundary_edges.empty();
            g.loop_net = net;
            return g;
          }
        std::vector<int> new_index(mesh.n_vertices(), -1);
        for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
          {
            if (t < mesh.ghost_triangle.size() && mesh.ghost_triangle[t])
              continue;
            std::array<unsigned int, 3> e;
            for (unsigned int k = 0; k < 3; ++k)
              {
                const int v = mesh.triangles[t][k];
                if (new_index[v] < 0)
                  {
                    new_index[v] = g.vertices.size();
                    const Tensor<1, 3> X({scale * mesh.vertices[v][0],
                                          scale * mesh.vertices[v][1],
                                          scale * mesh.vertices[v][2]});
                    g.vertices.push_back(c + R * X);
                  }
                e[k] = new_index[v];
              }
            g.elements.push_back(e);
          }
        // closed if every edge is shared by two triangles
        std::map<std::pair<unsigned int, unsigned int>, unsigned int> edges;
        for (const auto &e : g.elements)
          for (unsigned int k = 0; k < 3; ++k)
            ++edges[std::minmax(e[k], e[(k + 1) % 3])];
        g.closed = !edges.empty() && std::all_of(edges.begin(), edges.end(), [](const auto &x) {
          return x.second == 2;
        });
        return g;
      }

      template <int dim>
      Point<dim>
      to_point(const std::vector<double> &x)
      {
        Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] = x[d];
        return p;
      }

      // --- 3D self-intersection: segment-triangle crossings (Moeller-Trumbore) ---
      bool
      segment_crosses_triangle(const Point<3> &p,
                               const Point<3> &q,
                               const Point<3> &a,
                               const Point<3> &b,
                               const Point<3> &c)
      {
        const Tensor<1, 3> d = q - p, e1 = b - a, e2 = c - a;
        const Tensor<1, 3> h     = cross_product_3d(d, e2);
        const double       det   = e1 * h;
        const double       scale = d.norm() * e1.norm() * e2.norm();
        if (std::abs(det) <= 1e-12 * scale)
          return false; // parallel (coplanar overlaps are not detected)
        const Tensor<1, 3> s = p - a;
        const double       u = (s * h) / det;
        if (u <= 1e-10 || u >= 1 - 1e-10)
          return false;
        const Tensor<1, 3> qq = cross_product_3d(s, e1);
        const double       v  = (d * qq) / det;
        if (v <= 1e-10 || u + v >= 1 - 1e-10)
          return false;
        const double t = (e2 * qq) / det;
        return t > 1e-10 && t < 1 - 1e-10;
      }

      bool
      segments_cross(const Point<2> &a, const Point<2> &b, const Point<2> &c, const Point<2> &d)
      {
        const auto orient = [](const Point<2> &p, const Point<2> &q, const Point<2> &r) {
          return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
        };
        const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a),
                     d4 = orient(c, d, b);
        return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) &&
               ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
      }
    } // namespace

    namespace
    {
      SurfaceGeometry<2>
      make_curve(const SurfaceParameters &p, const double spacing)
      {
        SurfaceGeometry<2> g;
        const Point<2>     c = to_point<2>(p.centre);
        if (p.type == "circle")
          {
            // the polygon's chord error is r pi^2 / (2 n^2): 7.5e-5 r with the default 256
            const unsigned int n =
              p.elements > 0 ? p.elements
              : spacing > 0  ? std::max(16u, unsigned(std::ceil(2 * M_PI * p.radius / spacing)))
                             : 256u;
            for (unsigned int i = 0; i < n; ++i)
              {
                const double phi = 2 * M_PI * i / n;
                g.vertices.emplace_back(c[0] + p.radius * std::cos(phi),
                                        c[1] + p.radius * std::sin(phi));
                g.elements.push_back({{i, (i + 1) % n}});
              }
            g.closed = true;
          }
        else if (p.type == "line")
          {
            const Point<2>     a = to_point<2>(p.points[0]), b = to_point<2>(p.points[1]);
            const unsigned int n = p.elements > 0 ? p.elements
                                   : spacing > 0
                                     ? std::max(1u, unsigned(std::ceil(a.distance(b) / spacing)))
                                     : 1u;
            for (unsigned int i = 0; i <= n; ++i)
              g.vertices.push_back(a + (double(i) / n) * (b - a));
            for (unsigned int i = 0; i < n; ++i)
              g.elements.push_back({{i, i + 1}});
          }
        else if (p.type == "polyline")
          {
            for (const auto &x : p.points)
              g.vertices.push_back(to_point<2>(x));
            const unsigned int n = g.vertices.size();
            for (unsigned int i = 0; i + 1 < n; ++i)
              g.elements.push_back({{i, i + 1}});
            if (p.closed)
              g.elements.push_back({{n - 1, 0u}});
            g.closed = p.closed;
          }
        else
          throw InputError("immersed surface '" + p.name + "': type '" + p.type +
                           "' is not a 2D curve");
        return g;
      }

      /// A flat leaflet of a bileaflet mechanical valve. In the orifice's cross-section
      /// (coordinates s along the hinge direction e, eta along n = e x axis from the centre) the
      /// leaflet covers the part tip gap <= sigma eta <= sqrt(R^2 - s^2), |s| <= w of the disk
      /// of radius R on the hinge's side sigma, w = sqrt(R^2 - offset^2) the half chord at the
      /// hinge line (so that no point turns out of the disk's cylinder as the leaflet rotates).
      /// The region is lifted along the axis onto the plane through the hinge line (centre +
      /// offset n, direction e) whose outer arm makes the leaflet angle with the axis: a point
      /// (s, eta) goes to centre + offset n + s e + q d with d = cos(angle) axis +
      /// sin(angle) n and q = (eta - offset) / sin(angle). Columns of constant s (intervals
      /// across) with rows at constant fractions of their height (intervals along).
      SurfaceGeometry<3>
      make_leaflet(const SurfaceParameters &p)
      {
        const Point<3>     c = to_point<3>(p.centre);
        const Tensor<1, 3> a({p.axis[0], p.axis[1], p.axis[2]});
        const Tensor<1, 3> e({p.hinge_direction[0], p.hinge_direction[1], p.hinge_direction[2]});
        const Tensor<1, 3> n     = cross_product_3d(e, a);
        const double       angle = p.leaflet_angle * M_PI / 180, sine = std::sin(angle);
        const Tensor<1, 3> d = std::cos(angle) * a + sine * n;
        const double       R = p.radius, y_h = p.hinge_offset, sigma = y_h > 0 ? 1. : -1.;
        const double       w = std::sqrt(R * R - y_h * y_h);
        const unsigned int m = p.n_across, rows = p.n_along;
        SurfaceGeometry<3> g;
        for (unsigned int i = 0; i <= m; ++i)
          {
            const double s      = -w + 2 * w * double(i) / m;
            const double height = std::sqrt(std::max(R * R - s * s, 0.)) - p.tip_gap;
            for (unsigned int j = 0; j <= rows; ++j)
              {
                const double eta = sigma * (p.tip_gap + height * double(j) / rows);
                const double q   = (eta - y_h) / sine;
                g.vertices.push_back(c + y_h * n + s * e + q * d);
              }
          }
        for (unsigned int i = 0; i < m; ++i)
          for (unsigned int j = 0; j < rows; ++j)
            {
              const unsigned int v = i * (rows + 1) + j, r = v + rows + 1;
              g.elements.push_back({{v, r, r + 1}});
              g.elements.push_back({{v, r + 1, v + 1}});
            }
        g.closed = false;
        return g;
      }

      SurfaceGeometry<3>
      make_surface(const SurfaceParameters &p, const double spacing)
      {
        if (p.type == "shell")
          {
            // the shell's net as it is, ghosts included: the vertices are the shell's unknowns
            Assert(p.shell_net, ExcInternalError());
            SurfaceGeometry<3> g;
            const auto        &net = *p.shell_net;
            for (const auto &x : net.vertices)
              g.vertices.emplace_back(x[0], x[1], x[2]);
            for (unsigned int t = 0; t < net.n_triangles(); ++t)
              if (!net.ghost_triangle[t])
                g.elements.push_back({{unsigned(net.triangles[t][0]),
                                       unsigned(net.triangles[t][1]),
                                       unsigned(net.triangles[t][2])}});
            g.closed   = net.boundary_edges.empty();
            g.loop_net = p.shell_net;
            return g;
          }
        const Point<3>     c = to_point<3>(p.centre);
        const Tensor<1, 3> axis({p.axis[0], p.axis[1], p.axis[2]});
        const Tensor<2, 3> R = rotation_from_z(axis);
        Tensor<2, 3>       I;
        for (unsigned int d = 0; d < 3; ++d)
          I[d][d] = 1;
        if (p.type == "sphere")
          return from_shell_mesh(shell::generators::sphere(p.radius, p.refinements),
                                 I,
                                 c,
                                 1,
                                 p.limit_surface);
        if (p.type == "disk")
          return from_shell_mesh(shell::generators::disk(p.radius, p.refinements),
                                 R,
                                 c,
                                 1,
                                 p.limit_surface);
        if (p.type == "cylinder")
          {
            const unsigned int nc = 6u << p.refinements;
            const unsigned int na =
              std::max(1u, unsigned(std::ceil(p.length / (2 * M_PI * p.radius / nc))));
            auto mesh = shell::generators::cylinder(p.radius, p.length, 0, 360, nc, na);
            for (auto &v : mesh.vertices)
              v[2] -= 0.5 * p.length;
            return from_shell_mesh(mesh, R, c, 1, p.limit_surface);
          }
        if (p.type == "valve")
          {
            shell::generators::ValveGeometry vg;
            vg.radius            = p.radius;
            vg.height            = p.valve_height;
            vg.free_edge_reach   = p.free_edge_reach;
            vg.commissure_gap    = p.commissure_gap;
            vg.coaptation_height = p.coaptation_height;
            vg.n_across          = p.n_across;
            vg.n_along           = p.n_along;
            return from_shell_mesh(shell::generators::bioprosthetic_valve(vg),
                                   R,
                                   c,
                                   1,
                                   p.limit_surface);
          }
        if (p.type == "leaflet")
          return make_leaflet(p);
        if (p.type == "file")
          {
            shell::SurfaceMesh mesh = shell::read_surface_mesh(p.file);
            return from_shell_mesh(mesh, I, c, p.scale, p.limit_surface);
          }
        (void)spacing;
        throw InputError("immersed surface '" + p.name + "': type '" + p.type +
                         "' is not a 3D surface");
      }
    } // namespace

    template <int dim>
    std::string
    format_point(const Point<dim> &p)
    {
      std::ostringstream s;
      s << "(";
      for (unsigned int d = 0; d < dim; ++d)
        s << (d ? ", " : "") << p[d];
      s << ")";
      return s.str();
    }

    template <int dim>
    SurfaceGeometry<dim>
    make_geometry(const SurfaceParameters &p, const double spacing)
    {
      if constexpr (dim == 2)
        return make_curve(p, spacing);
      else
        return make_surface(p, spacing);
    }

    template <int dim>
    void
    check_geometry(const SurfaceGeometry<dim> &g, const std::string &source)
    {
      if (g.elements.empty())
        throw InputError(source + ": the surface has no elements");
      double diameter = 0;
      for (const auto &v : g.vertices)
        diameter = std::max(diameter, v.distance(g.vertices[0]));
      for (unsigned int e = 0; e < g.elements.size(); ++e)
        {
          const auto &el = g.elements[e];
          double      size;
          if constexpr (dim == 2)
            size = g.vertices[el[0]].distance(g.vertices[el[1]]);
          else
            size = std::sqrt(cross_product_3d(g.vertices[el[1]] - g.vertices[el[0]],
                                              g.vertices[el[2]] - g.vertices[el[0]])
                               .norm());
          if (!(size > 1e-10 * diameter))
            throw InputError(source + ": element " + std::to_string(e + 1) + " at " +
                             format_point(g.vertices[el[0]]) + " is degenerate (zero size)");
        }
      // manifold: a vertex (2D) or edge (3D) in at most two elements
      std::map<std::vector<unsigned int>, unsigned int> count;
      for (const auto &el : g.elements)
        {
          if (dim == 2)
            for (unsigned int k = 0; k < 2; ++k)
              ++count[{el[k]}];
          else
            for (unsigned int k = 0; k < dim; ++k)
              {
                const auto e = std::minmax(el[k], el[(k + 1) % dim]);
                ++count[{e.first, e.second}];
              }
        }
      for (const auto &c : count)
        if (c.second > 2)
          throw InputError(source + ": the surface is not a manifold: " +
                           std::string(dim == 2 ? "vertex " : "edge ") + "at " +
                           format_point(g.vertices[c.first[0]]) + " belongs to " +
                           std::to_string(c.second) + " elements");
      // self-intersection, on a bucket grid of element bounding boxes
      const unsigned int n  = g.elements.size();
      Point<dim>         lo = g.vertices[0], hi = g.vertices[0];
      for (const auto &v : g.vertices)
        for (unsigned int d = 0; d < dim; ++d)
          {
            lo[d] = std::min(lo[d], v[d]);
            hi[d] = std::max(hi[d], v[d]);
          }
      const unsigned int cells_per_axis = std::max(1u, unsigned(std::pow(double(n), 1.0 / dim)));
      const auto         bucket         = [&](const Point<dim> &x, const unsigned int d) {
        const double w = std::max(hi[d] - lo[d], 1e-300);
        return std::min<int>(cells_per_axis - 1, int((x[d] - lo[d]) / w * cells_per_axis));
      };
      std::unordered_map<long, std::vector<unsigned int>> buckets;
      for (unsigned int e = 0; e < n; ++e)
        {
          std::array<int, 3> b0{{0, 0, 0}}, b1{{0, 0, 0}};
          for (unsigned int d = 0; d < dim; ++d)
            {
              b0[d] = b1[d] = bucket(g.vertices[g.elements[e][0]], d);
              for (unsigned int k = 1; k < dim; ++k)
                {
                  const int b = bucket(g.vertices[g.elements[e][k]], d);
                  b0[d]       = std::min(b0[d], b);
                  b1[d]       = std::max(b1[d], b);
                }
            }
          for (int i = b0[0]; i <= b1[0]; ++i)
            for (int j = b0[1]; j <= b1[1]; ++j)
              for (int k = b0[2]; k <= b1[2]; ++k)
                buckets[(long(i) * cells_per_axis + j) * cells_per_axis + k].push_back(e);
        }
      for (const auto &b : buckets)
        for (std::size_t i = 0; i < b.second.size(); ++i)
          for (std::size_t j = i + 1; j < b.second.size(); ++j)
            {
              const auto &A = g.elements[b.second[i]], &B = g.elements[b.second[j]];
              bool        shared = false;
              for (unsigned int a = 0; a < dim; ++a)
                for (unsigned int c = 0; c < dim; ++c)
                  shared = shared || A[a] == B[c];
              if (shared)
                continue;
              bool crossing = false;
              if constexpr (dim == 2)
                crossing = segments_cross(g.vertices[A[0]],
                                          g.vertices[A[1]],
                                          g.vertices[B[0]],
                                          g.vertices[B[1]]);
              else
                for (unsigned int k = 0; k < 3 && !crossing; ++k)
                  crossing = segment_crosses_triangle(g.vertices[A[k]],
                                                      g.vertices[A[(k + 1) % 3]],
                                                      g.vertices[B[0]],
                                                      g.vertices[B[1]],
                                                      g.vertices[B[2]]) ||
                             segment_crosses_triangle(g.vertices[B[k]],
                                                      g.vertices[B[(k + 1) % 3]],
                                                      g.vertices[A[0]],
                                                      g.vertices[A[1]],
                                                      g.vertices[A[2]]);
              if (crossing)
                throw InputError(source + ": the surface intersects itself: elements " +
                                 std::to_string(b.second[i] + 1) + " (at " +
                                 format_point(g.vertices[A[0]]) + ") and " +
                                 std::to_string(b.second[j] + 1) + " (at " +
                                 format_point(g.vertices[B[0]]) + ") cross");
            }
    }

    template <int dim>
    Surface<dim>::Surface(const std::string      &name,
                          SurfaceGeometry<dim>    g,
                          const MotionParameters &m)
      : surface_name(name)
      , geometry(std::move(g))
      , prescribed(!m.empty())
    {
      x         = geometry.vertices;
      x_located = x;
      v.assign(x.size(), Tensor<1, dim>());
      if (prescribed)
        {
          translation  = fluid::make_function<dim>(m.translation, dim);
          angle        = fluid::make_function<dim>(m.angle, 1);
          displacement = fluid::make_function<dim>(m.displacement, dim);
          centre       = to_point<dim>(m.centre);
          if constexpr (dim == 3)
            axis = Tensor<1, 3>({m.axis[0], m.axis[1], m.axis[2]});
        }
    }

    template <int dim>
    std::vector<Point<dim>>
    Surface<dim>::configuration(const double t) const
    {
      std::vector<Point<dim>> y(geometry.vertices.size());
      translation->set_time(t);
      angle->set_time(t);
      displacement->set_time(t);
      Tensor<1, dim> T;
      for (unsigned int d = 0; d < dim; ++d)
        T[d] = translation->value(centre, d);
      const double   theta = angle->value(centre);
      Tensor<2, dim> R;
      if constexpr (dim == 2)
        {
          R[0][0] = R[1][1] = std::cos(theta);
          R[1][0]           = std::sin(theta);
          R[0][1]           = -std::sin(theta);
        }
      else
        {
          // Rodrigues: R = I + sin K + (1 - cos) K^2
          Tensor<2, 3> K;
          K[0][1] = -axis[2];
          K[0][2] = axis[1];
          K[1][0] = axis[2];
          K[1][2] = -axis[0];
          K[2][0] = -axis[1];
          K[2][1] = axis[0];
          for (unsigned int d = 0; d < 3; ++d)
            R[d][d] = 1;
          R += std::sin(theta) * K + (1 - std::cos(theta)) * (K * K);
        }
      for (std::size_t a = 0; a < y.size(); ++a)
        {
          const Point<dim> &X = geometry.vertices[a];
          Tensor<1, dim>    d;
          for (unsigned int k = 0; k < dim; ++k)
            d[k] = displacement->value(X, k);
          y[a] = centre + T + R * (X + d - centre);
        }
      return y;
    }

    template <int dim>
    void
    Surface<dim>::move_to(const double t)
    {
      if (!prescribed)
        return;
      const double h = 1e-6 * std::max(1.0, std::abs(t));
      x              = configuration(t);
      const auto xp = configuration(t + h), xm = configuration(t - h);
      for (std::size_t a = 0; a < x.size(); ++a)
        v[a] = (xp[a] - xm[a]) / (2 * h);
      update_points();
    }

    template <int dim>
    void
    Surface<dim>::set_configuration(const std::vector<Point<dim>>     &positions,
                                    const std::vector<Tensor<1, dim>> &velocities)
    {
      AssertThrow(positions.size() == x.size() && velocities.size() == x.size(),
                  ExcMessage("Surface::set_configuration: one position and velocity per vertex"));
      x          = positions;
      v          = velocities;
      caller_set = true;
      update_points();
    }

    template <int dim>
    void
    Surface<dim>::make_quadrature(const double spacing)
    {
      stencil_start = {0};
      stencil_vertex.clear();
      stencil_value.clear();
      stencil_tangent.clear();
      reference_weight.clear();
      const auto close = [&](const double w) {
        reference_weight.push_back(w);
        stencil_start.push_back(stencil_vertex.size());
      };
      std::vector<std::vector<int>> vertex_to_triangles;
      std::vector<int>              net_triangle; // physical triangle of each element
      if (geometry.loop_net)
        {
          vertex_to_triangles = shell::vertex_triangles(*geometry.loop_net);
          for (unsigned int t = 0; t < geometry.loop_net->n_triangles(); ++t)
            if (!geometry.loop_net->ghost_triangle[t])
              net_triangle.push_back(t);
        }
      for (unsigned int e = 0; e < geometry.elements.size(); ++e)
        {
          const auto &el = geometry.elements[e];
          if constexpr (dim == 2)
            {
              const double       L = x[el[0]].distance(x[el[1]]);
              const unsigned int m = std::max(1u, unsigned(std::ceil(L / spacing)));
              const double       g = 0.5 / std::sqrt(3.0);
              for (unsigned int i = 0; i < m; ++i)
                for (const double s : {0.5 - g, 0.5 + g})
                  {
                    const double xi = (i + s) / m;
                    stencil_vertex.insert(stencil_vertex.end(), {el[0], el[1]});
                    stencil_value.insert(stencil_value.end(), {1 - xi, xi});
                    stencil_tangent.push_back({{-1.0}});
                    stencil_tangent.push_back({{1.0}});
                    close(0.5 / m);
                  }
            }
          else
            {
              double longest = 0;
              for (unsigned int k = 0; k < 3; ++k)
                longest = std::max(longest, x[el[k]].distance(x[el[(k + 1) % 3]]));
              const unsigned int m = std::max(1u, unsigned(std::ceil(longest / spacing)));
              // m^2 sub-triangles of the parameter triangle (area 1/2), 3-point rule (degree 2)
              const auto add = [&](const std::array<double, 2> &A,
                                   const std::array<double, 2> &B,
                                   const std::array<double, 2> &C) {
                for (const auto &w : {std::array<double, 3>{{2. / 3, 1. / 6, 1. / 6}},
                                      std::array<double, 3>{{1. / 6, 2. / 3, 1. / 6}},
                                      std::array<double, 3>{{1. / 6, 1. / 6, 2. / 3}}})
                  {
                    const double s = w[0] * A[0] + w[1] * B[0] + w[2] * C[0];
                    const double t = w[0] * A[1] + w[1] * B[1] + w[2] * C[1];
                    if (geometry.loop_net)
                      {
                        const auto shape = shell::loop_shape_functions(*geometry.loop_net,
                                                                       vertex_to_triangles,
                                                                       net_triangle[e],
                                                                       Eigen::Vector2d(s, t));
                        for (unsigned int k = 0; k < shape.size(); ++k)
                          {
                            stencil_vertex.push_back(shape.vertices[k]);
                            stencil_value.push_back(shape.value[k]);
                            stencil_tangent.push_back(
                              {{shape.gradient[k][0], shape.gradient[k][1]}});
                          }
                      }
                    else
                      {
                        stencil_vertex.insert(stencil_vertex.end(), {el[0], el[1], el[2]});
                        stencil_value.insert(stencil_value.end(), {1 - s - t, s, t});
                        stencil_tangent.push_back({{-1.0, -1.0}});
                        stencil_tangent.push_back({{1.0, 0.0}});
                        stencil_tangent.push_back({{0.0, 1.0}});
                      }
                    close(0.5 / (3.0 * m * m));
                  }
              };
              for (unsigned int i = 0; i < m; ++i)
                for (unsigned int j = 0; i + j < m; ++j)
                  {
                    const double a = double(i) / m, b = double(j) / m, h = 1.0 / m;
                    add({{a, b}}, {{a + h, b}}, {{a, b + h}});
                    if (i + j + 1 < m)
                      add({{a + h, b}}, {{a + h, b + h}}, {{a, b + h}});
                  }
            }
        }
      update_points();
    }

    template <int dim>
    void
    Surface<dim>::update_points()
    {
      const unsigned int n = reference_weight.size();
      points.resize(n);
      point_normals.resize(n);
      point_weights.resize(n);
      point_velocities.resize(n);
      for (unsigned int q = 0; q < n; ++q)
        {
          Point<dim>                          y;
          Tensor<1, dim>                      w;
          std::array<Tensor<1, dim>, dim - 1> a;
          for (unsigned int k = stencil_start[q]; k < stencil_start[q + 1]; ++k)
            {
              const unsigned int vk = stencil_vertex[k];
              y += stencil_value[k] * Tensor<1, dim>(x[vk]);
              w += stencil_value[k] * v[vk];
              for (unsigned int d = 0; d + 1 < dim; ++d)
                a[d] += stencil_tangent[k][d] * Tensor<1, dim>(x[vk]);
            }
          Tensor<1, dim> n_q;
          double         size;
          if constexpr (dim == 2)
            {
              size = a[0].norm();
              n_q  = Tensor<1, 2>({a[0][1], -a[0][0]}) / size;
            }
          else
            {
              const Tensor<1, 3> c = cross_product_3d(a[0], a[1]);
              size                 = c.norm();
              n_q                  = c / size;
            }
          points[q]           = y;
          point_velocities[q] = w;
          point_normals[q]    = n_q;
          point_weights[q]    = reference_weight[q] * size;
        }
    }

    template <int dim>
    std::vector<Tensor<1, dim>>
    Surface<dim>::nodal_forces(const std::vector<Tensor<1, dim>> &traction) const
    {
      std::vector<Tensor<1, dim>> f(x.size());
      for (unsigned int q = 0; q < points.size(); ++q)
        for (unsigned int k = stencil_start[q]; k < stencil_start[q + 1]; ++k)
          f[stencil_vertex[k]] += stencil_value[k] * point_weights[q] * traction[q];
      return f;
    }

    template <int dim>
    double
    Surface<dim>::enclosed_volume() const
    {
      double V = 0;
      for (const auto &el : geometry.elements)
        if constexpr (dim == 2)
          V += 0.5 * (x[el[0]][0] * x[el[1]][1] - x[el[1]][0] * x[el[0]][1]);
        else
          V += Tensor<1, 3>(x[el[0]]) *
               cross_product_3d(Tensor<1, 3>(x[el[1]]), Tensor<1, 3>(x[el[2]])) / 6.0;
      return V;
    }

    namespace
    {
      /// Centroid of the region a closed surface with vertices @p x encloses (signed
      /// simplices with the origin).
      template <int dim>
      Point<dim>
      centroid_of(const std::vector<Point<dim>> &x, const SurfaceGeometry<dim> &g)
      {
        Tensor<1, dim> m;
        double         V = 0;
        for (const auto &el : g.elements)
          {
            double         v_e;
            Tensor<1, dim> c_e;
            if constexpr (dim == 2)
              {
                v_e = 0.5 * (x[el[0]][0] * x[el[1]][1] - x[el[1]][0] * x[el[0]][1]);
                c_e = (Tensor<1, 2>(x[el[0]]) + Tensor<1, 2>(x[el[1]])) / 3.0;
              }
            else
              {
                v_e = Tensor<1, 3>(x[el[0]]) *
                      cross_product_3d(Tensor<1, 3>(x[el[1]]), Tensor<1, 3>(x[el[2]])) / 6.0;
                c_e =
                  (Tensor<1, 3>(x[el[0]]) + Tensor<1, 3>(x[el[1]]) + Tensor<1, 3>(x[el[2]])) / 4.0;
              }
            V += v_e;
            m += v_e * c_e;
          }
        return Point<dim>(m / V);
      }
    } // namespace

    template <int dim>
    Point<dim>
    Surface<dim>::enclosed_centroid() const
    {
      return centroid_of(x, geometry);
    }

    template <int dim>
    Tensor<1, dim>
    Surface<dim>::centroid_acceleration(const double t) const
    {
      if (!prescribed || !geometry.closed)
        return {};
      // second difference of the centroids of the prescribed configurations
      const double h = 1e-4 * std::max(1.0, std::abs(t));
      const auto   c = [&](const double s) {
        return Tensor<1, dim>(centroid_of(configuration(s), geometry));
      };
      return (c(t + h) - 2.0 * c(t) + c(t - h)) / (h * h);
    }

    template <int dim>
    double
    Surface<dim>::displacement_since_located() const
    {
      double d = 0;
      for (std::size_t a = 0; a < x.size(); ++a)
        d = std::max(d, x[a].distance(x_located[a]));
      return d;
    }

    template std::string
    format_point(const Point<2> &);
    template std::string
    format_point(const Point<3> &);
    template SurfaceGeometry<2>
    make_geometry(const SurfaceParameters &, double);
    template SurfaceGeometry<3>
    make_geometry(const SurfaceParameters &, double);
    template void
    check_geometry<2>(const SurfaceGeometry<2> &, const std::string &);
    template void
    check_geometry<3>(const SurfaceGeometry<3> &, const std::string &);
    template class Surface<2>;
    template class Surface<3>;
  } // namespace immersed
} // namespace valvefsi
