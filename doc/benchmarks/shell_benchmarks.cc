// Shell benchmark program: runs the scenes of parameters/shell at several resolutions and
// quadrature rules and prints, per run, the monitored value, the reference and its source, the
// relative error, the observed convergence rate and the wall time (setup + solve). Writes the
// table as Markdown to the file given as second argument.
//
//   build/shell_benchmarks <repository root> [doc/shell-benchmarks.md] [quick]
#include <valvefsi/core/problem.h>

#include <valvefsi/shell/shell_scene.h>
#include <valvefsi/shell/static_solver.h>

#include <deal.II/base/parameter_handler.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "benchmark_tools.h"

using namespace valvefsi;
using namespace valvefsi::shell;

namespace
{
  struct Case
  {
    std::string title, scene, reference_source;
    std::string monitor;
    int         component; // 0 ux, 1 uy, 2 uz
    double      reference;
    // parameter overrides for resolution level n: (subsection path, key, value)
    std::function<std::vector<std::array<std::string, 3>>(unsigned int)> resolution;
    std::vector<unsigned int>                                            levels;
    std::vector<unsigned int>                                            quadratures = {3};
    std::vector<std::array<std::string, 3>>                              extra       = {};
  };

  struct Result
  {
    unsigned int dofs;
    double       value, seconds;
    unsigned int newton;
  };

  Result
  run(const std::string                             &file,
      const std::vector<std::array<std::string, 3>> &overrides,
      const std::string                             &monitor,
      const int                                      component)
  {
    dealii::ParameterHandler prm;
    valvefsi_benchmarks::read_scene(prm, file, overrides);
    const auto start = std::chrono::steady_clock::now();
    ShellScene scene = parse_shell_scene(prm, ".");
    ShellModel model(scene.mesh, scene.material, scene.settings);
    int        vertex = -1;
    for (const auto &m : scene.monitors)
      if (m.name == monitor)
        vertex = model.nearest_vertex(m.position);
    std::ostringstream log;
    StaticSolver       solver(model, scene.solver, log, false);
    Eigen::VectorXd    u;
    unsigned int       newton = 0;
    solver.run(u,
               [&](const StepInfo &info, const Eigen::VectorXd &) { newton += info.iterations; });
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Eigen::Vector3d d =
      model.limit_point(vertex, u) - model.limit_point(vertex, Eigen::VectorXd());
    return {model.n_dofs(), d[component], seconds, newton};
  }

  /**
   * Inextensible elastica of a cantilever under a dead tip force perpendicular to its axis,
   * theta'' = -k cos(theta), theta(0) = 0, theta'(1) = 0, k = F L^2 / EI: shooting on theta'(0)
   * by bisection with RK4. Returns the tip deflection w/L.
   */
  double
  elastica_tip_deflection(const double k)
  {
    // integrate from the clamp with curvature kappa0; returns (curvature at the tip, w/L)
    auto integrate = [k](const double kappa0, const int n) {
      double       theta = 0, kappa = kappa0, z = 0;
      const double h = 1. / n;
      auto         f = [k](const double t, const double c) {
        return std::array<double, 3>{{c, -k * std::cos(t), std::sin(t)}};
      };
      for (int i = 0; i < n; ++i)
        {
          const auto a = f(theta, kappa);
          const auto b = f(theta + 0.5 * h * a[0], kappa + 0.5 * h * a[1]);
          const auto c = f(theta + 0.5 * h * b[0], kappa + 0.5 * h * b[1]);
          const auto d = f(theta + h * c[0], kappa + h * c[1]);
          theta += h / 6 * (a[0] + 2 * b[0] + 2 * c[0] + d[0]);
          z += h / 6 * (a[2] + 2 * b[2] + 2 * c[2] + d[2]);
          kappa += h / 6 * (a[1] + 2 * b[1] + 2 * c[1] + d[1]);
        }
      return std::make_pair(kappa, z);
    };
    double lo = 0, hi = k; // theta'(0) lies in (0, k]
    for (int it = 0; it < 80; ++it)
      {
        const double mid                           = 0.5 * (lo + hi);
        (integrate(mid, 2000).first > 0 ? hi : lo) = mid;
      }
    return integrate(0.5 * (lo + hi), 20000).second;
  }

  std::vector<std::array<std::string, 3>>
  rectangle(const unsigned int nx, const unsigned int ny)
  {
    return {{"shell/mesh/rectangle", "subdivisions x", std::to_string(nx)},
            {"shell/mesh/rectangle", "subdivisions y", std::to_string(ny)}};
  }
} // namespace

int
main(int argc, char **argv)
{
  if (argc < 2)
    {
      std::cerr << "usage: shell_benchmarks <repository root> [markdown output] [quick]\n";
      return 1;
    }
  const std::string root  = argv[1];
  const std::string out   = argc > 2 ? argv[2] : "";
  const bool        quick = argc > 3 && std::string(argv[3]) == "quick";
  const std::string dir   = root + "/parameters/shell/";

  auto cylinder_mesh = [](const unsigned int n) {
    return std::vector<std::array<std::string, 3>>{
      {"shell/mesh/cylinder", "subdivisions around", std::to_string(n)},
      {"shell/mesh/cylinder", "subdivisions along", std::to_string(n)}};
  };
  auto zone_mesh = [](const unsigned int n) {
    return std::vector<std::array<std::string, 3>>{
      {"shell/mesh/spherical zone", "subdivisions azimuthal", std::to_string(n)},
      {"shell/mesh/spherical zone", "subdivisions polar", std::to_string(n)}};
  };

  std::vector<Case> cases = {
    {"clamped square plate, small pressure (linear)",
     "plate_clamped_linear.prm",
     "0.001265319 q a^4/D (Timoshenko & Woinowsky-Krieger; Taylor & Govindjee 2004)",
     "centre",
     2,
     2.0245105e-4,
     [](unsigned int n) { return rectangle(n, n); },
     {8, 16, 32, 64},
     {1, 3, 6}},
    {"simply supported square plate, small pressure (linear)",
     "plate_clamped_linear.prm",
     "0.004062353 q a^4/D (Timoshenko & Woinowsky-Krieger)",
     "centre",
     2,
     6.4997648e-4,
     [](unsigned int n) { return rectangle(n, n); },
     {8, 16, 32, 64},
     {3},
     {{"shell/boundary conditions", "clamped", ""},
      {"shell/boundary conditions", "pinned", "0, 1, 2, 3"},
      {"shell/checks", "values", ""}}},
    {"cantilever rolled to a half circle by an end moment",
     "cantilever_end_moment.prm",
     "exact: tip at z = 2L/pi",
     "tip",
     2,
     20. / M_PI,
     [](unsigned int n) { return rectangle(n, n / 10); },
     {20, 40, 80},
     {3}},
    {"cantilever under a tip force, F L^2/EI = 6",
     "cantilever_tip_force.prm",
     "elastica w/L (Mattiasson 1981), computed here by shooting",
     "tip",
     2,
     -0.04 * elastica_tip_deflection(6.),
     [](unsigned int n) { return rectangle(n, n / 10); },
     {20, 40, 80},
     {3}},
    {"Scordelis-Lo roof (linear regime)",
     "scordelis_lo_roof.prm",
     "0.3006 x 1e-3 (Kirchhoff-Love limit; MacNeal-Harder 0.3024)",
     "free edge midpoint",
     1,
     -3.006e-4,
     cylinder_mesh,
     {8, 16, 32, 64},
     {1, 3}},
    {"pinched hemisphere, 18 degree hole (linear regime)",
     "pinched_hemisphere_linear.prm",
     "0.0940 x 1e-3 (MacNeal-Harder)",
     "A",
     0,
     9.40e-5,
     zone_mesh,
     {8, 16, 32, 64},
     {3}},
    {"pinched cylinder with end diaphragms",
     "pinched_cylinder_diaphragms.prm",
     "1.8248e-5 (MacNeal-Harder)",
     "load point",
     1,
     -1.8248e-5,
     cylinder_mesh,
     {8, 16, 32, 64},
     {3}},
    {"pull-out of an open cylinder, P = 40000 (Riks), point A",
     "pullout_cylinder.prm",
     "w_A = 2.768 (Sze, Liu & Lo 2004, 24 x 36 S4R; the whole curve: compare_curves.py)",
     "A",
     0,
     2.768,
     cylinder_mesh,
     {12, 18, 24},
     {3},
     {{"shell/checks", "values", ""}}},
    {"hemisphere with 18 degree hole, P = 400, pushed point B",
     "pinched_hemisphere_nonlinear.prm",
     "u_B = 8.178 (Sze, Liu & Lo 2004; the whole curve: compare_curves.py)",
     "B",
     1,
     -8.178,
     zone_mesh,
     {16, 24, 32},
     {3},
     {{"shell/checks", "values", ""}}},
  };

  std::ostringstream md;
  md
    << "| benchmark | mesh | unknowns | qp | value | reference | rel. error | rate | Newton | wall s |\n"
    << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  std::cout << std::setw(58) << std::left << "benchmark" << std::right << std::setw(6) << "mesh"
            << std::setw(9) << "unknowns" << std::setw(4) << "qp" << std::setw(14) << "value"
            << std::setw(12) << "rel.error" << std::setw(7) << "rate" << std::setw(8) << "newton"
            << std::setw(9) << "wall s"
            << "\n";
  for (const auto &c : cases)
    {
      std::cout << "# " << c.title << "; reference " << c.reference << ": " << c.reference_source
                << "\n";
      for (const unsigned int q : c.quadratures)
        {
          double previous_error = 0;
          for (const unsigned int n : c.levels)
            {
              if (quick && n > 32)
                continue;
              auto overrides = c.resolution(n);
              overrides.insert(overrides.end(), c.extra.begin(), c.extra.end());
              overrides.push_back({"shell", "quadrature points", std::to_string(q)});
              overrides.push_back({"shell/output", "every", "0"});
              Result r{};
              try
                {
                  r = run(dir + c.scene, overrides, c.monitor, c.component);
                }
              catch (const std::exception &e)
                {
                  std::cout << "  failed at n = " << n << ": " << e.what() << "\n";
                  continue;
                }
              const double       error = std::abs(r.value - c.reference) / std::abs(c.reference);
              std::ostringstream rate;
              if (previous_error > 0)
                rate << std::fixed << std::setprecision(2) << std::log2(previous_error / error);
              previous_error = error;
              std::cout << std::setw(58) << std::left << c.title.substr(0, 57) << std::right
                        << std::setw(6) << n << std::setw(9) << r.dofs << std::setw(4) << q
                        << std::setw(14) << std::setprecision(7) << r.value << std::setw(12)
                        << std::scientific << std::setprecision(2) << error << std::defaultfloat
                        << std::setw(7) << rate.str() << std::setw(8) << r.newton << std::setw(9)
                        << std::setprecision(3) << r.seconds << std::endl;
              md << "| " << c.title << " | " << n << " | " << r.dofs << " | " << q << " | "
                 << std::setprecision(7) << r.value << " | " << c.reference << " | "
                 << std::scientific << std::setprecision(2) << error << std::defaultfloat << " | "
                 << rate.str() << " | " << r.newton << " | " << std::setprecision(3) << r.seconds
                 << " |\n";
            }
        }
    }
  md << "\nReferences: ";
  for (const auto &c : cases)
    md << c.title << ": " << c.reference_source << ". ";
  md << "\n";
  if (!out.empty())
    std::ofstream(out) << md.str();
  return 0;
}
