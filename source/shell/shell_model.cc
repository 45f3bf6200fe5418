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

#include <omp.h>

namespace valvefsi
{
  namespace shell
  {
    namespace
    {
      using HD9 = HyperDual<9>;

      // quadrature on the parameter triangle {xi1, xi2 >= 0, xi1 + xi2 <= 1}, weights sum to 1/2
      std::vector<std::pair<Eigen::Vector2d, double>>
      triangle_rule(const unsigned int n)
      {
        std::vector<std::pair<Eigen::Vector2d, double>> r;
        if (n == 1)
          r.push_back({Eigen::Vector2d(1. / 3., 1. / 3.), 0.5});
        else if (n == 3)
          {
            for (const auto &p : {Eigen::Vector2d(1. / 6., 1. / 6.),
                                  Eigen::Vector2d(2. / 3., 1. / 6.),
                                  Eigen::Vector2d(1. / 6., 2. / 3.)})
              r.push_back({p, 1. / 6.});
          }
        else if (n == 6)
          {
            // Dunavant degree 4
            const double a = 0.445948490915965, wa = 0.223381589678011 / 2;
            const double b = 0.091576213509771, wb = 0.109951743655322 / 2;
            for (const auto &[c, w] : {std::make_pair(a, wa), std::make_pair(b, wb)})
              {
                r.push_back({Eigen::Vector2d(c, c), w});
                r.push_back({Eigen::Vector2d(1 - 2 * c, c), w});
                r.push_back({Eigen::Vector2d(c, 1 - 2 * c), w});
              }
          }
        else
          throw InputError("shell: 'quadrature points' must be 1, 3 or 6");
        return r;
      }

      template <typename Number>
      Vec3<Number>
      cross(const Eigen::Vector3d &a, const Vec3<Number> &b)
      {
        return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
      }
      template <typename Number>
      Vec3<Number>
      cross(const Vec3<Number> &a, const Eigen::Vector3d &b)
      {
        return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
      }

      /**
       * Change of the unit normal, a3 - A3, from the tangent increments d1, d2 (a_i = A_i + d_i),
       * without forming a3 and A3 separately: with N = A1 x A2, n = N + dn,
       * a3 - A3 = dn/|n| - N (|n| - |N|) / (|n| |N|), |n| - |N| = (2 N.dn + dn.dn) / (|n| + |N|).
       * Small strains on large coordinates keep their digits.
       */
      template <typename Number>
      Vec3<Number>
      normal_change(const Eigen::Vector3d &A1,
                    const Eigen::Vector3d &A2,
                    const Vec3<Number>    &d1,
                    const Vec3<Number>    &d2)
      {
        using std::sqrt;
        const Eigen::Vector3d N  = A1.cross(A2);
        const double          s0 = N.norm();
        const Vec3<Number>    c1 = cross(A1, d2), c2 = cross(d1, A2), c3 = cross(d1, d2);
        Vec3<Number>          dn;
        for (int c = 0; c < 3; ++c)
          dn[c] = c1[c] + c2[c] + c3[c];
        const Number ds2 = 2. * dot(dn, N) + dot(dn, dn);
        const Number sn  = sqrt(s0 * s0 + ds2);
        const Number k   = ds2 / ((sn + s0) * sn * s0);
        const Number inv = 1. / sn;
        Vec3<Number> r;
        for (int c = 0; c < 3; ++c)
          r[c] = dn[c] * inv - N[c] * k;
        return r;
      }

      /// Linearised change of the unit normal: (I - A3 A3) (A1 x d2 + d1 x A2) / |A1 x A2|.
      template <typename Number>
      Vec3<Number>
      linear_normal_change(const Eigen::Vector3d &A1,
                           const Eigen::Vector3d &A2,
                           const Vec3<Number>    &d1,
                           const Vec3<Number>    &d2)
      {
        const Eigen::Vector3d N  = A1.cross(A2);
        const double          s0 = N.norm();
        const Eigen::Vector3d A3 = N / s0;
        const Vec3<Number>    c1 = cross(A1, d2), c2 = cross(d1, A2);
        Vec3<Number>          dn;
        for (int c = 0; c < 3; ++c)
          dn[c] = c1[c] + c2[c];
        const Number an = dot(dn, A3);
        Vec3<Number> r;
        for (int c = 0; c < 3; ++c)
          r[c] = (dn[c] - A3[c] * an) * (1. / s0);
        return r;
      }

      /**
       * Membrane and bending strains in the Cartesian material frame of a quadrature point from
       * the displacement derivatives d[0..4] = u_1, u_2, u_11, u_22, u_12 (thesis eqs. 2.16,
       * 2.17), in increment form: E_ab = (A_a.d_b + d_a.A_b + d_a.d_b)/2 and
       * K_ab = B_ab - b_ab = -(d_ab.a3 + A_ab.(a3 - A3)). Linear kinematics drop the terms
       * quadratic in d (a3 -> A3 in the first product, linearised a3 - A3 in the second).
       */
      template <typename Number, typename QP>
      std::array<Number, 6>
      cartesian_strains(const Vec3<Number> d[5], const QP &q, const bool linear)
      {
        const auto  &A   = q.A;
        const double nl  = linear ? 0. : 1.;
        const Number e11 = dot(d[0], A[0]) + (0.5 * nl) * dot(d[0], d[0]);
        const Number e22 = dot(d[1], A[1]) + (0.5 * nl) * dot(d[1], d[1]);
        const Number e12 = 0.5 * (dot(d[0], A[1]) + dot(d[1], A[0])) + (0.5 * nl) * dot(d[0], d[1]);
        const Vec3<Number> da3 = linear ? linear_normal_change(A[0], A[1], d[0], d[1])
                                        : normal_change(A[0], A[1], d[0], d[1]);
        Vec3<Number>       a3;
        for (int c = 0; c < 3; ++c)
          a3[c] = q.A3[c] + nl * da3[c];
        const Number k11 = -(dot(d[2], a3) + dot(da3, A[2]));
        const Number k22 = -(dot(d[3], a3) + dot(da3, A[3]));
        const Number k12 = -(dot(d[4], a3) + dot(da3, A[4]));
        const auto  &T   = q.T;
        auto rotate = [&](const Number &x11, const Number &x22, const Number &x12, Number *out) {
          out[0] =
            (T[0][0] * T[0][0]) * x11 + (2 * T[0][0] * T[0][1]) * x12 + (T[0][1] * T[0][1]) * x22;
          out[1] =
            (T[1][0] * T[1][0]) * x11 + (2 * T[1][0] * T[1][1]) * x12 + (T[1][1] * T[1][1]) * x22;
          out[2] = (T[0][0] * T[1][0]) * x11 + (T[0][0] * T[1][1] + T[0][1] * T[1][0]) * x12 +
                   (T[0][1] * T[1][1]) * x22;
        };
        std::array<Number, 6> s;
        rotate(e11, e22, e12, &s[0]);
        rotate(k11, k22, k12, &s[3]);
        return s;
      }

      /**
       * The six Cartesian strains of cartesian_strains() with their first and second derivatives
       * with respect to the 15 surface derivatives x = (u_1, u_2, u_11, u_22, u_12) of the
       * displacement, written out by hand. The membrane strains are quadratic in u_1, u_2 and the
       * curvature changes K_ab = -(a_ab.a3 - A_ab.A3) are linear in a_ab = A_ab + u_ab, so only
       * the unit normal a3(u_1, u_2) needs second-order automatic differentiation, with 6
       * variables instead of 15 (about ten times fewer operations per quadrature point than
       * differentiating everything with HyperDual<15>; same numbers to rounding).
       */
      class StrainJet
      {
      public:
        template <typename QP>
        StrainJet(const Eigen::Vector3d d[5], const QP &q, const bool linear)
          : nl(linear ? 0. : 1.)
        {
          const auto &A = q.A;
          const auto &T = q.T;
          R << T[0][0] * T[0][0], T[0][1] * T[0][1], 2 * T[0][0] * T[0][1], //
            T[1][0] * T[1][0], T[1][1] * T[1][1], 2 * T[1][0] * T[1][1],    //
            T[0][0] * T[1][0], T[0][1] * T[1][1], T[0][0] * T[1][1] + T[0][1] * T[1][0];
          // curvilinear strains (11, 22, 12) and their gradients
          Eigen::Vector3d              e, k;
          Eigen::Matrix<double, 3, 15> ge = Eigen::Matrix<double, 3, 15>::Zero(), gk = ge;
          e[0] = d[0].dot(A[0]) + (0.5 * nl) * d[0].dot(d[0]);
          e[1] = d[1].dot(A[1]) + (0.5 * nl) * d[1].dot(d[1]);
          e[2] = 0.5 * (d[0].dot(A[1]) + d[1].dot(A[0])) + (0.5 * nl) * d[0].dot(d[1]);
          ge.block<1, 3>(0, 0) = (A[0] + nl * d[0]).transpose();
          ge.block<1, 3>(1, 3) = (A[1] + nl * d[1]).transpose();
          ge.block<1, 3>(2, 0) = 0.5 * (A[1] + nl * d[1]).transpose();
          ge.block<1, 3>(2, 3) = 0.5 * (A[0] + nl * d[0]).transpose();
          // change of the unit normal as a function of u_1, u_2
          using HD6 = HyperDual<6>;
          Vec3<HD6> d1, d2;
          for (int c = 0; c < 3; ++c)
            {
              d1[c] = HD6::variable(c, d[0][c]);
              d2[c] = HD6::variable(3 + c, d[1][c]);
            }
          const Vec3<HD6> da3 =
            linear ? linear_normal_change(A[0], A[1], d1, d2) : normal_change(A[0], A[1], d1, d2);
          Eigen::Vector3d da3_v, a3;
          for (int c = 0; c < 3; ++c)
            {
              da3_v[c] = da3[c].v;
              J.row(c) = da3[c].g.transpose();
              Ha3[c]   = da3[c].h;
            }
          a3 = q.A3 + nl * da3_v;
          for (int b = 0; b < 3; ++b)
            {
              // K_b = -(u_b.a3 + A_b.(a3 - A3)), b = 11, 22, 12
              k[b]                           = -(d[2 + b].dot(a3) + A[2 + b].dot(da3_v));
              c_ab[b]                        = nl * d[2 + b] + A[2 + b];
              gk.block<1, 3>(b, 3 * (2 + b)) = -a3.transpose();
              gk.block<1, 6>(b, 0)           = -(c_ab[b].transpose() * J);
            }
          const Eigen::Vector3d se = R * e, sk = R * k;
          for (int i = 0; i < 3; ++i)
            {
              value[i]     = se[i];
              value[3 + i] = sk[i];
            }
          S.topRows<3>()    = R * ge;
          S.bottomRows<3>() = R * gk;
        }

        /// sum_i w_i d2 s_i / dx2
        Eigen::Matrix<double, 15, 15>
        weighted_hessian(const Eigen::Matrix<double, 6, 1> &w) const
        {
          const Eigen::Vector3d wm = R.transpose() * w.head<3>(), wk = R.transpose() * w.tail<3>();
          Eigen::Matrix<double, 15, 15> G = Eigen::Matrix<double, 15, 15>::Zero();
          const Eigen::Matrix3d         I = Eigen::Matrix3d::Identity();
          G.block<3, 3>(0, 0) += (nl * wm[0]) * I;
          G.block<3, 3>(3, 3) += (nl * wm[1]) * I;
          G.block<3, 3>(0, 3) += (0.5 * nl * wm[2]) * I;
          G.block<3, 3>(3, 0) += (0.5 * nl * wm[2]) * I;
          Eigen::Matrix<double, 6, 6> G11 = Eigen::Matrix<double, 6, 6>::Zero();
          for (int b = 0; b < 3; ++b)
            {
              const Eigen::Matrix<double, 3, 6> X = (-nl * wk[b]) * J;
              G.block<3, 6>(3 * (2 + b), 0) += X;
              G.block<6, 3>(0, 3 * (2 + b)) += X.transpose();
              for (int c = 0; c < 3; ++c)
                G11 -= (wk[b] * c_ab[b][c]) * Ha3[c];
            }
          G.block<6, 6>(0, 0) += G11;
          return G;
        }

        std::array<double, 6>        value;
        Eigen::Matrix<double, 6, 15> S; ///< ds_i / dx

      private:
        double                                     nl;
        Eigen::Matrix3d                            R; ///< curvilinear (11, 22, 12) -> Cartesian
        Eigen::Matrix<double, 3, 6>                J; ///< d a3 / d(u_1, u_2)
        std::array<Eigen::Matrix<double, 6, 6>, 3> Ha3;
        std::array<Eigen::Vector3d, 3>             c_ab; ///< nl u_ab + A_ab
      };

      /// u_1, u_2, u_11, u_22, u_12 at a quadrature point
      template <typename QP>
      void
      displacement_derivatives(const QP               &q,
                               const std::vector<int> &vertices,
                               const Eigen::VectorXd  &u,
                               Vec3<double>            d[5])
      {
        for (int j = 0; j < 5; ++j)
          d[j] = {{0, 0, 0}};
        for (unsigned int i = 0; i < vertices.size(); ++i)
          for (int j = 0; j < 5; ++j)
            for (int c = 0; c < 3; ++c)
              d[j][c] += q.shape[i][j + 1] * u[3 * vertices[i] + c];
      }

      Eigen::Vector3d
      unit_normal(const Eigen::Vector3d &a1, const Eigen::Vector3d &a2)
      {
        return a1.cross(a2).normalized();
      }
    } // namespace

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
      for (const auto &x : settings.point_supports)
        {
          PointSupport ps;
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

      // extrapolated ghosts: those made for at least one unsupported boundary edge and not
      // prescribed; their stencils are resolved down to vertices that are not extrapolated
      if (!settings.extrapolate_free_ghosts || mesh.ghost_stencil.size() != mesh.n_vertices())
        return;
      std::set<int> supported;
      for (const auto &sup : settings.supports)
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

    void
    ShellModel::add_block_matrix(const std::vector<int> &vertices,
                                 const std::vector<int> &block_offset,
                                 const Eigen::MatrixXd  &k,
                                 double                 *values) const
    {
      const unsigned int n     = vertices.size();
      const int         *outer = pattern.outerIndexPtr();
      for (unsigned int J = 0; J < n; ++J)
        for (int d = 0; d < 3; ++d)
          {
            const int col = 3 * vertices[J] + d;
            for (unsigned int I = 0; I < n; ++I)
              {
                double *x = values + outer[col] + block_offset[I * n + J];
                for (int c = 0; c < 3; ++c)
                  x[c] += k(3 * I + c, 3 * J + d);
              }
          }
    }

    void
    ShellModel::assemble(const Eigen::VectorXd       &u,
                         const double                 lambda,
                         Eigen::VectorXd             &R,
                         Eigen::SparseMatrix<double> *K,
                         Eigen::VectorXd             *R_lambda,
                         double                      *force_scale) const
    {
      R.setZero(n_dofs());
      Eigen::VectorXd internal, loads; // only for force_scale
      if (force_scale)
        {
          internal.setZero(n_dofs());
          loads.setZero(n_dofs());
        }
      if (R_lambda)
        R_lambda->setZero(n_dofs());
      if (K)
        *K = pattern; // values zero
      double *const values = K ? K->valuePtr() : nullptr;
      const double  h      = settings.thickness;

      // elements: a fixed number of lanes, each a contiguous range of elements summed into
      // its own vectors and matrix values, merged in lane order; threads take whole lanes.
      // The sums are then the same for any number of threads (with one partial sum per
      // thread, a run on 1 and on 2 threads differed in the last digit, which a chaotic
      // collapse such as the hemisphere's folding amplifies).
      const bool  want_lambda = R_lambda != nullptr;
      std::string failure;
      const int   n_lanes = std::min<std::size_t>(4, std::max<std::size_t>(1, elements.size()));
      struct Lane
      {
        Eigen::VectorXd     R, Rl, internal, loads;
        std::vector<double> values;
      };
      std::vector<Lane> lanes(n_lanes);
#pragma omp parallel for schedule(dynamic, 1)
      for (int l = 0; l < n_lanes; ++l)
        {
          Lane &lane = lanes[l];
          lane.R.setZero(n_dofs());
          if (want_lambda)
            lane.Rl.setZero(n_dofs());
          if (force_scale)
            {
              lane.internal.setZero(n_dofs());
              lane.loads.setZero(n_dofs());
            }
          lane.values.assign(K ? pattern.nonZeros() : 0, 0.);
          Eigen::VectorXd &R_t = lane.R, &Rl_t = lane.Rl, &internal_t = lane.internal,
                          &loads_t      = lane.loads;
          std::vector<double> &values_t = lane.values;
          const std::size_t    first    = elements.size() * l / n_lanes;
          const std::size_t    last     = elements.size() * (l + 1) / n_lanes;
          for (std::size_t k = first; k < last; ++k)
            {
              try
                {
                  const auto        &e  = elements[k];
                  const unsigned int n  = e.vertices.size();
                  Eigen::VectorXd    re = Eigen::VectorXd::Zero(3 * n);
                  Eigen::MatrixXd    ke;
                  if (K)
                    ke.setZero(3 * n, 3 * n);
                  for (const auto &q : e.qp)
                    {
                      // displacement derivatives d_j; current surface derivatives a_j = A_j + d_j
                      Eigen::Vector3d d[5], a[5];
                      for (auto &x : d)
                        x.setZero();
                      for (unsigned int i = 0; i < n; ++i)
                        {
                          const auto ui = u.segment<3>(3 * e.vertices[i]);
                          for (int j = 0; j < 5; ++j)
                            d[j] += q.shape[i][j + 1] * ui;
                        }
                      for (int j = 0; j < 5; ++j)
                        a[j] = q.A[j] + d[j];
                      // strains and their derivatives in the 15 surface derivatives
                      const StrainJet                 jet(d, q, settings.linear_kinematics);
                      std::array<Material::Number, 6> m;
                      for (int i = 0; i < 6; ++i)
                        m[i] = Material::Number::variable(i, jet.value[i]);
                      const Material::Number W = material->energy(m, h) * q.modulus;
                      // chain rule: dW/da = S^T g, d2W/da2 = S^T H S + sum_i g_i d2s_i/da2
                      const Eigen::Matrix<double, 6, 15> &S    = jet.S;
                      const Eigen::Matrix<double, 15, 1>  grad = S.transpose() * W.g;
                      for (unsigned int i = 0; i < n; ++i)
                        for (int j = 0; j < 5; ++j)
                          {
                            re.segment<3>(3 * i) +=
                              (q.jxw * q.shape[i][j + 1]) * grad.segment<3>(3 * j);
                            if (force_scale)
                              internal_t.segment<3>(3 * e.vertices[i]) +=
                                (q.jxw * q.shape[i][j + 1]) * grad.segment<3>(3 * j);
                          }

                      // follower pressure p a3 da = p (a1 x a2) dxi
                      const Eigen::Vector3d n12 = a[0].cross(a[1]);
                      if (settings.pressure != 0.)
                        for (unsigned int i = 0; i < n; ++i)
                          {
                            const Eigen::Vector3d f =
                              (q.weight * settings.pressure * q.shape[i][0]) * n12;
                            re.segment<3>(3 * i) -= lambda * f;
                            if (force_scale)
                              loads_t.segment<3>(3 * e.vertices[i]) += lambda * f;
                            if (want_lambda)
                              Rl_t.segment<3>(3 * e.vertices[i]) -= f;
                          }
                      if (settings.body_force.squaredNorm() > 0.)
                        for (unsigned int i = 0; i < n; ++i)
                          {
                            const Eigen::Vector3d f =
                              (q.jxw * h * q.shape[i][0]) * settings.body_force;
                            re.segment<3>(3 * i) -= lambda * f;
                            if (force_scale)
                              loads_t.segment<3>(3 * e.vertices[i]) += lambda * f;
                            if (want_lambda)
                              Rl_t.segment<3>(3 * e.vertices[i]) -= f;
                          }

                      if (settings.surface_load)
                        for (unsigned int i = 0; i < n; ++i)
                          {
                            const Eigen::Vector3d f = (q.jxw * q.shape[i][0]) * q.load;
                            re.segment<3>(3 * i) -= lambda * f;
                            if (force_scale)
                              loads_t.segment<3>(3 * e.vertices[i]) += lambda * f;
                            if (want_lambda)
                              Rl_t.segment<3>(3 * e.vertices[i]) -= f;
                          }

                      if (!K)
                        continue;
                      Eigen::Matrix<double, 15, 15> H =
                        S.transpose() * W.h * S + jet.weighted_hessian(W.g);
                      H *= q.jxw;
                      // M_J = sum_t D_Jt H(:, 3t..3t+2)
                      std::vector<Eigen::Matrix<double, 15, 3>> M(n);
                      for (unsigned int J = 0; J < n; ++J)
                        {
                          M[J].setZero();
                          for (int t = 0; t < 5; ++t)
                            M[J] += q.shape[J][t + 1] * H.block<15, 3>(0, 3 * t);
                        }
                      for (unsigned int I = 0; I < n; ++I)
                        for (unsigned int J = 0; J < n; ++J)
                          {
                            Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
                            for (int t = 0; t < 5; ++t)
                              k += q.shape[I][t + 1] * M[J].block<3, 3>(3 * t, 0);
                            ke.block<3, 3>(3 * I, 3 * J) += k;
                          }
                      if (settings.pressure != 0.)
                        {
                          // d(a1 x a2) = da1 x a2 + a1 x da2; [v]_x w = v x w
                          auto skew = [](const Eigen::Vector3d &v) {
                            Eigen::Matrix3d m;
                            m << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
                            return m;
                          };
                          const Eigen::Matrix3d S1 = -skew(a[1]); // da1 x a2 = -[a2]_x da1
                          const Eigen::Matrix3d S2 = skew(a[0]);  // a1 x da2 = [a1]_x da2
                          const double          c  = lambda * q.weight * settings.pressure;
                          for (unsigned int I = 0; I < n; ++I)
                            for (unsigned int J = 0; J < n; ++J)
                              ke.block<3, 3>(3 * I, 3 * J) -=
                                (c * q.shape[I][0]) * (q.shape[J][1] * S1 + q.shape[J][2] * S2);
                        }
                    }
                  for (unsigned int i = 0; i < n; ++i)
                    R_t.segment<3>(3 * e.vertices[i]) += re.segment<3>(3 * i);
                  if (K)
                    add_block_matrix(e.vertices, e.block_offset, ke, values_t.data());
                }
              catch (const std::exception &e)
                {
                  // an exception must not leave the parallel region: keep the first, throw later
#pragma omp critical(valvefsi_shell_assembly_failure)
                  if (failure.empty())
                    failure = e.what();
                }
            }
        }
      // merge in lane order: the sums depend neither on timing nor on the thread count
      for (const auto &lane : lanes)
        {
          R += lane.R;
          if (want_lambda)
            *R_lambda += lane.Rl;
          if (force_scale)
            {
              internal += lane.internal;
              loads += lane.loads;
            }
          for (std::size_t i = 0; i < lane.values.size(); ++i)
            values[i] += lane.values[i];
        }

      if (!failure.empty())
        throw SolverError(failure);

      // boundary edges: penalty supports and edge loads, energies of x, a1, a2 at edge points
      for (const auto &p : edge_points)
        {
          const unsigned int n = p.vertices.size();
          // displacement U and tangent increments d1, d2 are the variables: no cancellation
          // between reference and current quantities
          Eigen::Vector3d x = Eigen::Vector3d::Zero(), d1 = x, d2 = x;
          for (unsigned int i = 0; i < n; ++i)
            {
              const auto ui = u.segment<3>(3 * p.vertices[i]);
              x += p.shape[i][0] * ui;
              d1 += p.shape[i][1] * ui;
              d2 += p.shape[i][2] * ui;
            }
          Vec3<HD9> X, D1, D2;
          for (int c = 0; c < 3; ++c)
            {
              X[c]  = HD9::variable(c, x[c]);
              D1[c] = HD9::variable(3 + c, d1[c]);
              D2[c] = HD9::variable(6 + c, d2[c]);
            }
          const Vec3<HD9> da3 = settings.linear_kinematics
                                  ? linear_normal_change(p.A1, p.A2, D1, D2)
                                  : normal_change(p.A1, p.A2, D1, D2);
          Vec3<HD9>       a3;
          for (int c = 0; c < 3; ++c)
            a3[c] = p.A3[c] + da3[c];

          HD9                         energy(0.);
          Eigen::Matrix<double, 9, 1> energy_lambda = Eigen::Matrix<double, 9, 1>::Zero();
          if (p.support >= 0)
            {
              // penalty beta/2 g^2 for every constraint gap g
              std::vector<HD9> g;
              double           beta;
              support_gaps(p, X, da3, g, beta);
              for (unsigned int k = 0; k < g.size(); ++k)
                energy += (0.5 * beta) * g[k] * g[k];
            }
          if (p.load >= 0)
            {
              const auto &load = settings.edge_loads[p.load];
              for (int c = 0; c < 3; ++c)
                {
                  energy += (-lambda * load.force_per_length[c]) * X[c];
                  energy_lambda[c] += -load.force_per_length[c];
                }
              if (load.moment_per_length != 0.)
                {
                  // rotation of the normal about the reference edge tangent, unwrapped from the
                  // last accepted state so that it can exceed pi
                  const Vec3<HD9> ref = {{p.a3_accepted[0], p.a3_accepted[1], p.a3_accepted[2]}};
                  Vec3<HD9>       rc  = cross(ref, a3);
                  const HD9       sn  = dot(rc, p.tangent);
                  const HD9       cs  = dot(ref, a3);
                  const HD9 theta = settings.linear_kinematics ? dot(cross(p.A3, da3), p.tangent)
                                                               : p.theta_accepted + atan2(sn, cs);
                  energy += (-lambda * load.moment_per_length) * theta;
                  energy_lambda += -load.moment_per_length * theta.g;
                }
            }
          energy *= p.weight;
          energy_lambda *= p.weight;
          if (force_scale && p.load >= 0)
            for (unsigned int i = 0; i < n; ++i)
              for (int j = 0; j < 3; ++j)
                loads.segment<3>(3 * p.vertices[i]) -=
                  lambda * p.shape[i][j] * energy_lambda.segment<3>(3 * j);
          for (unsigned int i = 0; i < n; ++i)
            {
              const int v = p.vertices[i];
              for (int j = 0; j < 3; ++j)
                {
                  R.segment<3>(3 * v) += p.shape[i][j] * energy.g.segment<3>(3 * j);
                  if (R_lambda)
                    R_lambda->segment<3>(3 * v) += p.shape[i][j] * energy_lambda.segment<3>(3 * j);
                }
            }
          if (K)
            {
              Eigen::MatrixXd kp(3 * n, 3 * n);
              for (unsigned int I = 0; I < n; ++I)
                for (unsigned int J = 0; J < n; ++J)
                  {
                    Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
                    for (int s = 0; s < 3; ++s)
                      for (int t = 0; t < 3; ++t)
                        k += (p.shape[I][s] * p.shape[J][t]) * energy.h.block<3, 3>(3 * s, 3 * t);
                    kp.block<3, 3>(3 * I, 3 * J) = k;
                  }
              add_block_matrix(p.vertices, p.block_offset, kp, values);
            }
        }

      for (const auto &[v, f] : point_forces)
        for (const auto &[w, weight] : limit_stencil[v])
          {
            R.segment<3>(3 * w) -= lambda * weight * f;
            if (force_scale)
              loads.segment<3>(3 * w) += lambda * weight * f;
            if (R_lambda)
              R_lambda->segment<3>(3 * w) -= weight * f;
          }

      // point supports: energy beta/2 |x|^2 of the limit point displacement x = sum w_k u_k
      const double beta_point = settings.penalty_factor * material->reference_modulus() * h;
      for (const auto &p : point_supports)
        {
          const unsigned int n = p.vertices.size();
          Eigen::Vector3d    x = Eigen::Vector3d::Zero();
          for (unsigned int i = 0; i < n; ++i)
            x += p.weights[i] * u.segment<3>(3 * p.vertices[i]);
          for (unsigned int i = 0; i < n; ++i)
            R.segment<3>(3 * p.vertices[i]) += (beta_point * p.weights[i]) * x;
          if (K)
            {
              Eigen::MatrixXd kp = Eigen::MatrixXd::Zero(3 * n, 3 * n);
              for (unsigned int I = 0; I < n; ++I)
                for (unsigned int J = 0; J < n; ++J)
                  kp.block<3, 3>(3 * I, 3 * J)
                    .diagonal()
                    .setConstant(beta_point * p.weights[I] * p.weights[J]);
              add_block_matrix(p.vertices, p.block_offset, kp, values);
            }
        }

      if (force_scale)
        *force_scale = std::max(internal.norm(), loads.norm());
    }

    template <typename Number>
    void
    ShellModel::support_gaps(const EdgePoint     &p,
                             const Vec3<Number>  &U,
                             const Vec3<Number>  &da3,
                             std::vector<Number> &g,
                             double              &beta) const
    {
      const auto  &sup     = settings.supports[p.support];
      const double modulus = material->reference_modulus(), h = settings.thickness;
      g.clear();
      if (p.terms == 1) // displacement
        {
          beta = settings.penalty_factor * modulus * h / p.length_scale;
          if (sup.kind == ShellSettings::Support::symmetry)
            g.push_back(dot(U, sup.plane_normal));
          else
            for (int c = 0; c < 3; ++c)
              if (sup.components[c])
                g.push_back(U[c]);
        }
      else // rotation
        {
          beta = settings.penalty_factor * modulus * h * h * h / (12. * p.length_scale);
          if (sup.kind == ShellSettings::Support::symmetry)
            g.push_back(dot(da3, sup.plane_normal));
          else
            // rotation about the edge tangent only ((a3 - A3) along the in-plane edge normal);
            // the twist about that normal follows from the displacement trace, constraining it
            // twice locks
            g.push_back(dot(da3, Eigen::Vector3d(p.A3.cross(p.tangent))));
        }
    }

    void
    ShellModel::accept_state(const Eigen::VectorXd &u)
    {
      for (auto &p : edge_points)
        {
          if (p.load < 0 || settings.edge_loads[p.load].moment_per_length == 0.)
            continue;
          Eigen::Vector3d a1 = Eigen::Vector3d::Zero(), a2 = a1;
          for (unsigned int i = 0; i < p.vertices.size(); ++i)
            {
              const Eigen::Vector3d x =
                mesh.vertices[p.vertices[i]] + u.segment<3>(3 * p.vertices[i]);
              a1 += p.shape[i][1] * x;
              a2 += p.shape[i][2] * x;
            }
          const Eigen::Vector3d a3 = unit_normal(a1, a2);
          p.theta_accepted +=
            std::atan2(p.a3_accepted.cross(a3).dot(p.tangent), p.a3_accepted.dot(a3));
          p.a3_accepted = a3;
        }
    }

    namespace
    {
      template <typename Element, typename Material>
      double
      element_strain_energy(const Element         &e,
                            const Eigen::VectorXd &u,
                            const Material        &material,
                            const double           thickness,
                            const bool             linear)
      {
        double total = 0.;
        for (const auto &q : e.qp)
          {
            Vec3<double> d[5];
            displacement_derivatives(q, e.vertices, u, d);
            const auto                               s = cartesian_strains(d, q, linear);
            std::array<typename Material::Number, 6> m;
            for (int i = 0; i < 6; ++i)
              m[i] = typename Material::Number(s[i]);
            total += q.jxw * q.modulus * material.energy(m, thickness).v;
          }
        return total;
      }
    } // namespace

    double
    ShellModel::strain_energy(const Eigen::VectorXd &u) const
    {
      double total = 0.;
      for (const auto &e : elements)
        total +=
          element_strain_energy(e, u, *material, settings.thickness, settings.linear_kinematics);
      return total;
    }

    double
    ShellModel::strain_energy_near(const Eigen::VectorXd &u, const std::vector<int> &vertices) const
    {
      std::vector<int> patch;
      for (const int v : vertices)
        patch.insert(patch.end(), elements_of_vertex[v].begin(), elements_of_vertex[v].end());
      std::sort(patch.begin(), patch.end());
      patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
      double total = 0.;
      for (const int k : patch)
        total += element_strain_energy(elements[k],
                                       u,
                                       *material,
                                       settings.thickness,
                                       settings.linear_kinematics);
      return total;
    }

    Eigen::VectorXd
    ShellModel::l2_projection(
      const std::function<Eigen::Vector3d(const Eigen::Vector3d &)> &f) const
    {
      const unsigned int                  n = mesh.n_vertices();
      std::vector<Eigen::Triplet<double>> triplets;
      Eigen::MatrixXd                     rhs = Eigen::MatrixXd::Zero(n, 3);
      for (const auto &e : elements)
        for (const auto &q : e.qp)
          {
            const Eigen::Vector3d fx = f(q.X);
            for (unsigned int i = 0; i < e.vertices.size(); ++i)
              {
                rhs.row(e.vertices[i]) += (q.jxw * q.shape[i][0]) * fx.transpose();
                for (unsigned int j = 0; j < e.vertices.size(); ++j)
                  triplets.emplace_back(e.vertices[i],
                                        e.vertices[j],
                                        q.jxw * q.shape[i][0] * q.shape[j][0]);
              }
          }
      Eigen::SparseMatrix<double> M(n, n);
      M.setFromTriplets(triplets.begin(), triplets.end());
      SparseDirectSolver solver;
      solver.factorize(M, true, "shell: the L2 projection of the initial displacement is singular");
      Eigen::VectorXd u(3 * n);
      for (int c = 0; c < 3; ++c)
        {
          const Eigen::VectorXd x = solver.solve(rhs.col(c));
          for (unsigned int v = 0; v < n; ++v)
            u[3 * v + c] = x[v];
        }
      return u;
    }

    std::vector<double>
    ShellModel::element_areas() const
    {
      std::vector<double> areas;
      for (const auto &e : elements)
        {
          double a = 0.;
          for (const auto &q : e.qp)
            a += q.jxw;
          areas.push_back(a);
        }
      return areas;
    }

    Eigen::VectorXd
    ShellModel::lumped_vertex_areas() const
    {
      Eigen::VectorXd area = Eigen::VectorXd::Zero(mesh.n_vertices());
      for (const auto &e : elements)
        {
          double a = 0.;
          for (const auto &q : e.qp)
            a += q.jxw;
          for (int k = 0; k < 3; ++k)
            area[mesh.triangles[e.triangle][k]] += a / 3.;
        }
      return area;
    }

    double
    ShellModel::reference_area() const
    {
      double area = 0.;
      for (const auto &e : elements)
        for (const auto &q : e.qp)
          area += q.jxw;
      return area;
    }

    Eigen::Vector3d
    ShellModel::limit_point(const int v, const Eigen::VectorXd &u) const
    {
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (const auto &[w, weight] : limit_stencil[v])
        x += weight * (mesh.vertices[w] +
                       (u.size() ? Eigen::Vector3d(u.segment<3>(3 * w)) : Eigen::Vector3d::Zero()));
      return x;
    }

    int
    ShellModel::nearest_vertex(const Eigen::Vector3d &x) const
    {
      int    best = -1;
      double d    = std::numeric_limits<double>::max();
      for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
        {
          if (!mesh.ghost_vertex.empty() && mesh.ghost_vertex[v])
            continue;
          const double dv = (limit_point(v, Eigen::VectorXd()) - x).norm();
          if (dv < d)
            d = dv, best = v;
        }
      return best;
    }

    std::vector<ShellModel::ElementState>
    ShellModel::element_states(const Eigen::VectorXd &u) const
    {
      std::vector<ElementState> states;
      for (const auto &e : elements)
        {
          const QuadraturePoint &q = e.centroid;
          Vec3<double>           d[5];
          displacement_derivatives(q, e.vertices, u, d);
          const auto                      s = cartesian_strains(d, q, settings.linear_kinematics);
          std::array<Material::Number, 6> m;
          for (int i = 0; i < 6; ++i)
            m[i] = Material::Number::variable(i, s[i]);
          const Material::Number W = material->energy(m, settings.thickness) * q.modulus;
          ElementState           st;
          for (int i = 0; i < 3; ++i)
            {
              st.membrane_strain[i] = s[i];
              st.bending_strain[i]  = s[3 + i];
              st.membrane_force[i]  = W.g[i];
              st.bending_moment[i]  = W.g[3 + i];
            }
          const double mean        = 0.5 * (s[0] + s[1]);
          const double rad         = std::sqrt(0.25 * (s[0] - s[1]) * (s[0] - s[1]) + s[2] * s[2]);
          st.major_strain          = mean + rad;
          st.minor_strain          = mean - rad;
          const Eigen::Vector3d a1 = q.A[0] + Eigen::Vector3d(d[0][0], d[0][1], d[0][2]);
          const Eigen::Vector3d a2 = q.A[1] + Eigen::Vector3d(d[1][0], d[1][1], d[1][2]);
          st.normal                = unit_normal(a1, a2);
          states.push_back(st);
        }
      return states;
    }
  } // namespace shell
} // namespace valvefsi
