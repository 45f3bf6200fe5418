// Explicit (IMEX BDF2) convection on the 2D Taylor-Green vortex (exact solution, periodic box
// [0, 2 pi]^2, nu = 0.1, 64 x 64 Q2/Q1 cells, T = 1): the velocity error falls with order
// >= 1.9 over dt = 0.05, 0.025, 0.0125 (CFL 0.72 to 0.18; the limit is raised to 1 for this
// viscous flow, cell Reynolds number 0.3), is not larger than 1.01 times the implicit (Oseen)
// form's at the same dt (the two time discretizations differ: 0.92 times here), the constant
// momentum operator is assembled twice (the BDF1 first step and BDF2), and with the default limit
// 0.5 a time step that exceeds it (32 x 32 cells, dt = 0.1, CFL 0.72) stops with a SolverError that
// names the limit.
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/problem.h>

#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <sstream>

#include "tests.h"

using namespace valvefsi;

namespace
{
  struct Result
  {
    double       error       = 0;
    unsigned int assemblies  = 0;
    double       largest_cfl = 0;
  };

  Result
  run(const double       dt,
      const std::string &convection,
      const unsigned int refinement = 6,
      const double       cfl_limit  = 1)
  {
    dealii::ParameterHandler prm;
    declare_global_parameters(prm);
    ModuleParameters::declare_all(prm);
    std::ostringstream s;
    s << "set dimension = 2\nset problem = fluid\nsubsection fluid\n"
      << "set kinematic viscosity = 0.1\n"
      << "subsection mesh\n set lower corner = 0, 0\n"
      << " set upper corner = 6.283185307179586, 6.283185307179586\n"
      << " set initial refinement = " << refinement << "\nend\n"
      << "subsection time stepping\n set time step = " << dt << "\n set end time = 1\n"
      << " set convection = " << convection
      << "\n set explicit convection CFL limit = " << cfl_limit << "\nend\n"
      << "subsection boundary conditions\n set periodic = 0 : 1 : x ; 2 : 3 : y\nend\n"
      << "subsection exact solution\n"
      << " set velocity = sin(x)*cos(y)*exp(-2*nu*t); -cos(x)*sin(y)*exp(-2*nu*t)\n"
      << " set pressure = 0.25*(cos(2*x)+cos(2*y))*exp(-4*nu*t)\n set constants = nu = 0.1\n"
      << "end\nend\n";
    prm.parse_input_from_string(s.str());
    const auto             parameters = fluid::parse_fluid_parameters(prm, 2);
    fluid::NavierStokes<2> solver(parameters, MPI_COMM_WORLD);
    solver.make_grid();
    solver.setup_and_initialize();
    Result r;
    while (solver.time() < 1 - 1e-9 * dt)
      r.largest_cfl = std::max(r.largest_cfl, solver.advance().convective_cfl);
    r.error      = solver.compute_quantities().velocity_error;
    r.assemblies = solver.n_operator_assemblies();
    return r;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  double previous = 0;
  for (const double dt : {0.05, 0.025, 0.0125})
    {
      const Result r = run(dt, "explicit");
      dealii::deallog << "explicit, dt = " << std::setprecision(4) << dt << ": velocity L2 error "
                      << r.error << ", largest CFL " << std::setprecision(3) << r.largest_cfl
                      << ", operator assembled " << r.assemblies << " times";
      VALVEFSI_CHECK(r.assemblies == 2, "one operator for BDF1, one for BDF2");
      if (previous > 0)
        {
          const double order = std::log2(previous / r.error);
          dealii::deallog << ", order " << std::setprecision(3) << order;
          VALVEFSI_CHECK(order >= 1.9, "temporal order of the IMEX BDF2 scheme");
        }
      dealii::deallog << std::endl;
      if (dt == 0.025)
        {
          const double implicit = run(dt, "implicit").error;
          dealii::deallog << "implicit, dt = 0.025: velocity L2 error " << std::setprecision(4)
                          << implicit << ", explicit / implicit " << std::setprecision(5)
                          << r.error / implicit << std::endl;
          VALVEFSI_CHECK(r.error / implicit < 1.01 && r.error / implicit > 0.8,
                         "explicit convection as accurate as the implicit one (within 1 % or "
                         "better, by at most 20 %)");
        }
      previous = r.error;
    }

  // dt = 0.1 gives CFL ~0.7 at the first step on 32 x 32 cells: refused at the default limit
  try
    {
      run(0.1, "explicit", 5, 0.5);
      VALVEFSI_CHECK(false, "a step above the CFL limit must stop the run");
    }
  catch (const SolverError &e)
    {
      const std::string what = e.what();
      VALVEFSI_CHECK(what.find("explicit convection CFL limit") != std::string::npos,
                     "the message names the parameter");
      dealii::deallog << "dt = 0.1: stopped: " << what.substr(0, what.find(';')) << std::endl;
    }
}
