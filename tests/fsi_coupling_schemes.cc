// The coupling schemes on a model interface problem: the fixed point x = S(x) of a map with
// the spectrum of a strongly coupled partitioned problem, S(x) = A x + b_n + eps tanh(x) (eps = 0
// and 0.05), with A symmetric, eigenvalues from -6 to 0.6 (plain fixed-point iteration diverges, as
// for a light structure in a dense fluid), over 8 "time steps" whose b_n drifts. Checks:
// - every scheme reaches the fixed point of every step (|S(x) - x| < 1e-10, and the solution
//   of the linear part to 1e-6 when eps = 0);
// - the quasi-Newton schemes converge in at most N + 2 passes in the first step of the linear
//   map (the secant property) and in 2 in the later ones, where their models from the past
//   steps are exact; with eps = 0.05 in at most 2N and N; Aitken needs more than 4 times that;
// - the same bounds hold for iqn-ils with the part of the residual outside the model relaxed by
//   omega_c = 0.5 (the complement relaxation);
// - iqn-imvj continued from a checkpoint of its state (the Jacobian) takes the same iterates as
//   without the stop, bit for bit.
#include <valvefsi/core/registry.h>

#include <valvefsi/fsi/coupling_scheme.h>
#include <valvefsi/fsi/fsi_parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <sstream>

#include "tests.h"

using dealii::deallog;
using valvefsi::Registry;
using valvefsi::fsi::CouplingScheme;

namespace
{
  constexpr int n = 8;

  struct Model
  {
    Eigen::MatrixXd A;
    double          eps;
    Eigen::VectorXd
    b(const int step) const
    {
      Eigen::VectorXd v(n);
      for (int i = 0; i < n; ++i)
        v[i] = std::sin(1.0 + i) + 0.05 * step * std::cos(0.5 * i);
      return v;
    }
    Eigen::VectorXd
    S(const Eigen::VectorXd &x, const int step) const
    {
      return A * x + b(step) + eps * x.array().tanh().matrix();
    }
  };

  Model
  make_model(const double eps)
  {
    // a fixed orthogonal basis from the QR factorisation of a deterministic matrix
    Eigen::MatrixXd M(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        M(i, j) = std::cos(1.3 * i + 0.7 * j * j + 0.1);
    const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
    Eigen::VectorXd       lambda(n);
    for (int i = 0; i < n; ++i)
      lambda[i] = -6.0 + 6.6 * i / (n - 1.0);
    return {Q * lambda.asDiagonal() * Q.transpose(), eps};
  }

  std::unique_ptr<CouplingScheme>
  make_scheme(const std::string &name, const double complement_relaxation = 1)
  {
    // the scene's path: subsection fsi as the library declares it
    dealii::ParameterHandler prm;
    valvefsi::fsi::declare_fsi_parameters(prm);
    prm.enter_subsection("fsi");
    prm.set("coupling scheme", name);
    prm.enter_subsection("iqn-ils");
    prm.set("complement relaxation", complement_relaxation);
    prm.leave_subsection();
    auto scheme = Registry<CouplingScheme>::instance().create(prm, "coupling scheme");
    prm.leave_subsection();
    return scheme;
  }

  /// One step of the coupling loop as the driver runs it; returns the passes (evaluations of S).
  int
  step(CouplingScheme &scheme, const Model &model, const int s, Eigen::VectorXd &x)
  {
    scheme.begin_step();
    for (int k = 1; k <= 200; ++k)
      {
        const Eigen::VectorXd xt = model.S(x, s);
        if ((xt - x).norm() < 1e-10)
          {
            scheme.end_step(x, xt);
            x = xt;
            return k;
          }
        x = scheme.next(x, xt);
      }
    return -1;
  }
} // namespace

int
main()
{
  initlog();
  for (const double eps : {0.0, 0.05})
    {
      const Model model = make_model(eps);
      deallog << "eps = " << eps << ": passes per step" << std::endl;
      for (const std::string label : {"aitken", "iqn-ils", "iqn-ils omega_c 0.5", "iqn-imvj"})
        {
          const std::string name   = label.substr(0, label.find(' '));
          auto              scheme = make_scheme(name, label == name ? 1.0 : 0.5);
          Eigen::VectorXd   x      = Eigen::VectorXd::Zero(n);
          std::string       counts;
          int               later = 0, first = 0;
          for (int s = 0; s < 8; ++s)
            {
              const int k = step(*scheme, model, s, x);
              VALVEFSI_CHECK(k > 0, label << " did not converge in step " << s);
              counts += " " + std::to_string(k);
              if (s == 0)
                first = k;
              else
                later = std::max(later, k);
              if (eps == 0)
                {
                  // the linear fixed point: (I - A) x = b
                  const Eigen::VectorXd exact =
                    (Eigen::MatrixXd::Identity(n, n) - model.A).lu().solve(model.b(s));
                  VALVEFSI_CHECK((x - exact).norm() < 1e-6 * exact.norm(),
                                 label << ": the fixed point of step " << s << " is off by "
                                       << (x - exact).norm());
                }
            }
          deallog << "  " << label << ":" << counts << std::endl;
          // linear: the secant property (at most N + 1 updates) and an exact model after
          // the first step; mildly nonlinear: bounds with room
          const int first_bound = eps == 0 ? n + 2 : 2 * n, later_bound = eps == 0 ? 2 : n;
          if (name != "aitken")
            {
              VALVEFSI_CHECK(first <= first_bound,
                             label << " needs " << first << " passes in the first step");
              VALVEFSI_CHECK(later <= later_bound,
                             label << " needs up to " << later << " passes in the later steps");
            }
          else
            VALVEFSI_CHECK(later > 4 * later_bound,
                           "Aitken should need far more passes than the quasi-Newton schemes");
        }
    }

  // restart of iqn-imvj: the Jacobian through a checkpoint
  {
    const Model     model = make_model(0.05);
    auto            a = make_scheme("iqn-imvj"), b = make_scheme("iqn-imvj");
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (int s = 0; s < 3; ++s)
      step(*a, model, s, x);
    std::stringstream state;
    a->save(state);
    b->load(state);
    Eigen::VectorXd xa = x, xb = x;
    bool            same = true;
    for (int s = 3; s < 6; ++s)
      {
        const int ka = step(*a, model, s, xa), kb = step(*b, model, s, xb);
        same = same && ka == kb && xa == xb;
      }
    VALVEFSI_CHECK(same, "iqn-imvj continued from its saved state differs from the run on");
    deallog << "iqn-imvj restart: identical iterates over 3 steps" << std::endl;
  }
}
