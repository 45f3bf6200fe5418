#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/loop_basis.h>

#include <cmath>
#include <map>
#include <sstream>

namespace valvefsi
{
  namespace shell
  {
    namespace
    {
      /**
       * A small piece of a control net whose vertices are linear combinations (rows of W) of
       * the original control vertices of one element patch. Vertices computed from an incomplete
       * subdivision stencil are marked invalid; they never enter a patch that is evaluated.
       */
      struct LocalMesh
      {
        Eigen::MatrixXd                 W;
        std::vector<Eigen::Vector2d>    param; // lattice position; only used to fit the basis
        std::vector<bool>               valid;
        std::vector<std::array<int, 3>> tri;

        unsigned int
        n_vertices() const
        {
          return W.rows();
        }
      };

      double
      loop_beta(const unsigned int n)
      {
        const double c = 3. / 8. + 0.25 * std::cos(2. * M_PI / n);
        return (5. / 8. - c * c) / n;
      }

      // For every vertex: its incident triangles.
      std::vector<std::vector<int>>
      incidence(const LocalMesh &m)
      {
        std::vector<std::vector<int>> v2t(m.n_vertices());
        for (unsigned int t = 0; t < m.tri.size(); ++t)
          for (const int v : m.tri[t])
            v2t[v].push_back(t);
        return v2t;
      }

      /**
       * Counter-clockwise one-ring of v starting at neighbour @p start (or anywhere if -1).
       * Returns false if the fan is open.
       */
      bool
      ordered_ring(const std::vector<std::array<int, 3>> &tri,
                   const std::vector<int>                &incident,
                   const int                              v,
                   const int                              start,
                   std::vector<int>                      &ring)
      {
        ring.clear();
        if (incident.empty())
          return false;
        auto next_after = [&](const int a) -> int {
          for (const int t : incident)
            for (int k = 0; k < 3; ++k)
              if (tri[t][k] == v && tri[t][(k + 1) % 3] == a)
                return tri[t][(k + 2) % 3];
          return -1;
        };
        int first = start;
        if (first < 0)
          for (int k = 0; k < 3; ++k)
            if (tri[incident[0]][k] == v)
              first = tri[incident[0]][(k + 1) % 3];
        int a = first;
        do
          {
            ring.push_back(a);
            a = next_after(a);
            if (a < 0 || ring.size() > incident.size())
              return false;
        } while (a != first);
        return ring.size() == incident.size();
      }

      // One step of Loop subdivision. child[t] receives the 4 children of triangle t in the order
      // (p0,m01,m02), (m01,p1,m12), (m02,m12,p2), (m12,m02,m01).
      LocalMesh
      subdivide(const LocalMesh &m, std::vector<std::array<int, 4>> &child)
      {
        const unsigned int                 nv  = m.n_vertices();
        const auto                         v2t = incidence(m);
        std::map<std::pair<int, int>, int> edge_vertex;
        std::vector<std::pair<int, int>>   edges;
        for (const auto &t : m.tri)
          for (int k = 0; k < 3; ++k)
            {
              const int a = std::min(t[k], t[(k + 1) % 3]), b = std::max(t[k], t[(k + 1) % 3]);
              if (edge_vertex.emplace(std::make_pair(a, b), nv + edges.size()).second)
                edges.emplace_back(a, b);
            }

        LocalMesh r;
        r.W.setZero(nv + edges.size(), m.W.cols());
        r.valid.assign(nv + edges.size(), true);
        const bool with_param = !m.param.empty();
        if (with_param)
          r.param.resize(nv + edges.size());

        std::vector<int> ring;
        for (unsigned int v = 0; v < nv; ++v)
          {
            if (with_param)
              r.param[v] = m.param[v];
            if (!m.valid[v] || !ordered_ring(m.tri, v2t[v], v, -1, ring))
              {
                r.W.row(v) = m.W.row(v);
                r.valid[v] = false;
                continue;
              }
            const double beta = loop_beta(ring.size());
            r.W.row(v)        = (1. - ring.size() * beta) * m.W.row(v);
            for (const int u : ring)
              {
                r.W.row(v) += beta * m.W.row(u);
                r.valid[v] = r.valid[v] && m.valid[u];
              }
          }
        for (unsigned int e = 0; e < edges.size(); ++e)
          {
            const int a = edges[e].first, b = edges[e].second, ev = nv + e;
            if (with_param)
              r.param[ev] = 0.5 * (m.param[a] + m.param[b]);
            // the two vertices opposite the edge
            std::vector<int> opposite;
            for (const int t : v2t[a])
              for (int k = 0; k < 3; ++k)
                {
                  const int p = m.tri[t][k], q = m.tri[t][(k + 1) % 3];
                  if ((p == a && q == b) || (p == b && q == a))
                    opposite.push_back(m.tri[t][(k + 2) % 3]);
                }
            if (opposite.size() != 2)
              {
                r.W.row(ev) = 0.5 * (m.W.row(a) + m.W.row(b));
                r.valid[ev] = false;
                continue;
              }
            r.W.row(ev) = 0.375 * (m.W.row(a) + m.W.row(b)) +
                          0.125 * (m.W.row(opposite[0]) + m.W.row(opposite[1]));
            r.valid[ev] = m.valid[a] && m.valid[b] && m.valid[opposite[0]] && m.valid[opposite[1]];
          }
        child.resize(m.tri.size());
        for (unsigned int t = 0; t < m.tri.size(); ++t)
          {
            const auto &p   = m.tri[t];
            auto        mid = [&](const int i, const int j) {
              return edge_vertex.at({std::min(p[i], p[j]), std::max(p[i], p[j])});
            };
            const int m01 = mid(0, 1), m12 = mid(1, 2), m02 = mid(0, 2);
            const std::array<std::array<int, 3>, 4> c = {
              {{{p[0], m01, m02}}, {{m01, p[1], m12}}, {{m02, m12, p[2]}}, {{m12, m02, m01}}}};
            for (int k = 0; k < 4; ++k)
              {
                child[t][k] = r.tri.size();
                r.tri.push_back(c[k]);
              }
          }
        return r;
      }

      // Keep only the triangles that share a vertex with triangle t (its subdivision patch),
      // renumbering vertices; t becomes triangle 0.
      LocalMesh
      extract_patch(const LocalMesh &m, const int t)
      {
        std::vector<int> keep = {t};
        for (unsigned int s = 0; s < m.tri.size(); ++s)
          if (static_cast<int>(s) != t)
            for (const int v : m.tri[s])
              if (v == m.tri[t][0] || v == m.tri[t][1] || v == m.tri[t][2])
                {
                  keep.push_back(s);
                  break;
                }
        std::map<int, int> renumber;
        LocalMesh          r;
        for (const int s : keep)
          {
            std::array<int, 3> local;
            for (int k = 0; k < 3; ++k)
              {
                auto it  = renumber.emplace(m.tri[s][k], renumber.size()).first;
                local[k] = it->second;
              }
            r.tri.push_back(local);
          }
        r.W.resize(renumber.size(), m.W.cols());
        r.valid.resize(renumber.size());
        for (const auto &[old_index, new_index] : renumber)
          {
            r.W.row(new_index) = m.W.row(old_index);
            r.valid[new_index] = m.valid[old_index];
          }
        return r;
      }

      // If triangle t of m is regular, the 12 patch vertices in our numbering.
      bool
      regular_patch(const LocalMesh &m, const int t, std::array<int, 12> &patch)
      {
        const auto       v2t = incidence(m);
        const auto      &p   = m.tri[t];
        std::vector<int> r0, r1, r2;
        if (!ordered_ring(m.tri, v2t[p[0]], p[0], p[1], r0) || r0.size() != 6 ||
            !ordered_ring(m.tri, v2t[p[1]], p[1], p[2], r1) || r1.size() != 6 ||
            !ordered_ring(m.tri, v2t[p[2]], p[2], p[0], r2) || r2.size() != 6)
          return false;
        // lattice: p0=(0,0) p1=(1,0) p2=(0,1); see regular_patch_lattice()
        patch = {{p[0], p[1], p[2], r0[2], r0[3], r0[4], r0[5], r1[3], r1[4], r1[5], r2[3], r2[4]}};
        for (const int v : patch)
          if (!m.valid[v])
            return false;
        return true;
      }

      constexpr int n_monomials = 15;
      // exponents (a, b) of s1^a s2^b, total degree <= 4
      const std::array<std::array<int, 2>, n_monomials> &
      monomials()
      {
        static const std::array<std::array<int, 2>, n_monomials> e = [] {
          std::array<std::array<int, 2>, n_monomials> r{};
          int                                         k = 0;
          for (int d = 0; d <= 4; ++d)
            for (int b = 0; b <= d; ++b)
              r[k++] = {{d - b, b}};
          return r;
        }();
        return e;
      }

      /**
       * Monomial coefficients of the 12 box-spline functions over the central triangle, computed
       * once from their definition as limits of Loop subdivision: refine a lattice twice, evaluate
       * the exact limit masks at the 15 points (i/4, j/4) of the central triangle and interpolate
       * the quartic through them. No tabulated formula is involved.
       */
      const std::array<std::array<double, n_monomials>, 12> &
      box_spline_coefficients()
      {
        static const auto coefficients = [] {
          const int                          R = 5;
          LocalMesh                          m;
          std::map<std::pair<int, int>, int> index;
          for (int i = -R; i <= R; ++i)
            for (int j = -R; j <= R; ++j)
              if (std::abs(i + j) <= R)
                index[{i, j}] = index.size();
          m.W.setZero(index.size(), 12);
          m.valid.assign(index.size(), true);
          m.param.resize(index.size());
          for (const auto &[ij, k] : index)
            m.param[k] = Eigen::Vector2d(ij.first, ij.second);
          const auto &lattice = regular_patch_lattice();
          for (int k = 0; k < 12; ++k)
            m.W(index.at({lattice[k][0], lattice[k][1]}), k) = 1.;
          auto has = [&](const int i, const int j) { return index.count({i, j}) > 0; };
          for (int i = -R; i <= R; ++i)
            for (int j = -R; j <= R; ++j)
              {
                if (has(i, j) && has(i + 1, j) && has(i, j + 1))
                  m.tri.push_back({{index[{i, j}], index[{i + 1, j}], index[{i, j + 1}]}});
                if (has(i + 1, j) && has(i + 1, j + 1) && has(i, j + 1))
                  m.tri.push_back({{index[{i + 1, j}], index[{i + 1, j + 1}], index[{i, j + 1}]}});
              }
          std::vector<std::array<int, 4>> child;
          const LocalMesh                 m2      = subdivide(subdivide(m, child), child);
          const auto                      v2t     = incidence(m2);
          const auto [centre_weight, ring_weight] = loop_limit_weights(6);

          Eigen::Matrix<double, n_monomials, n_monomials> A;
          Eigen::Matrix<double, n_monomials, 12>          b;
          int                                             row = 0;
          std::vector<int>                                ring;
          for (unsigned int v = 0; v < m2.n_vertices(); ++v)
            {
              const Eigen::Vector2d s = m2.param[v];
              if (s[0] < -1e-12 || s[1] < -1e-12 || s[0] + s[1] > 1 + 1e-12)
                continue;
              const bool closed = ordered_ring(m2.tri, v2t[v], v, -1, ring);
              if (!closed || ring.size() != 6 || !m2.valid[v])
                throw std::logic_error("box spline fit: lattice too small");
              Eigen::Matrix<double, 1, 12> limit = centre_weight * m2.W.row(v);
              for (const int u : ring)
                limit += ring_weight * m2.W.row(u);
              for (int k = 0; k < n_monomials; ++k)
                A(row, k) = std::pow(s[0], monomials()[k][0]) * std::pow(s[1], monomials()[k][1]);
              b.row(row) = limit;
              ++row;
            }
          if (row != n_monomials)
            throw std::logic_error("box spline fit: wrong number of sample points");
          const Eigen::Matrix<double, n_monomials, 12>    c = A.fullPivLu().solve(b);
          std::array<std::array<double, n_monomials>, 12> result;
          for (int f = 0; f < 12; ++f)
            for (int k = 0; k < n_monomials; ++k)
              result[f][k] = std::abs(c(k, f)) < 1e-13 ? 0. : c(k, f);
          return result;
        }();
        return coefficients;
      }

      void
      evaluate_recursively(const LocalMesh &m,
                           const int        t,
                           Eigen::Vector2d  s,
                           Eigen::Matrix2d  J, // ds/dxi of the original element
                           const int        depth,
                           Eigen::VectorXd &N,
                           Eigen::MatrixXd &dN,
                           Eigen::MatrixXd &d2N)
      {
        std::array<int, 12> patch;
        if (regular_patch(m, t, patch))
          {
            double          b[12];
            Eigen::Vector2d db[12];
            Eigen::Vector3d d2b[12];
            box_spline_basis(s, b, db, d2b);
            const int n = m.W.cols();
            N.setZero(n);
            dN.setZero(2, n);
            d2N.setZero(3, n);
            for (int k = 0; k < 12; ++k)
              {
                const Eigen::Vector2d g = J.transpose() * db[k];
                Eigen::Matrix2d       H;
                H << d2b[k][0], d2b[k][2], d2b[k][2], d2b[k][1];
                const Eigen::Matrix2d Hx = J.transpose() * H * J;
                const auto            w  = m.W.row(patch[k]);
                N += b[k] * w.transpose();
                dN.row(0) += g[0] * w;
                dN.row(1) += g[1] * w;
                d2N.row(0) += Hx(0, 0) * w;
                d2N.row(1) += Hx(1, 1) * w;
                d2N.row(2) += Hx(0, 1) * w;
              }
            return;
          }
        if (depth > 40)
          throw SolverError("Loop basis: evaluation point too close to an extraordinary vertex");
        std::vector<std::array<int, 4>> child;
        const LocalMesh                 fine = subdivide(m, child);
        int                             c;
        Eigen::Matrix2d                 A;
        Eigen::Vector2d                 shift;
        if (s[0] >= 0.5)
          c = 1, A << 2, 0, 0, 2, shift << -1, 0;
        else if (s[1] >= 0.5)
          c = 2, A << 2, 0, 0, 2, shift << 0, -1;
        else if (s[0] + s[1] <= 0.5)
          c = 0, A << 2, 0, 0, 2, shift << 0, 0;
        else
          c = 3, A << -2, 0, 0, -2, shift << 1, 1;
        const LocalMesh patch_mesh = extract_patch(fine, child[t][c]);
        evaluate_recursively(patch_mesh, 0, A * s + shift, A * J, depth + 1, N, dN, d2N);
      }
    } // namespace

    const std::array<std::array<int, 2>, 12> &
    regular_patch_lattice()
    {
      static const std::array<std::array<int, 2>, 12> lattice = {{{{0, 0}},
                                                                  {{1, 0}},
                                                                  {{0, 1}},
                                                                  {{-1, 1}},
                                                                  {{-1, 0}},
                                                                  {{0, -1}},
                                                                  {{1, -1}},
                                                                  {{2, -1}},
                                                                  {{2, 0}},
                                                                  {{1, 1}},
                                                                  {{0, 2}},
                                                                  {{-1, 2}}}};
      return lattice;
    }

    std::pair<double, double>
    loop_limit_weights(const unsigned int n)
    {
      const double gamma = 1. / (3. / (8. * loop_beta(n)) + n);
      return {1. - n * gamma, gamma};
    }

    void
    box_spline_basis(const Eigen::Vector2d &s,
                     double                 values[12],
                     Eigen::Vector2d        gradients[12],
                     Eigen::Vector3d        hessians[12])
    {
      const auto &c = box_spline_coefficients();
      const auto &e = monomials();
      double      p[5][5]; // p[a][b] = s1^a s2^b
      double      x[5] = {1, s[0], s[0] * s[0], s[0] * s[0] * s[0], 0};
      double      y[5] = {1, s[1], s[1] * s[1], s[1] * s[1] * s[1], 0};
      x[4]             = x[3] * s[0];
      y[4]             = y[3] * s[1];
      for (int a = 0; a < 5; ++a)
        for (int b = 0; b < 5; ++b)
          p[a][b] = x[a] * y[b];
      auto mono = [&](const int a, const int b) { return (a < 0 || b < 0) ? 0. : p[a][b]; };
      for (int f = 0; f < 12; ++f)
        {
          double v = 0, d1 = 0, d2 = 0, d11 = 0, d22 = 0, d12 = 0;
          for (int k = 0; k < n_monomials; ++k)
            {
              if (c[f][k] == 0.)
                continue;
              const int a = e[k][0], b = e[k][1];
              v += c[f][k] * mono(a, b);
              d1 += c[f][k] * a * mono(a - 1, b);
              d2 += c[f][k] * b * mono(a, b - 1);
              d11 += c[f][k] * a * (a - 1) * mono(a - 2, b);
              d22 += c[f][k] * b * (b - 1) * mono(a, b - 2);
              d12 += c[f][k] * a * b * mono(a - 1, b - 1);
            }
          values[f]    = v;
          gradients[f] = Eigen::Vector2d(d1, d2);
          hessians[f]  = Eigen::Vector3d(d11, d22, d12);
        }
    }

    std::vector<std::vector<int>>
    vertex_triangles(const SurfaceMesh &mesh)
    {
      std::vector<std::vector<int>> v2t(mesh.n_vertices());
      for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
        for (const int v : mesh.triangles[t])
          v2t[v].push_back(t);
      return v2t;
    }

    ShapeValues
    loop_shape_functions(const SurfaceMesh                   &mesh,
                         const std::vector<std::vector<int>> &v2t,
                         const int                            triangle,
                         const Eigen::Vector2d               &xi)
    {
      // the element patch: all triangles sharing a vertex with the element
      std::vector<int> tris = {triangle};
      for (const int v : mesh.triangles[triangle])
        for (const int t : v2t[v])
          if (std::find(tris.begin(), tris.end(), t) == tris.end())
            tris.push_back(t);
      std::map<int, int> local_of;
      std::vector<int>   global_of;
      LocalMesh          m;
      for (const int t : tris)
        {
          std::array<int, 3> local;
          for (int k = 0; k < 3; ++k)
            {
              const int g  = mesh.triangles[t][k];
              auto      it = local_of.find(g);
              if (it == local_of.end())
                {
                  it = local_of.emplace(g, global_of.size()).first;
                  global_of.push_back(g);
                }
              local[k] = it->second;
            }
          m.tri.push_back(local);
        }
      const int n = global_of.size();
      m.W         = Eigen::MatrixXd::Identity(n, n);
      m.valid.assign(n, true);
      // the three element vertices need closed rings
      {
        const auto       inc = incidence(m);
        std::vector<int> ring;
        for (int k = 0; k < 3; ++k)
          if (!ordered_ring(m.tri, inc[m.tri[0][k]], m.tri[0][k], -1, ring))
            {
              std::ostringstream msg;
              msg << "Loop basis: vertex " << mesh.triangles[triangle][k] << " of triangle "
                  << triangle
                  << " has an open one-ring (a boundary without ghost layer, or a "
                     "non-manifold vertex)";
              throw InputError(msg.str());
            }
      }
      Eigen::VectorXd N;
      Eigen::MatrixXd dN, d2N;
      evaluate_recursively(m, 0, xi, Eigen::Matrix2d::Identity(), 0, N, dN, d2N);
      ShapeValues result;
      for (int i = 0; i < n; ++i)
        {
          if (N[i] == 0. && dN.col(i).squaredNorm() == 0. && d2N.col(i).squaredNorm() == 0.)
            continue;
          result.vertices.push_back(global_of[i]);
          result.value.push_back(N[i]);
          result.gradient.emplace_back(dN(0, i), dN(1, i));
          result.hessian.emplace_back(d2N(0, i), d2N(1, i), d2N(2, i));
        }
      return result;
    }

    SurfaceMesh
    loop_subdivide(const SurfaceMesh &mesh, std::vector<std::array<int, 4>> &child)
    {
      LocalMesh m;
      m.W.resize(mesh.n_vertices(), 3);
      for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
        m.W.row(v) = mesh.vertices[v].transpose();
      m.valid.assign(mesh.n_vertices(), true);
      m.tri                = mesh.triangles;
      const LocalMesh fine = subdivide(m, child);
      SurfaceMesh     result;
      for (unsigned int v = 0; v < fine.n_vertices(); ++v)
        result.vertices.emplace_back(fine.W.row(v).transpose());
      result.triangles = fine.tri;
      return result;
    }

    std::vector<std::vector<std::pair<int, double>>>
    limit_position_stencils(const SurfaceMesh &mesh, const std::vector<std::vector<int>> &v2t)
    {
      std::vector<std::vector<std::pair<int, double>>> stencils(mesh.n_vertices());
      std::vector<int>                                 ring;
      for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
        {
          if (!ordered_ring(mesh.triangles, v2t[v], v, -1, ring))
            {
              stencils[v] = {{static_cast<int>(v), 1.}};
              continue;
            }
          const auto [centre, weight] = loop_limit_weights(ring.size());
          stencils[v].emplace_back(v, centre);
          for (const int u : ring)
            stencils[v].emplace_back(u, weight);
        }
      return stencils;
    }
  } // namespace shell
} // namespace valvefsi
