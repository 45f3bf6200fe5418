// Riks arc-length continuation against load control: on the large-deflection cantilever under a
// tip force (F L^2/EI = 6, thesis 3.2.4 data) both must reach the same equilibrium at load
// factor 1, and both must agree with the inextensible elastica (w/L = 0.744571) to the
// discretisation error of the coarse 20 x 2 net.
#include <valvefsi/shell/mesh_generators.h>
#include <valvefsi/shell/shell_model.h>
#include <valvefsi/shell/static_solver.h>

#include <deal.II/base/parameter_handler.h>

#include <sstream>

#include "shell_tools.h"
#include "tests.h"

using namespace valvefsi::shell;

int
main()
{
  initlog();
  const std::shared_ptr<const Material> material =
    make_material("st venant-kirchhoff", {{"Young's modulus", "2e5"}, {"Poisson's ratio", "0"}});

  SurfaceMesh mesh = generators::rectangle(0.04, 0.004, 20, 2);
  mesh.add_ghost_layer();
  ShellSettings settings;
  settings.thickness = 6e-4;
  settings.supports.push_back({0, ShellSettings::Support::clamped});
  ShellSettings::EdgeLoad tip{1};
  tip.force_per_length = Eigen::Vector3d(0, 0, -5.4e-5 / 0.004);
  settings.edge_loads.push_back(tip);

  Eigen::Vector3d tip_displacement[2];
  unsigned int    steps[2] = {0, 0};
  double          final_lambda[2];
  for (const bool arc_length : {false, true})
    {
      ShellModel           model(mesh, material, settings);
      StaticSolverSettings s;
      s.n_steps    = 10;
      s.arc_length = arc_length;
      std::ostringstream log;
      StaticSolver       solver(model, s, log, false);
      Eigen::VectorXd    u;
      double             lambda = 0;
      solver.run(u, [&](const StepInfo &info, const Eigen::VectorXd &) {
        ++steps[arc_length];
        lambda = info.lambda;
      });
      const int v = model.nearest_vertex(Eigen::Vector3d(0.04, 0.002, 0));
      tip_displacement[arc_length] =
        model.limit_point(v, u) - model.limit_point(v, Eigen::VectorXd());
      final_lambda[arc_length] = lambda;
    }
  const double difference =
    (tip_displacement[1] - tip_displacement[0]).norm() / tip_displacement[0].norm();
  const double elastica_error = std::abs(-tip_displacement[0][2] / 0.04 - 0.744571) / 0.744571;
  dealii::deallog << "load control: " << steps[0]
                  << " steps; arc length: " << (steps[1] > 3 ? "more than 3" : "too few")
                  << " steps, final load factor " << final_lambda[1] << std::endl;
  dealii::deallog << "arc length vs load control, tip displacement: "
                  << (difference < 1e-7 ? "< 1e-7" : "DIFFERENT") << std::endl;
  dealii::deallog << "tip deflection vs elastica: " << (elastica_error < 2e-3 ? "< 2e-3" : "LARGE")
                  << std::endl;
  std::cerr << "difference " << difference << ", elastica error " << elastica_error
            << ", arc-length steps " << steps[1] << std::endl;
  VALVEFSI_CHECK(std::abs(final_lambda[1] - 1.) < 1e-12, "arc length must end at load factor 1");
  VALVEFSI_CHECK(steps[1] > 3, "arc length took suspiciously few steps");
  VALVEFSI_CHECK(difference < 1e-7, "arc length and load control reach different equilibria");
  VALVEFSI_CHECK(elastica_error < 2e-3, "tip deflection differs from the elastica");
}
