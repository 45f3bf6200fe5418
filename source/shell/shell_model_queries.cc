// ShellModel: energies, L2 projection, areas, limit points and element states of a
// displacement (monitors and output).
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
            const auto                s = cartesian_strains(d, q, linear);
            typename Material::Values W;
            material.evaluate(s, thickness, W);
            total += q.jxw * q.modulus * W.value;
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
