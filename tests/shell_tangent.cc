// Every shell material: stress resultants (dW/dE) and material tangent against central finite
// differences of the energy, St. Venant-Kirchhoff stresses against the closed form, and the
// assembled tangent of a loaded, supported, curved shell (pressure follower load, clamping and
// symmetry penalties, edge moment) against finite differences of the residual.
#include <valvefsi/shell/mesh_generators.h>
#include <valvefsi/shell/shell_model.h>

#include <deal.II/base/parameter_handler.h>

#include "shell_tools.h"
#include "tests.h"

using namespace valvefsi::shell;

int
main()
{
  initlog();
  const std::vector<std::pair<std::string, std::shared_ptr<const Material>>> materials = {
    {"st venant-kirchhoff",
     make_material("st venant-kirchhoff",
                   {{"Young's modulus", "2e5"}, {"Poisson's ratio", "0.3"}})},
    {"neo-hookean compressible",
     make_material("neo-hookean", {{"Young's modulus", "2e5"}, {"Poisson's ratio", "0.3"}})},
    {"neo-hookean incompressible",
     make_material("neo-hookean", {{"Young's modulus", "2e5"}, {"incompressible", "true"}})},
    {"fung kim", make_material("fung kim", {})}};

  const double                h      = 0.01;
  const std::array<double, 6> strain = {{0.08, -0.03, 0.05, 2.0, -1.5, 0.7}};
  for (const auto &[name, material] : materials)
    {
      // gradient and Hessian of the energy vs finite differences
      std::array<Material::Number, 6> s;
      for (int i = 0; i < 6; ++i)
        s[i] = Material::Number::variable(i, strain[i]);
      const Material::Number W          = material->energy(s, h);
      double                 grad_error = 0, hess_error = 0;
      for (int i = 0; i < 6; ++i)
        {
          const double eps = 1e-6 * (i < 3 ? 1. : 100.);
          auto         at  = [&](const double d) {
            std::array<Material::Number, 6> t;
            for (int k = 0; k < 6; ++k)
              t[k] = Material::Number::variable(k, strain[k] + (k == i ? d : 0.));
            return material->energy(t, h);
          };
          const Material::Number plus = at(eps), minus = at(-eps);
          const double           fd = (plus.v - minus.v) / (2 * eps);
          grad_error                = std::max(grad_error, std::abs(fd - W.g[i]) / W.g.norm());
          const Eigen::Matrix<double, 6, 1> fd_col = (plus.g - minus.g) / (2 * eps);
          hess_error = std::max(hess_error, (fd_col - W.h.col(i)).norm() / W.h.norm());
        }
      dealii::deallog << name << ": stress vs FD " << (grad_error < 1e-7 ? "< 1e-7" : "LARGE")
                      << ", tangent vs FD " << (hess_error < 1e-6 ? "< 1e-6" : "LARGE")
                      << std::endl;
      VALVEFSI_CHECK(grad_error < 1e-7, name << " stress resultants disagree with dW/dE");
      VALVEFSI_CHECK(hess_error < 1e-6, name << " material tangent disagrees with d2W/dE2");

      // the closed forms of evaluate() (the element loop's path) against the hyper-dual energy,
      // also at a strain where K11 and K22 change sign (|K| terms of fung kim)
      for (const double sign : {1., -1.})
        {
          std::array<double, 6> e = strain;
          e[3] *= sign;
          e[4] *= sign;
          for (int i = 0; i < 6; ++i)
            s[i] = Material::Number::variable(i, e[i]);
          const Material::Number ad = material->energy(s, h);
          Material::Values       cf;
          material->evaluate(e, h, cf);
          const double err = std::max({std::abs(cf.value - ad.v) / std::abs(ad.v),
                                       (cf.gradient - ad.g).norm() / ad.g.norm(),
                                       (cf.hessian - ad.h).norm() / ad.h.norm()});
          dealii::deallog << name << ": evaluate() vs hyper-dual energy, "
                          << (sign > 0 ? "+K" : "-K") << " " << (err < 1e-12 ? "< 1e-12" : "LARGE")
                          << std::endl;
          VALVEFSI_CHECK(err < 1e-12, name << " evaluate() disagrees with energy(): " << err);
        }
    }

  // SVK closed form: n = h C E, m = h^3/12 C K (plane stress)
  {
    std::array<Material::Number, 6> s;
    for (int i = 0; i < 6; ++i)
      s[i] = Material::Number::variable(i, strain[i]);
    const auto   W = materials[0].second->energy(s, h);
    const double E = 2e5, nu = 0.3, f = E / (1 - nu * nu);
    const double n11 = h * f * (strain[0] + nu * strain[1]);
    const double n12 = h * f * (1 - nu) * strain[2] * 2.; // dW/dE12 = 2 S12
    const double m22 = h * h * h / 12. * f * (strain[4] + nu * strain[3]);
    const double err = std::max({std::abs(W.g[0] - n11) / std::abs(n11),
                                 std::abs(W.g[2] - n12) / std::abs(n12),
                                 std::abs(W.g[4] - m22) / std::abs(m22)});
    dealii::deallog << "st venant-kirchhoff: resultants vs closed form "
                    << (err < 1e-12 ? "< 1e-12" : "LARGE") << std::endl;
    VALVEFSI_CHECK(err < 1e-12, "SVK resultants must match h C E and h^3/12 C K");
  }

  // Fung-Kim: resultants against thesis eqs. 2.26-2.28 (Kim et al. constants, SI units)
  {
    std::array<Material::Number, 6> s;
    for (int i = 0; i < 6; ++i)
      s[i] = Material::Number::variable(i, strain[i]);
    const auto   W = materials[3].second->energy(s, h);
    const double c = 14.42e3, A[6] = {61.27, 70.37, 5.11, 14.20, 3.10, 2.01};
    const double a1 = 0.443e6, a2 = 0.620e6, b1 = 4302, b2 = 6023;
    const double E11 = strain[0], E22 = strain[1], E12 = strain[2];
    const double K11 = strain[3], K22 = strain[4], K12 = strain[5];
    const double Q = A[0] * E11 * E11 + A[1] * E22 * E22 + 2 * A[2] * E11 * E22 + A[3] * E12 * E12 +
                     2 * A[4] * E11 * E12 + 2 * A[5] * E22 * E12;
    const double S[6] = {c * std::exp(Q) * (A[0] * E11 + A[2] * E22 + A[4] * E12),
                         c * std::exp(Q) * (A[2] * E11 + A[1] * E22 + A[5] * E12),
                         c * std::exp(Q) * (A[4] * E11 + A[5] * E22 + A[3] * E12),
                         a1 * K11 + b1 * (K11 > 0 ? 1 : -1) * K11 * K11 + 0.25 * (a1 + a2) * K22,
                         0.25 * (a1 + a2) * K11 + a2 * K22 + b2 * (K22 > 0 ? 1 : -1) * K22 * K22,
                         0.25 * (a1 + a2) * K12};
    double       err  = 0;
    for (int i = 0; i < 6; ++i)
      err = std::max(err, std::abs(W.g[i] / (i < 3 ? h : h * h * h / 12.) - S[i]) / std::abs(S[i]));
    dealii::deallog << "fung kim: resultants vs thesis eqs. 2.26-2.28 "
                    << (err < 1e-12 ? "< 1e-12" : "LARGE") << std::endl;
    VALVEFSI_CHECK(err < 1e-12, "Fung-Kim resultants must match eqs. 2.26-2.28");
  }

  // assembled tangent vs finite differences of the residual, on a curved irregular net
  for (const auto &[name, material] : materials)
    {
      SurfaceMesh mesh = generators::spherical_zone(1., 30., 80., 0., 90., 5, 4);
      mesh.add_ghost_layer();
      ShellSettings settings;
      settings.thickness         = 0.02;
      settings.quadrature_points = 3;
      settings.penalty_factor    = 1e3; // keeps the finite differences well conditioned
      settings.pressure          = name == "fung kim" ? 200. : 50.;
      settings.supports.push_back({2, ShellSettings::Support::clamped});
      ShellSettings::Support sym{0, ShellSettings::Support::symmetry};
      sym.plane_normal = Eigen::Vector3d(0, 1, 0);
      settings.supports.push_back(sym);
      ShellSettings::EdgeLoad moment{3};
      moment.moment_per_length = 0.1;
      moment.force_per_length  = Eigen::Vector3d(0.5, 0, -1);
      settings.edge_loads.push_back(moment);
      settings.fiber_direction = Eigen::Vector3d(0, 0, 1);
      ShellModel      model(mesh, material, settings);
      Eigen::VectorXd u(model.n_dofs());
      for (int i = 0; i < u.size(); ++i)
        u[i] = 0.01 * std::sin(1.3 * i + 0.2);
      Eigen::VectorXd             R, Rp, Rm, q;
      Eigen::SparseMatrix<double> K;
      model.assemble(u, 0.7, R, &K, &q);
      const Eigen::MatrixXd Kd    = Eigen::MatrixXd(K);
      double                error = 0;
      for (int j = 0; j < u.size(); j += 7)
        {
          const double    eps = 1e-7;
          Eigen::VectorXd up = u, um = u;
          up[j] += eps;
          um[j] -= eps;
          model.assemble(up, 0.7, Rp, nullptr, nullptr);
          model.assemble(um, 0.7, Rm, nullptr, nullptr);
          const Eigen::VectorXd fd = (Rp - Rm) / (2 * eps);
          error                    = std::max(error, (fd - Kd.col(j)).norm() / Kd.col(j).norm());
        }
      // dR/dlambda: the residual is affine in lambda
      Eigen::VectorXd R2;
      model.assemble(u, 1.7, R2, nullptr, nullptr);
      const double lambda_error = (R2 - R - q).norm() / q.norm();
      dealii::deallog << name << ": assembled tangent vs FD " << (error < 1e-5 ? "< 1e-5" : "LARGE")
                      << ", dR/dlambda " << (lambda_error < 1e-10 ? "< 1e-10" : "LARGE")
                      << std::endl;
      std::cerr << name << ": tangent error " << error << ", lambda error " << lambda_error
                << std::endl;
      VALVEFSI_CHECK(error < 1e-5, name << ": the assembled tangent is not the derivative of R");
      VALVEFSI_CHECK(lambda_error < 1e-10, name << ": dR/dlambda is wrong");
    }
}
