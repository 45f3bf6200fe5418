// Membrane patch test (thesis 3.2.1): a unit square of Neo-Hookean shell with u = x prescribed on
// its boundary must stretch uniformly to F = 2 I, i.e. Green-Lagrange strain E11 = E22 = 1.5,
// E12 = 0 and no bending, in every element, on a regular net and on a union-jack net with
// extraordinary vertices (valence 4 and 8). The thesis reports a 4% error; Loop subdivision
// reproduces linear fields, so the discrete solution is exact up to the solver tolerance.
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
    make_material("neo-hookean", {{"Young's modulus", "1e3"}, {"Poisson's ratio", "0.3"}});

  // the regular net is exact; on the union-jack net the piecewise-polynomial basis near the
  // extraordinary vertices is integrated inexactly, so the homogeneous state is not exactly in
  // equilibrium: the error is a quadrature error and falls with the rule's degree
  for (const auto &[pattern, points, bound] :
       {std::make_tuple(std::string("regular"), 3u, 1e-10),
        std::make_tuple(std::string("union jack"), 3u, 5e-4),
        std::make_tuple(std::string("union jack"), 6u, 5e-4)})
    {
      SurfaceMesh mesh = generators::rectangle(1, 1, 16, 16, pattern); // 289 vertices
      mesh.add_ghost_layer();
      ShellSettings settings;
      settings.thickness         = 0.01;
      settings.quadrature_points = points;
      for (int id = 0; id < 4; ++id)
        {
          ShellSettings::Support s{id, ShellSettings::Support::prescribed};
          s.displacement = [](const Eigen::Vector3d &X) { return X; }; // u = x
          settings.supports.push_back(s);
        }
      ShellModel           model(mesh, material, settings);
      StaticSolverSettings solver_settings;
      solver_settings.n_steps   = 4;
      solver_settings.tolerance = 1e-13;
      std::ostringstream log;
      StaticSolver       solver(model, solver_settings, log, false);
      Eigen::VectorXd    u;
      unsigned int       newton = 0;
      solver.run(u,
                 [&](const StepInfo &info, const Eigen::VectorXd &) { newton += info.iterations; });

      double strain_error = 0, bending = 0;
      for (const auto &s : model.element_states(u))
        {
          strain_error = std::max({strain_error,
                                   std::abs(s.membrane_strain[0] - 1.5) / 1.5,
                                   std::abs(s.membrane_strain[1] - 1.5) / 1.5,
                                   std::abs(s.membrane_strain[2]) / 1.5});
          bending      = std::max({bending,
                                   std::abs(s.bending_strain[0]),
                                   std::abs(s.bending_strain[1]),
                                   std::abs(s.bending_strain[2])});
        }
      dealii::deallog << pattern << ", " << points << " points: " << mesh.n_physical_vertices()
                      << " vertices, " << model.element_states(u).size()
                      << " elements, max relative strain error < " << bound << ": "
                      << (strain_error < bound ? "yes" : "NO") << ", max bending strain "
                      << (bending < 1e-8 ? "< 1e-8" : "LARGE") << std::endl;
      std::cerr << pattern << " (" << points << " points): strain error " << strain_error
                << ", bending " << bending << ", newton iterations " << newton << std::endl;
      VALVEFSI_CHECK(strain_error < bound, "patch test: the strain must be uniformly 1.5");
      VALVEFSI_CHECK(bending < 1e-8, "patch test: the stretched patch must stay flat");
    }
}
