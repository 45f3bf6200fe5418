// Convergence orders of the Navier-Stokes solver on the 2D Taylor-Green vortex (exact solution,
// periodic box [0, 2 pi]^2, nu = 0.1): velocity L2 error of Q2/Q1 at three meshes (order >= 2.8
// required, Q2 interpolation gives 3) and of BDF2 rotational pressure correction at three time
// steps (order >= 1.9 required).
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
  double
  run(const unsigned int refinement, const double dt, const double end_time)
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
      << "subsection time stepping\n set time step = " << dt << "\n set end time = " << end_time
      << "\nend\n"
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
    while (solver.time() < end_time - 1e-9 * dt)
      solver.advance();
    const auto q = solver.compute_quantities();
    return q.velocity_error;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  // space: dt small enough that the time error (~1e-6 here) is far below the spatial one
  dealii::deallog << "space (dt = 0.002, T = 0.2):" << std::endl;
  double previous = 0;
  for (const unsigned int r : {3u, 4u, 5u})
    {
      const double e = run(r, 0.002, 0.2);
      dealii::deallog << "  " << (1u << r) << " x " << (1u << r) << " cells: velocity L2 error "
                      << std::setprecision(4) << e;
      if (previous > 0)
        {
          const double order = std::log2(previous / e);
          dealii::deallog << ", order " << std::setprecision(3) << order;
          VALVEFSI_CHECK(order >= 2.8, "spatial order of Q2 velocity");
        }
      dealii::deallog << std::endl;
      previous = e;
    }

  // time: 32 x 32 cells (spatial error ~4e-4 at T = 1 is below the time error of these steps)
  dealii::deallog << "time (32 x 32 cells, T = 1):" << std::endl;
  previous = 0;
  for (const double dt : {0.2, 0.1, 0.05})
    {
      const double e = run(5, dt, 1.0);
      dealii::deallog << "  dt = " << std::setprecision(3) << dt << ": velocity L2 error "
                      << std::setprecision(4) << e;
      if (previous > 0)
        {
          const double order = std::log2(previous / e);
          dealii::deallog << ", order " << std::setprecision(3) << order;
          VALVEFSI_CHECK(order >= 1.9, "temporal order of BDF2 pressure correction");
        }
      dealii::deallog << std::endl;
      previous = e;
    }
}
