// Rigid walls (contact/rigid_walls.h): for a plane and the inside and outside of a cylinder,
// nodes given as weighted sums of control vertices (as limit points are) are checked against
// central differences of the stored penalty energy: the forces added to the residual are its
// gradient and the tangent triplets its Hessian (relative errors below 1e-6), the tangent is
// symmetric, a fixed node feels nothing, and the energy of a node behind the wall by g is
// k A g^2 / 2.
#include <valvefsi/contact/rigid_walls.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>

#include "tests.h"

using namespace valvefsi::contact;

namespace
{
  // 4 nodes, each the weighted sum of two of 6 control vertices (3 dofs each); node 3 fixed
  ContactBodies
  make_bodies(const std::vector<Eigen::Vector3d> &vertices)
  {
    ContactBodies b;
    const int     pairs[4][2] = {{0, 1}, {1, 2}, {3, 4}, {4, 5}};
    const double  w[4][2]     = {{0.75, 0.25}, {0.5, 0.5}, {0.6, 0.4}, {0.9, 0.1}};
    for (int i = 0; i < 4; ++i)
      {
        Eigen::Vector3d x = Eigen::Vector3d::Zero();
        b.stencil.emplace_back();
        for (int j = 0; j < 2; ++j)
          {
            x += w[i][j] * vertices[pairs[i][j]];
            b.stencil.back().push_back({3 * pairs[i][j], pairs[i][j], w[i][j], false});
          }
        b.reference.push_back(x);
        b.dof.push_back(3 * pairs[i][0]);
        b.vertex.push_back(pairs[i][0]);
        b.fixed.push_back(i == 3);
        b.mass.push_back(1.);
        b.area.push_back(0.5 + 0.25 * i);
        b.weight_norm.push_back(w[i][0] * w[i][0] + w[i][1] * w[i][1]);
      }
    b.surfaces.x = b.reference;
    return b;
  }

  double
  energy(RigidWalls &walls, const Eigen::VectorXd &u)
  {
    walls.set_displacement(u);
    return walls.stored_energy();
  }

  void
  check(const std::string &name, const WallSettings &s, const Eigen::VectorXd &u)
  {
    std::vector<Eigen::Vector3d>        X(6, Eigen::Vector3d::Zero());
    RigidWalls                          walls(s, make_bodies(X), nullptr);
    const int                           n = u.size();
    Eigen::VectorXd                     R = Eigen::VectorXd::Zero(n);
    std::vector<Eigen::Triplet<double>> t;
    walls.add_forces(u, R, &t);
    Eigen::SparseMatrix<double> K(n, n);
    K.setFromTriplets(t.begin(), t.end());
    const Eigen::MatrixXd Kd = Eigen::MatrixXd(K);
    const double          h  = 1e-6;
    Eigen::VectorXd       R_fd(n);
    Eigen::MatrixXd       K_fd(n, n);
    for (int i = 0; i < n; ++i)
      {
        Eigen::VectorXd up = u, um = u;
        up[i] += h;
        um[i] -= h;
        R_fd[i]            = (energy(walls, up) - energy(walls, um)) / (2 * h);
        Eigen::VectorXd Rp = Eigen::VectorXd::Zero(n), Rm = Eigen::VectorXd::Zero(n);
        walls.add_forces(up, Rp, nullptr);
        walls.add_forces(um, Rm, nullptr);
        K_fd.col(i) = (Rp - Rm) / (2 * h);
      }
    walls.set_displacement(u);
    const auto  &st     = walls.statistics();
    const double e_grad = (R - R_fd).norm() / R_fd.norm();
    const double e_tan  = (Kd - K_fd).norm() / K_fd.norm();
    const double e_sym  = (Kd - Kd.transpose()).norm() / Kd.norm();
    dealii::deallog << name << ": " << st.active << " of " << walls.n_nodes()
                    << " nodes behind the wall, deepest " << std::setprecision(6)
                    << st.max_penetration << std::endl;
    VALVEFSI_CHECK(e_grad < 1e-6, name + ": forces are the gradient of the energy");
    VALVEFSI_CHECK(e_tan < 1e-6, name + ": the tangent is the derivative of the forces");
    VALVEFSI_CHECK(e_sym < 1e-14, name + ": the tangent is symmetric");
    // vertex 5 is in the stencil of the fixed node 3 only
    VALVEFSI_CHECK(R.segment<3>(15).isZero(), name + ": the fixed node feels no force");
  }
} // namespace

int
main()
{
  initlog();
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> r(-1., 1.);

  // plane z = 0 with normal +z, clearance 0.1: nodes below z = 0.1 are pushed up
  {
    WallSettings s;
    s.shape     = "plane";
    s.direction = Eigen::Vector3d(0, 0, 2);
    s.stiffness = 10.;
    s.clearance = 0.1;
    Eigen::VectorXd u(18);
    for (int i = 0; i < 18; ++i)
      u[i] = 0.3 * r(rng);
    for (int v = 0; v < 6; ++v)
      u[3 * v + 2] = v < 3 ? -0.2 - 0.1 * v : 0.5; // nodes 0, 1 behind, node 2 in front
    check("plane", s, u);
    // the energy of a node behind by g: k A g^2 / 2 (node 0: weights 0.75, 0.25)
    std::vector<Eigen::Vector3d> X(6, Eigen::Vector3d::Zero());
    RigidWalls                   walls(s, make_bodies(X), nullptr);
    Eigen::VectorXd              u0 = Eigen::VectorXd::Zero(18);
    u0.segment<3>(3 * 3) << 0, 0, 1; // nodes 2, 3 lifted clear
    u0.segment<3>(3 * 4) << 0, 0, 1;
    u0.segment<3>(3 * 5) << 0, 0, 1;
    u0[2] = u0[5] = u0[8] = -0.05; // vertices 0-2, so nodes 0 and 1, at z = -0.05: g = 0.15
    const double E        = energy(walls, u0);
    const double exact    = 0.5 * 10. * (0.5 + 0.75) * 0.15 * 0.15;
    dealii::deallog << "plane: energy of two nodes behind by 0.15 " << E
                    << ", k A g^2 / 2 = " << exact << std::endl;
    VALVEFSI_CHECK(std::abs(E - exact) < 1e-14 * exact, "plane: energy k A g^2 / 2");
  }
  // inside a cylinder of radius 1 about the axis through (0.1, 0, 0) along (1, 1, 0)
  for (const std::string shape : {"cylinder inside", "cylinder outside"})
    {
      WallSettings s;
      s.shape                 = shape;
      s.point                 = Eigen::Vector3d(0.1, 0, 0);
      s.direction             = Eigen::Vector3d(1, 1, 0);
      s.radius                = 1.;
      s.stiffness             = 3.;
      s.clearance             = 0.05;
      const Eigen::Vector3d a = s.direction.normalized();
      const Eigen::Vector3d e = Eigen::Vector3d(0, 0, 1), f = a.cross(e);
      // the nodes' control vertices at radii around 1 (some behind the wall, some not)
      Eigen::VectorXd u(18);
      const double    radii[6] = {1.3, 1.2, 0.4, 1.25, 0.8, 1.4};
      for (int v = 0; v < 6; ++v)
        {
          const double          phi = 0.7 * v + 0.1 * r(rng);
          const double          rr  = shape == "cylinder inside" ? radii[v] : 2.0 - radii[v];
          const Eigen::Vector3d x =
            s.point + (0.3 * v) * a + rr * (std::cos(phi) * e + std::sin(phi) * f);
          u.segment<3>(3 * v) = x;
        }
      check(shape, s, u);
    }
  return 0;
}
