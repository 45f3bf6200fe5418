#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/mesh_generators.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace valvefsi
{
  namespace shell
  {
    namespace generators
    {
      namespace
      {
        constexpr double degree = M_PI / 180.;

        void
        require(const bool condition, const std::string &message)
        {
          if (!condition)
            throw InputError("mesh generator: " + message);
        }
      } // namespace

      SurfaceMesh
      structured(const std::function<SurfaceMesh::Point(double, double)> &map,
                 const unsigned int                                       nx,
                 const unsigned int                                       ny,
                 const bool                                               periodic_x)
      {
        require(nx >= 1 && ny >= 1, "need at least one subdivision in each direction");
        require(!periodic_x || nx >= 3, "a closed direction needs at least 3 subdivisions");
        SurfaceMesh        mesh;
        const unsigned int nxv   = periodic_x ? nx : nx + 1;
        auto               index = [&](const unsigned int i, const unsigned int j) {
          return static_cast<int>((i % nxv) + nxv * j);
        };
        for (unsigned int j = 0; j <= ny; ++j)
          for (unsigned int i = 0; i < nxv; ++i)
            mesh.vertices.push_back(map(double(i) / nx, double(j) / ny));
        for (unsigned int j = 0; j < ny; ++j)
          for (unsigned int i = 0; i < nx; ++i)
            {
              mesh.triangles.push_back({{index(i, j), index(i + 1, j), index(i, j + 1)}});
              mesh.triangles.push_back({{index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)}});
            }
        // boundary ids from the parameter position of the edge ends
        std::map<int, std::pair<double, double>> param;
        for (unsigned int j = 0; j <= ny; ++j)
          for (unsigned int i = 0; i < nxv; ++i)
            param[index(i, j)] = {double(i) / nx, double(j) / ny};
        mesh.find_boundary_edges();
        for (auto &e : mesh.boundary_edges)
          {
            const auto pa = param[e.a], pb = param[e.b];
            if (pa.second == 0. && pb.second == 0.)
              e.boundary_id = 2;
            else if (pa.second == 1. && pb.second == 1.)
              e.boundary_id = 3;
            else if (pa.first == 0. && pb.first == 0.)
              e.boundary_id = 0;
            else
              e.boundary_id = 1;
          }
        return mesh;
      }

      SurfaceMesh
      rectangle(const double       lx,
                const double       ly,
                const unsigned int nx,
                const unsigned int ny,
                const std::string &pattern)
      {
        require(lx > 0 && ly > 0, "rectangle lengths must be positive");
        auto map = [&](const double s, const double t) {
          return SurfaceMesh::Point(s * lx, t * ly, 0.);
        };
        SurfaceMesh mesh = structured(map, nx, ny, false);
        if (pattern == "union jack")
          {
            // alternate the diagonal so that vertices get valence 4 and 8
            for (unsigned int j = 0; j < ny; ++j)
              for (unsigned int i = 0; i < nx; ++i)
                if ((i + j) % 2 == 1)
                  {
                    auto     &t0 = mesh.triangles[2 * (i + nx * j)];
                    auto     &t1 = mesh.triangles[2 * (i + nx * j) + 1];
                    const int a = t0[0], b = t0[1], d = t0[2], c = t1[1];
                    t0 = {{a, b, c}};
                    t1 = {{a, c, d}};
                  }
            mesh.find_boundary_edges([&](const SurfaceMesh::Point &m) {
              const double tol = 1e-10 * (lx + ly);
              if (std::abs(m[0]) < tol)
                return 0;
              if (std::abs(m[0] - lx) < tol)
                return 1;
              if (std::abs(m[1]) < tol)
                return 2;
              return 3;
            });
          }
        else
          require(pattern == "regular",
                  "unknown triangulation pattern '" + pattern +
                    "' (use 'regular' or 'union jack')");
        return mesh;
      }

      SurfaceMesh
      cylinder(const double       r,
               const double       length,
               const double       phi0,
               const double       phi1,
               const unsigned int n_circumferential,
               const unsigned int n_axial)
      {
        require(r > 0 && length > 0, "cylinder radius and length must be positive");
        require(phi1 > phi0 && phi1 - phi0 <= 360. + 1e-12,
                "cylinder needs phi0 < phi1 <= phi0+360");
        const bool closed = std::abs(phi1 - phi0 - 360.) < 1e-12;
        auto       map    = [&](const double s, const double t) {
          const double phi = (phi0 + s * (phi1 - phi0)) * degree;
          return SurfaceMesh::Point(r * std::cos(phi), r * std::sin(phi), t * length);
        };
        return structured(map, n_circumferential, n_axial, closed);
      }

      SurfaceMesh
      spherical_zone(const double       r,
                     const double       theta0,
                     const double       theta1,
                     const double       phi0,
                     const double       phi1,
                     const unsigned int n_azimuthal,
                     const unsigned int n_polar)
      {
        require(r > 0, "sphere radius must be positive");
        require(0 < theta0 && theta0 < theta1 && theta1 < 180.,
                "spherical zone needs 0 < theta0 < theta1 < 180 degrees (poles are singular; use "
                "the 'sphere' generator for a closed sphere)");
        require(phi1 > phi0 && phi1 - phi0 <= 360. + 1e-12,
                "spherical zone needs phi0 < phi1 <= phi0+360");
        const bool closed = std::abs(phi1 - phi0 - 360.) < 1e-12;
        // parameter s runs in azimuth, t in polar angle; (d/dphi x d/dtheta) points inwards, so
        // theta runs from theta1 down to theta0 to keep the normal outwards
        auto map = [&](const double s, const double t) {
          const double phi   = (phi0 + s * (phi1 - phi0)) * degree;
          const double theta = (theta1 - t * (theta1 - theta0)) * degree;
          return SurfaceMesh::Point(r * std::sin(theta) * std::cos(phi),
                                    r * std::sin(theta) * std::sin(phi),
                                    r * std::cos(theta));
        };
        SurfaceMesh mesh = structured(map, n_azimuthal, n_polar, closed);
        // structured() numbers t=0 (theta1) as 2 and t=1 (theta0) as 3: swap to the documented ids
        for (auto &e : mesh.boundary_edges)
          if (e.boundary_id == 2 || e.boundary_id == 3)
            e.boundary_id = 5 - e.boundary_id;
        return mesh;
      }

      SurfaceMesh
      refine_uniformly(const SurfaceMesh &mesh)
      {
        SurfaceMesh                        fine;
        std::map<std::pair<int, int>, int> midpoint;
        fine.vertices = mesh.vertices;
        auto mid      = [&](int a, int b) {
          if (a > b)
            std::swap(a, b);
          auto it = midpoint.find({a, b});
          if (it != midpoint.end())
            return it->second;
          fine.vertices.push_back(0.5 * (mesh.vertices[a] + mesh.vertices[b]));
          return midpoint[{a, b}] = fine.vertices.size() - 1;
        };
        for (unsigned int k = 0; k < mesh.triangles.size(); ++k)
          {
            const auto &t   = mesh.triangles[k];
            const int   m01 = mid(t[0], t[1]), m12 = mid(t[1], t[2]), m02 = mid(t[0], t[2]);
            fine.triangles.push_back({{t[0], m01, m02}});
            fine.triangles.push_back({{m01, t[1], m12}});
            fine.triangles.push_back({{m02, m12, t[2]}});
            fine.triangles.push_back({{m12, m02, m01}});
            // children inherit the fiber direction and the tag
            for (int c = 0; c < 4; ++c)
              {
                if (!mesh.fiber_direction.empty())
                  fine.fiber_direction.push_back(mesh.fiber_direction[k]);
                if (!mesh.triangle_tag.empty())
                  fine.triangle_tag.push_back(mesh.triangle_tag[k]);
              }
          }
        fine.find_boundary_edges();
        return fine;
      }

      SurfaceMesh
      sphere(const double r, const unsigned int refinements)
      {
        require(r > 0, "sphere radius must be positive");
        const double phi = (1. + std::sqrt(5.)) / 2.;
        SurfaceMesh  mesh;
        const double icosahedron[12][3] = {{-1, phi, 0},
                                           {1, phi, 0},
                                           {-1, -phi, 0},
                                           {1, -phi, 0},
                                           {0, -1, phi},
                                           {0, 1, phi},
                                           {0, -1, -phi},
                                           {0, 1, -phi},
                                           {phi, 0, -1},
                                           {phi, 0, 1},
                                           {-phi, 0, -1},
                                           {-phi, 0, 1}};
        for (const auto &p : icosahedron)
          mesh.vertices.emplace_back(p[0], p[1], p[2]);
        mesh.triangles = {{{0, 11, 5}}, {{0, 5, 1}},  {{0, 1, 7}},   {{0, 7, 10}}, {{0, 10, 11}},
                          {{1, 5, 9}},  {{5, 11, 4}}, {{11, 10, 2}}, {{10, 7, 6}}, {{7, 1, 8}},
                          {{3, 9, 4}},  {{3, 4, 2}},  {{3, 2, 6}},   {{3, 6, 8}},  {{3, 8, 9}},
                          {{4, 9, 5}},  {{2, 4, 11}}, {{6, 2, 10}},  {{8, 6, 7}},  {{9, 8, 1}}};
        for (unsigned int k = 0; k < refinements; ++k)
          mesh = refine_uniformly(mesh);
        for (auto &v : mesh.vertices)
          v *= r / v.norm();
        mesh.find_boundary_edges();
        return mesh;
      }

      SurfaceMesh
      disk(const double r, const unsigned int refinements)
      {
        require(r > 0, "disk radius must be positive");
        SurfaceMesh mesh;
        mesh.vertices.emplace_back(0, 0, 0);
        for (int k = 0; k < 6; ++k)
          mesh.vertices.emplace_back(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3), 0.);
        for (int k = 0; k < 6; ++k)
          mesh.triangles.push_back({{0, 1 + k, 1 + (k + 1) % 6}});
        for (unsigned int k = 0; k < refinements; ++k)
          mesh = refine_uniformly(mesh);
        // map the hexagon radially onto the disk: a point at hexagon "radius" rho (1 on the
        // hexagon boundary) goes to radius rho*r
        for (auto &v : mesh.vertices)
          {
            const double a          = std::atan2(v[1], v[0]);
            const double sector     = std::floor((a + 1e-12) / (M_PI / 3));
            const double local      = a - (sector + 0.5) * M_PI / 3; // angle from the edge normal
            const double hex_radius = std::cos(M_PI / 6) / std::cos(local);
            const double rho        = v.norm() / hex_radius;
            if (v.norm() > 0)
              v *= rho * r / v.norm();
          }
        mesh.find_boundary_edges();
        return mesh;
      }

      SurfaceMesh
      bioprosthetic_valve(const ValveGeometry &g)
      {
        require(g.radius > 0 && g.height > 0, "valve radius and height must be positive");
        require(g.commissure_height > 0 && g.commissure_height < 1,
                "valve commissure height must lie in (0, 1) (fraction of the height)");
        require(g.commissure_gap >= 0 && g.commissure_gap < 60, "valve commissure gap in [0, 60)");
        require(g.free_edge_reach >= 0 && g.free_edge_reach < 1,
                "valve free edge reach must lie in [0, 1)");
        require(g.n_across >= 2 && g.n_along >= 2, "a leaflet needs at least 2 x 2 intervals");
        require(g.coaptation_height >= 0 && g.coaptation_height < 1 + g.free_edge_rise,
                "valve coaptation height must lie in [0, 1 + free edge rise) (fraction of H)");
        require(g.fibers == "asymmetric" || g.fibers == "symmetric" || g.fibers == "none",
                "valve fibers must be asymmetric, symmetric or none");
        const double R = g.radius, H = g.height, hc = g.commissure_height * H;
        const double half = (60. - 0.5 * g.commissure_gap) * M_PI / 180.;
        SurfaceMesh  valve;
        for (int k = 0; k < 3; ++k)
          {
            const double phi_c          = 2. * M_PI / 3. * k;
            auto         cylinder_point = [&](const double s, const double z) {
              const double phi = phi_c + half * s;
              return SurfaceMesh::Point(R * std::cos(phi), R * std::sin(phi), z);
            };
            const SurfaceMesh::Point Cm = cylinder_point(-1, H), Cp = cylinder_point(1, H);
            const bool               coapted = g.coaptation_height > 0.;
            // the point near the axis where a coapted leaflet's two free-edge lines meet
            const SurfaceMesh::Point C0 =
              (R * std::sin(0.5 * g.commissure_gap * M_PI / 180.) / std::sin(M_PI / 3.)) *
              SurfaceMesh::Point(std::cos(phi_c), std::sin(phi_c), 0.);
            auto free_edge = [&](const double s) {
              SurfaceMesh::Point F;
              if (coapted)
                F = C0 + std::abs(s) * ((s < 0. ? Cm : Cp) - C0);
              else
                {
                  const SurfaceMesh::Point P = 0.5 * (1. - s) * Cm + 0.5 * (1. + s) * Cp;
                  const double             b = g.free_edge_reach * (1. - s * s);
                  F                          = (1. - b) * P;
                }
              F[2] = H * (1. + g.free_edge_rise * (1. - s * s));
              return F;
            };
            const double band = g.coaptation_height * H;
            // fraction of t in the band: its share of the leaflet's length at s = 0
            const double tau =
              coapted ? band / (band + (free_edge(0.) - band * SurfaceMesh::Point::UnitZ() -
                                        cylinder_point(0., 0.))
                                         .norm())
                      : 0.;
            // the free edge is spaced evenly by arc length (with a reach near 1 the curve
            // slows down at its middle and equal steps in s would crowd the vertices there)
            const unsigned int  n_table = 4000;
            std::vector<double> arc(n_table + 1, 0.);
            for (unsigned int i = 1; i <= n_table; ++i)
              arc[i] = arc[i - 1] +
                       (free_edge(-1. + 2. * i / n_table) - free_edge(-1. + 2. * (i - 1) / n_table))
                         .norm();
            auto even = [&](const double s) {
              const double       target = 0.5 * (s + 1.) * arc.back();
              const auto         it     = std::lower_bound(arc.begin(), arc.end(), target);
              const unsigned int i = std::max<long>(1, std::min<long>(n_table, it - arc.begin()));
              const double       w = (target - arc[i - 1]) / std::max(arc[i] - arc[i - 1], 1e-300);
              return -1. + 2. * (i - 1 + w) / n_table;
            };
            auto map = [&](const double u, const double v) {
              const double             s = 2. * u - 1., t = v;
              const SurfaceMesh::Point A = cylinder_point(s, (H - hc) * s * s);
              const SurfaceMesh::Point F = free_edge(even(s));
              // lower edge of the coaptation band (F itself without one); at a commissure it
              // lies on the vertical attachment, tau of the way down
              const SurfaceMesh::Point B =
                F - (band * (1. - s * s) + tau * hc * s * s) * SurfaceMesh::Point::UnitZ();
              if (t > 1. - tau)
                return SurfaceMesh::Point(B + (t - 1. + tau) / tau * (F - B));
              const double       tb = t / (1. - tau);
              SurfaceMesh::Point X  = (1. - tb) * A + tb * B;
              X[2] -= g.belly_sag * H * std::sin(M_PI * tb) * (1. - s * s);
              return X;
            };
            SurfaceMesh leaflet = structured(map, g.n_across, g.n_along, false);
            const int   offset  = valve.vertices.size();
            for (const auto &x : leaflet.vertices)
              valve.vertices.push_back(x);
            for (unsigned int t = 0; t < leaflet.triangles.size(); ++t)
              {
                const auto &tri = leaflet.triangles[t];
                valve.triangles.push_back({{tri[0] + offset, tri[1] + offset, tri[2] + offset}});
                // parameter position of the triangle's centroid (structured numbering)
                double su = 0., tv = 0.;
                for (const int v : tri)
                  {
                    su += double(v % (g.n_across + 1)) / g.n_across;
                    tv += double(v / (g.n_across + 1)) / g.n_along;
                  }
                const double s = 2. * su / 3. - 1., tt = tv / 3.;
                int          tag = 0;
                if (std::abs(s) > 0.8)
                  tag = 1;
                else if (std::abs(s) < 0.25 && tt > 0.8)
                  tag = 2;
                else if (std::abs(s) < 0.4 && tt > 0.3 && tt < 0.6)
                  tag = 3;
                valve.triangle_tag.push_back(tag + 10 * k);
                if (g.fibers != "none")
                  {
                    const auto &x0 = leaflet.vertices[tri[0]], &x1 = leaflet.vertices[tri[1]],
                               &x2          = leaflet.vertices[tri[2]];
                    const Eigen::Vector3d n = (x1 - x0).cross(x2 - x0).normalized();
                    const Eigen::Vector3d e = Eigen::Vector3d::UnitZ().cross(n).normalized();
                    double                a = g.fiber_angle * M_PI / 180.;
                    if (g.fibers == "symmetric" && s > 0.)
                      a = -a;
                    valve.fiber_direction.push_back(std::cos(a) * e + std::sin(a) * n.cross(e));
                  }
              }
          }
        // boundary ids: the free edge is the t = 1 row of each leaflet's structured net
        valve.find_boundary_edges();
        const int per_leaflet  = (g.n_across + 1) * (g.n_along + 1);
        auto      on_free_edge = [&](const int v) {
          return int((v % per_leaflet) / (g.n_across + 1)) == int(g.n_along);
        };
        for (auto &e : valve.boundary_edges)
          e.boundary_id = (on_free_edge(e.a) && on_free_edge(e.b)) ? 1 : 0;
        return valve;
      }
    } // namespace generators
  }   // namespace shell
} // namespace valvefsi
