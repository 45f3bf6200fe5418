// ShellModel: setup of the elements (quadrature points on the limit surface), edges, supports
// and constraints, and the sparsity pattern of the tangent.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/shell_model.h>
#include <valvefsi/shell/sparse_direct.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "shell_kinematics.h"
#include <omp.h>

namespace valvefsi
{
  namespace shell
  {
    using namespace kinematics;

    ShellModel::ShellModel(const SurfaceMesh              &mesh_with_ghosts,
                           std::shared_ptr<const Material> material,
                           const ShellSettings            &settings)
      : mesh(mesh_with_ghosts)
      , material(std::move(material))
      , settings(settings)
    {
      if (!(settings.thickness > 0.))
        throw InputError("shell: 'thickness' must be > 0");
      v2t           = vertex_triangles(mesh);
      limit_stencil = limit_position_stencils(mesh, v2t);
      setup_elements();
      setup_edges();
      for (std::size_t k = 0; k < settings.point_supports.size(); ++k)
        {
          const auto  &x = settings.point_supports[k];
          PointSupport ps;
          if (k < settings.point_support_components.size())
            for (int c = 0; c < 3; ++c)
              ps.held[c] = settings.point_support_components[k][c] ? 1. : 0.;
          for (const auto &[w, weight] : limit_stencil[nearest_vertex(x)])
            if (weight != 0.)
              {
                ps.vertices.push_back(w);
                ps.weights.push_back(weight);
              }
          point_supports.push_back(ps);
        }
      setup_pattern();
      setup_constraints();
      for (const auto &p : settings.point_loads)
        point_forces.emplace_back(nearest_vertex(p.position), p.force);
    }

    ShapeValues
    ShellModel::shape_functions(const int triangle, const Eigen::Vector2d &xi) const
    {
      return loop_shape_functions(mesh, v2t, triangle, xi);
    }

    ShellModel::QuadraturePoint
    ShellModel::make_quadrature_point(const Element &e, const ShapeValues &s, const double w) const
    {
      QuadraturePoint q;
      q.weight = w;
      q.shape.assign(e.vertices.size(), {{0, 0, 0, 0, 0, 0}});
      q.X                  = Eigen::Vector3d::Zero();
      Eigen::Vector3d A[5] = {Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero()};
      for (unsigned int k = 0; k < s.size(); ++k)
        {
          const int local =
            std::find(e.vertices.begin(), e.vertices.end(), s.vertices[k]) - e.vertices.begin();
          auto &d       = q.shape[local];
          d             = {{s.value[k],
                            s.gradient[k][0],
                            s.gradient[k][1],
                            s.hessian[k][0],
                            s.hessian[k][1],
                            s.hessian[k][2]}};
          const auto &X = mesh.vertices[s.vertices[k]];
          q.X += d[0] * X;
          for (int j = 0; j < 5; ++j)
            A[j] += d[j + 1] * X;
        }
      const Eigen::Vector3d n = A[0].cross(A[1]);
      if (n.norm() < 1e-14 * A[0].norm() * A[1].norm())
        {
          std::ostringstream msg;
          msg << "shell: the limit surface of triangle " << e.triangle
              << " is degenerate (zero tangent-plane area)";
          throw InputError(msg.str());
        }
      q.A3  = n.normalized();
      q.jxw = w * n.norm();
      if (settings.modulus_scale)
        {
          q.modulus = settings.modulus_scale(q.X);
          if (!(q.modulus > 0.) || !std::isfinite(q.modulus))
            {
              std::ostringstream msg;
              msg << "shell: the modulus scale is " << q.modulus << " at (" << q.X.transpose()
                  << ") in triangle " << e.triangle << "; it must be positive";
              throw InputError(msg.str());
            }
        }
      if (settings.surface_load)
        q.load = settings.surface_load(q.X);
      for (int j = 0; j < 5; ++j)
        q.A[j] = A[j];
      q.metric[0]    = A[0].dot(A[0]);
      q.metric[1]    = A[1].dot(A[1]);
      q.metric[2]    = A[0].dot(A[1]);
      q.curvature[0] = A[2].dot(q.A3);
      q.curvature[1] = A[3].dot(q.A3);
      q.curvature[2] = A[4].dot(q.A3);

      // local Cartesian material frame
      Eigen::Vector3d       e1;
      const Eigen::Vector3d fiber =
        mesh.fiber_direction.empty() ? settings.fiber_direction : mesh.fiber_direction[e.triangle];
      if (material->is_anisotropic() || !mesh.fiber_direction.empty())
        {
          e1 = fiber - fiber.dot(q.A3) * q.A3;
          if (e1.norm() < 1e-8 * std::max(1., fiber.norm()))
            {
              std::ostringstream msg;
              msg << "shell: the fiber direction is normal to the surface at triangle "
                  << e.triangle << "; choose a 'fiber direction' that lies in the surface";
              throw InputError(msg.str());
            }
          e1.normalize();
          const double angle = settings.fiber_angle * M_PI / 180.;
          e1                 = std::cos(angle) * e1 + std::sin(angle) * q.A3.cross(e1);
        }
      else
        e1 = A[0].normalized();
      const Eigen::Vector3d e2 = q.A3.cross(e1);
      // contravariant base vectors G^a = G^{ab} A_b
      Eigen::Matrix2d G;
      G << q.metric[0], q.metric[2], q.metric[2], q.metric[1];
      const Eigen::Matrix2d Ginv = G.inverse();
      const Eigen::Vector3d G1   = Ginv(0, 0) * A[0] + Ginv(0, 1) * A[1];
      const Eigen::Vector3d G2   = Ginv(1, 0) * A[0] + Ginv(1, 1) * A[1];
      q.T[0][0]                  = e1.dot(G1);
      q.T[0][1]                  = e1.dot(G2);
      q.T[1][0]                  = e2.dot(G1);
      q.T[1][1]                  = e2.dot(G2);
      return q;
    }

    void
    ShellModel::setup_elements()
    {
      const auto rule = triangle_rule(settings.quadrature_points);
      for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
        {
          if (!mesh.ghost_triangle.empty() && mesh.ghost_triangle[t])
            continue;
          Element e;
          e.triangle = t;
          std::vector<ShapeValues> shapes;
          for (const auto &[xi, w] : rule)
            shapes.push_back(shape_functions(t, xi));
          // the centroid serves the output; evaluated once here, not at every output step
          shapes.push_back(shape_functions(t, Eigen::Vector2d(1. / 3., 1. / 3.)));
          for (const auto &sv : shapes)
            for (const int v : sv.vertices)
              if (std::find(e.vertices.begin(), e.vertices.end(), v) == e.vertices.end())
                e.vertices.push_back(v);
          for (unsigned int k = 0; k < rule.size(); ++k)
            e.qp.push_back(make_quadrature_point(e, shapes[k], rule[k].second));
          e.centroid = make_quadrature_point(e, shapes.back(), 0.5);
          elements.push_back(std::move(e));
          element_triangle.push_back(t);
        }
      elements_of_vertex.assign(mesh.n_vertices(), {});
      for (unsigned int k = 0; k < elements.size(); ++k)
        for (const int v : elements[k].vertices)
          elements_of_vertex[v].push_back(k);
    }

    void
    ShellModel::setup_edges()
    {
      std::map<int, int> support_of, load_of;
      for (unsigned int k = 0; k < settings.supports.size(); ++k)
        if (!support_of.emplace(settings.supports[k].boundary_id, k).second)
          throw InputError("shell/boundary conditions: boundary id " +
                           std::to_string(settings.supports[k].boundary_id) +
                           " has more than one support");
      for (unsigned int k = 0; k < settings.edge_loads.size(); ++k)
        if (!load_of.emplace(settings.edge_loads[k].boundary_id, k).second)
          throw InputError("shell/loads: boundary id " +
                           std::to_string(settings.edge_loads[k].boundary_id) +
                           " has more than one edge load");
      std::set<int> known_ids;
      for (const auto &b : mesh.boundary_edges)
        known_ids.insert(b.boundary_id);
      for (const auto &[id, k] : support_of)
        if (!known_ids.count(id))
          throw InputError("shell/boundary conditions: the mesh has no boundary with id " +
                           std::to_string(id));
      for (const auto &[id, k] : load_of)
        if (!known_ids.count(id))
          throw InputError("shell/loads: the mesh has no boundary with id " + std::to_string(id));

      // Penalty points per boundary edge, by support kind. The boundary trace of the limit
      // surface has about one coefficient per edge (plus a few per side); too many point
      // conditions over-constrain the rows next to a corner and lock, too few leave trace modes
      // free. Measured on the clamped / simply supported square plate (doc/shell-benchmarks.md)
      // (pinned 2, clamped and symmetry 1 for displacement and 1 for the normal rotation).
      // Prescribed displacements are strong constraints on the control net instead.
      auto gauss_rule = [](const int n) -> std::vector<std::pair<double, double>> {
        if (n == 1)
          return {{0.5, 1.}};
        if (n == 2)
          return {{0.5 - 0.5 / std::sqrt(3.), 0.5}, {0.5 + 0.5 / std::sqrt(3.), 0.5}};
        return {{0.5 - 0.5 * std::sqrt(0.6), 5. / 18.},
                {0.5, 8. / 18.},
                {0.5 + 0.5 * std::sqrt(0.6), 5. / 18.}};
      };
      auto displacement_points = [](const ShellSettings::Support::Kind kind) {
        return (kind == ShellSettings::Support::pinned || kind == ShellSettings::Support::symmetry)
                 ? 2
                 : 1;
      };
      const std::vector<std::pair<double, double>> load_rule = {
        {0.5 - 0.5 * std::sqrt(0.6), 5. / 18.},
        {0.5, 8. / 18.},
        {0.5 + 0.5 * std::sqrt(0.6), 5. / 18.}};
      for (const auto &b : mesh.boundary_edges)
        {
          const int   support = support_of.count(b.boundary_id) ? support_of[b.boundary_id] : -1;
          const int   load    = load_of.count(b.boundary_id) ? load_of[b.boundary_id] : -1;
          const auto &t       = mesh.triangles[b.triangle];
          int         k       = 0;
          while (t[k] != b.a)
            ++k;
          auto add_points = [&](const std::vector<std::pair<double, double>> &rule,
                                const int                                     point_support,
                                const int                                     point_load,
                                const int                                     terms) {
            for (const auto &[s, w] : rule)
              {
                Eigen::Vector2d xi, dxi_ds;
                if (k == 0)
                  xi = {s, 0.}, dxi_ds = {1., 0.};
                else if (k == 1)
                  xi = {1. - s, s}, dxi_ds = {-1., 1.};
                else
                  xi = {0., 1. - s}, dxi_ds = {0., -1.};
                const ShapeValues sv = shape_functions(b.triangle, xi);
                EdgePoint         p;
                p.vertices = sv.vertices;
                p.X.setZero();
                Eigen::Vector3d A1 = Eigen::Vector3d::Zero(), A2 = Eigen::Vector3d::Zero();
                for (unsigned int i = 0; i < sv.size(); ++i)
                  {
                    p.shape.push_back({{sv.value[i], sv.gradient[i][0], sv.gradient[i][1]}});
                    p.X += sv.value[i] * mesh.vertices[sv.vertices[i]];
                    A1 += sv.gradient[i][0] * mesh.vertices[sv.vertices[i]];
                    A2 += sv.gradient[i][1] * mesh.vertices[sv.vertices[i]];
                  }
                const Eigen::Vector3d dX = dxi_ds[0] * A1 + dxi_ds[1] * A2;
                p.weight                 = w * dX.norm();
                p.tangent                = dX.normalized();
                p.A3                     = unit_normal(A1, A2);
                p.A1                     = A1;
                p.A2                     = A2;
                p.a3_accepted            = p.A3;
                p.length_scale           = (mesh.vertices[b.a] - mesh.vertices[b.b]).norm();
                p.support                = point_support;
                p.load                   = point_load;
                p.terms                  = terms;
                edge_points.push_back(std::move(p));
              }
          };
          if (support >= 0 && settings.supports[support].kind == ShellSettings::Support::prescribed)
            continue; // imposed strongly on the control net, see setup_constraints()
          if (support >= 0)
            {
              const auto kind = settings.supports[support].kind;
              add_points(gauss_rule(displacement_points(kind)), support, -1, 1);
              if (kind == ShellSettings::Support::clamped ||
                  kind == ShellSettings::Support::symmetry)
                add_points(gauss_rule(1), support, -1, 2);
            }
          if (load >= 0)
            add_points(load_rule, -1, load, 0);
        }
    }

    void
    ShellModel::setup_constraints()
    {
      // Prescribed displacement g(X): the control vertices whose basis functions reach past
      // the boundary edges with that id (the edge vertices, their ghost vertices and the first
      // interior row: the one-rings of the edge vertices) move by lambda g(X_vertex). Loop
      // subdivision reproduces linear fields and the elements near the boundary then carry
      // exactly the interpolated state, so a linear g gives the exact homogeneous solution (the
      // membrane patch test); a curved g is matched to O(h^2).
      std::map<int, Eigen::Vector3d> value_of;
      for (const auto &b : mesh.boundary_edges)
        for (const auto &sup : settings.supports)
          if (sup.kind == ShellSettings::Support::prescribed && sup.boundary_id == b.boundary_id)
            for (const int v : {b.a, b.b})
              for (const int t : v2t[v])
                for (const int w : mesh.triangles[t])
                  if (!value_of.count(w))
                    value_of[w] = sup.displacement(mesh.vertices[w]);
      for (const auto &[v, g] : value_of)
        for (int c = 0; c < 3; ++c)
          constraints.emplace_back(3 * v + c, g[c]);

      // extrapolated ghosts: those made for at least one unsupported or symmetry boundary edge
      // and not prescribed; their stencils are resolved down to vertices that are not
      // extrapolated. A symmetry edge (penalty on the normal displacement and rotation) leaves
      // the in-plane components of its ghosts as free as a free edge does.
      if (!settings.extrapolate_free_ghosts || mesh.ghost_stencil.size() != mesh.n_vertices())
        return;
      std::set<int> supported;
      for (const auto &sup : settings.supports)
        if (sup.kind != ShellSettings::Support::symmetry)
          supported.insert(sup.boundary_id);
      std::vector<char> extrapolated(mesh.n_vertices(), 0);
      for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
        if (mesh.ghost_vertex[v] && !value_of.count(v))
          for (const int id : mesh.ghost_boundary_ids[v])
            if (!supported.count(id))
              extrapolated[v] = 1;
      std::map<int, std::map<int, double>>              resolved;
      std::function<const std::map<int, double> &(int)> resolve =
        [&](const int v) -> const std::map<int, double> & {
        auto it = resolved.find(v);
        if (it != resolved.end())
          return it->second;
        std::map<int, double> r;
        for (const auto &[w, c] : mesh.ghost_stencil[v])
          {
            if (w >= int(extrapolated.size()) || !extrapolated[w])
              r[w] += c;
            else
              for (const auto &[x, d] : resolve(w))
                r[x] += c * d;
          }
        return resolved[v] = r;
      };
      for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
        if (extrapolated[v])
          {
            const auto &r = resolve(v);
            for (int c = 0; c < 3; ++c)
              {
                std::vector<std::pair<int, double>> masters;
                for (const auto &[w, weight] : r)
                  if (weight != 0.)
                    masters.emplace_back(3 * w + c, weight);
                ghost_constraints.emplace_back(3 * v + c, masters);
              }
          }
    }

    void
    ShellModel::setup_pattern()
    {
      // vertex couplings, then every coupled vertex pair as a full 3 x 3 block; within column
      // 3 w + d the rows of vertex v start at outer(3 w + d) + block offset of (v, w), the same
      // offset for d = 0, 1, 2
      std::vector<std::vector<int>> coupled(mesh.n_vertices());
      auto                          add = [&](const std::vector<int> &vs) {
        for (const int w : vs)
          coupled[w].insert(coupled[w].end(), vs.begin(), vs.end());
      };
      for (const auto &e : elements)
        add(e.vertices);
      for (const auto &p : edge_points)
        add(p.vertices);
      for (const auto &p : point_supports)
        add(p.vertices);
      Eigen::VectorXi nnz(n_dofs());
      for (unsigned int w = 0; w < coupled.size(); ++w)
        {
          auto &c = coupled[w];
          std::sort(c.begin(), c.end());
          c.erase(std::unique(c.begin(), c.end()), c.end());
          for (int d = 0; d < 3; ++d)
            nnz[3 * w + d] = 3 * c.size();
        }
      pattern.resize(n_dofs(), n_dofs());
      pattern.reserve(nnz);
      for (unsigned int w = 0; w < coupled.size(); ++w)
        for (int d = 0; d < 3; ++d)
          for (const int v : coupled[w])
            for (int c = 0; c < 3; ++c)
              pattern.insert(3 * v + c, 3 * w + d) = 0.;
      pattern.makeCompressed();
      auto offsets = [&](const std::vector<int> &vs) {
        std::vector<int> r(vs.size() * vs.size());
        for (unsigned int J = 0; J < vs.size(); ++J)
          {
            const auto &c = coupled[vs[J]];
            for (unsigned int I = 0; I < vs.size(); ++I)
              r[I * vs.size() + J] = 3 * (std::lower_bound(c.begin(), c.end(), vs[I]) - c.begin());
          }
        return r;
      };
      for (auto &e : elements)
        e.block_offset = offsets(e.vertices);
      for (auto &p : edge_points)
        p.block_offset = offsets(p.vertices);
      for (auto &p : point_supports)
        p.block_offset = offsets(p.vertices);
    }

  } // namespace shell
} // namespace valvefsi
