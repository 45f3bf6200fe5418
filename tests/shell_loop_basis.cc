// Loop subdivision basis: partition of unity, corner values of the box spline, exactness of
// the evaluation next to extraordinary vertices against the limit points of a twice-subdivided
// net, and C1 continuity across element edges.
#include <valvefsi/shell/loop_basis.h>
#include <valvefsi/shell/mesh_generators.h>

#include "tests.h"

using namespace valvefsi::shell;

namespace
{
  Eigen::Vector3d
  evaluate(const SurfaceMesh &mesh, const ShapeValues &s, const int derivative = -1)
  {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (unsigned int k = 0; k < s.size(); ++k)
      x += (derivative < 0 ? s.value[k] : s.gradient[k][derivative]) * mesh.vertices[s.vertices[k]];
    return x;
  }

  // max |sum N - 1|, |sum dN|, |sum d2N| over elements and points
  double
  partition_of_unity_error(const SurfaceMesh &mesh)
  {
    const auto v2t   = vertex_triangles(mesh);
    double     error = 0;
    for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
      {
        if (!mesh.ghost_triangle.empty() && mesh.ghost_triangle[t])
          continue;
        for (const Eigen::Vector2d &xi : {Eigen::Vector2d(1. / 3, 1. / 3),
                                          Eigen::Vector2d(0.05, 0.1),
                                          Eigen::Vector2d(0.7, 0.2),
                                          Eigen::Vector2d(0.5, 0.)})
          {
            const ShapeValues s = loop_shape_functions(mesh, v2t, t, xi);
            double            n = 0;
            Eigen::Vector2d   g = Eigen::Vector2d::Zero();
            Eigen::Vector3d   h = Eigen::Vector3d::Zero();
            for (unsigned int k = 0; k < s.size(); ++k)
              n += s.value[k], g += s.gradient[k], h += s.hessian[k];
            error = std::max({error, std::abs(n - 1.), g.norm(), h.norm()});
          }
      }
    return error;
  }
} // namespace

int
main()
{
  initlog();

  // regular patch: corner values are the limit masks (1/2 centre, 1/12 ring)
  {
    double          N[12];
    Eigen::Vector2d dN[12];
    Eigen::Vector3d d2N[12];
    box_spline_basis(Eigen::Vector2d(0, 0), N, dN, d2N);
    double error = std::abs(N[0] - 0.5);
    for (int k : {1, 2, 3, 4, 5, 6})
      error = std::max(error, std::abs(N[k] - 1. / 12.));
    for (int k : {7, 8, 9, 10, 11})
      error = std::max(error, std::abs(N[k]));
    dealii::deallog << "box spline corner values: max error "
                    << (error < 1e-13 ? "< 1e-13" : "LARGE") << std::endl;
    VALVEFSI_CHECK(error < 1e-13, "box spline values at a vertex must equal the limit mask");
    // linear precision: sum N_k (i_k, j_k) = xi
    double linear = 0;
    for (const Eigen::Vector2d &xi : {Eigen::Vector2d(0.2, 0.3), Eigen::Vector2d(0.6, 0.1)})
      {
        box_spline_basis(xi, N, dN, d2N);
        Eigen::Vector2d x = Eigen::Vector2d::Zero();
        for (int k = 0; k < 12; ++k)
          x += N[k] * Eigen::Vector2d(regular_patch_lattice()[k][0], regular_patch_lattice()[k][1]);
        linear = std::max(linear, (x - xi).norm());
      }
    dealii::deallog << "box spline linear precision: " << (linear < 1e-13 ? "< 1e-13" : "LARGE")
                    << std::endl;
    VALVEFSI_CHECK(linear < 1e-13, "the box spline must reproduce linear functions");
  }

  // partition of unity on nets with extraordinary vertices and ghost layers
  {
    SurfaceMesh jack = generators::rectangle(1, 1, 6, 6, "union jack");
    jack.add_ghost_layer();
    SurfaceMesh disk = generators::disk(1, 2);
    disk.add_ghost_layer();
    SurfaceMesh sphere = generators::sphere(1, 1);
    for (const auto &[name, mesh] : {std::make_pair("union jack", &jack),
                                     std::make_pair("disk", &disk),
                                     std::make_pair("sphere", &sphere)})
      {
        const double e = partition_of_unity_error(*mesh);
        dealii::deallog << name << ": partition of unity error "
                        << (e < 1e-10 ? "< 1e-10" : "LARGE") << std::endl;
        VALVEFSI_CHECK(e < 1e-10, "shape functions must sum to one with vanishing derivatives");
      }
  }

  // exactness at extraordinary vertices: the limit point of every vertex of the twice-subdivided
  // icosahedron equals the basis evaluation on the coarse net at its parameter
  {
    const SurfaceMesh coarse = generators::sphere(1, 0); // all 12 vertices have valence 5
    std::vector<std::array<int, 4>> c1, c2;
    const SurfaceMesh               fine1      = loop_subdivide(coarse, c1);
    const SurfaceMesh               fine2      = loop_subdivide(fine1, c2);
    const auto                      v2t_coarse = vertex_triangles(coarse);
    const auto                      v2t_fine   = vertex_triangles(fine2);
    const auto                      limit      = limit_position_stencils(fine2, v2t_fine);
    // child corner parameters in the parent: (p0,m01,m02),(m01,p1,m12),(m02,m12,p2),(m12,m02,m01)
    const Eigen::Vector2d p0(0, 0), p1(1, 0), p2(0, 1);
    auto                  corners = [](const std::array<Eigen::Vector2d, 3> &q, const int c) {
      const Eigen::Vector2d m01 = 0.5 * (q[0] + q[1]), m12 = 0.5 * (q[1] + q[2]),
                            m02                             = 0.5 * (q[0] + q[2]);
      const std::array<std::array<Eigen::Vector2d, 3>, 4> r = {
        {{{q[0], m01, m02}}, {{m01, q[1], m12}}, {{m02, m12, q[2]}}, {{m12, m02, m01}}}};
      return r[c];
    };
    double       error   = 0;
    unsigned int checked = 0;
    for (unsigned int t = 0; t < coarse.n_triangles(); ++t)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          {
            const auto q  = corners(corners({{p0, p1, p2}}, a), b);
            const int  ft = c2[c1[t][a]][b];
            for (int k = 0; k < 3; ++k)
              {
                const Eigen::Vector2d xi = q[k];
                // skip the coarse vertices themselves (the recursion needs xi off the vertex)
                if ((xi - p0).norm() < 1e-12 || (xi - p1).norm() < 1e-12 ||
                    (xi - p2).norm() < 1e-12)
                  continue;
                Eigen::Vector3d x = Eigen::Vector3d::Zero();
                for (const auto &[v, w] : limit[fine2.triangles[ft][k]])
                  x += w * fine2.vertices[v];
                const ShapeValues s = loop_shape_functions(coarse, v2t_coarse, t, xi);
                error               = std::max(error, (evaluate(coarse, s) - x).norm());
                ++checked;
              }
          }
    dealii::deallog << "icosahedron: " << checked
                    << " limit points of the twice subdivided net, max distance "
                    << (error < 1e-13 ? "< 1e-13" : "LARGE") << std::endl;
    VALVEFSI_CHECK(error < 1e-13, "evaluation next to valence-5 vertices must be exact");
  }

  // C1 continuity across edges on the union jack net (valence 4 and 8)
  {
    SurfaceMesh mesh = generators::rectangle(1, 1, 4, 4, "union jack");
    // lift it into a curved surface so that tangent planes differ
    for (auto &v : mesh.vertices)
      v[2] = 0.3 * std::sin(3 * v[0]) * std::cos(2 * v[1]);
    mesh.add_ghost_layer();
    const auto                         v2t = vertex_triangles(mesh);
    std::map<std::pair<int, int>, int> owner;
    double                             position_jump = 0, normal_jump = 0;
    unsigned int                       edges = 0;
    for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
      {
        if (mesh.ghost_triangle[t])
          continue;
        for (int k = 0; k < 3; ++k)
          {
            const int  a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
            const auto it = owner.find({b, a});
            if (it == owner.end())
              {
                owner[{a, b}] = t;
                continue;
              }
            // point at 30% from a to b, evaluated in both triangles
            auto param = [&](const int tri, const int from, const int to, const double s) {
              const auto &p      = mesh.triangles[tri];
              auto        corner = [&](const int v) {
                return v == p[0]   ? Eigen::Vector2d(0, 0)
                              : v == p[1] ? Eigen::Vector2d(1, 0)
                                          : Eigen::Vector2d(0, 1);
              };
              return Eigen::Vector2d((1 - s) * corner(from) + s * corner(to));
            };
            const ShapeValues s1 = loop_shape_functions(mesh, v2t, t, param(t, a, b, 0.3));
            const ShapeValues s2 =
              loop_shape_functions(mesh, v2t, it->second, param(it->second, a, b, 0.3));
            const Eigen::Vector3d n1 =
              evaluate(mesh, s1, 0).cross(evaluate(mesh, s1, 1)).normalized();
            const Eigen::Vector3d n2 =
              evaluate(mesh, s2, 0).cross(evaluate(mesh, s2, 1)).normalized();
            position_jump =
              std::max(position_jump, (evaluate(mesh, s1) - evaluate(mesh, s2)).norm());
            normal_jump = std::max(normal_jump, (n1 - n2).norm());
            ++edges;
          }
      }
    dealii::deallog << "union jack: " << edges << " interior edges, position jump "
                    << (position_jump < 1e-13 ? "< 1e-13" : "LARGE") << ", normal jump "
                    << (normal_jump < 1e-12 ? "< 1e-12" : "LARGE") << std::endl;
    VALVEFSI_CHECK(position_jump < 1e-13 && normal_jump < 1e-12,
                   "the limit surface must be C1 across element edges");
  }
}
