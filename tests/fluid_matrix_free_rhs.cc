// The matrix-free right-hand sides ('fluid/linear solvers/right-hand side evaluation =
// matrix-free', sum factorization) against the FEValues loops ('fe-values') on a 3D channel
// that exercises every piece of them: hanging nodes (the half x < 1 refined once more), a
// time-dependent inhomogeneous Dirichlet inflow (lifted by the cached cell matrices), a slip
// wall, a traction-free outflow with backflow stabilization, a body force, the Smagorinsky
// eddy viscosity and the pressure predictor. After 8 steps (BDF1, then BDF2) of explicit
// convection, and of implicit convection (where only the projection's divergence is
// matrix-free), the two evaluations must give the same velocity and pressure to 1e-11 of
// their size: they integrate the same terms with the same Gauss rule and mapping.
#include <valvefsi/core/problem.h>

#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/distributed/tria.h>

#include <cmath>
#include <sstream>

#include "tests.h"

using namespace valvefsi;

namespace
{
  struct State
  {
    dealii::TrilinosWrappers::MPI::Vector u, p;
    double                                max_cfl = 0, eddy = 0;
  };

  State
  run(const std::string &convection, const std::string &evaluation)
  {
    dealii::ParameterHandler prm;
    declare_global_parameters(prm);
    ModuleParameters::declare_all(prm);
    std::ostringstream s;
    s << "set dimension = 3\nset problem = fluid\nsubsection fluid\n"
      << "set kinematic viscosity = 0.02\n"
      << "subsection mesh\n set type = hyper rectangle\n set lower corner = 0, 0, 0\n"
      << " set upper corner = 2, 1, 1\n set subdivisions = 4, 2, 2\n"
      << " set initial refinement = 1\nend\n"
      << "subsection time stepping\n set time step = 0.01\n set end time = 0.08\n"
      << " set convection = " << convection << "\nend\n"
      << "subsection turbulence\n set model = smagorinsky\n set smagorinsky constant = 0.17\n"
      << "end\n"
      << "subsection body force\n set function = 0; 0.5*sin(3.14159*x); 0.2*z\nend\n"
      << "subsection boundary conditions\n set no slip = 2, 3, 4\n set slip = 5\n"
      << " set traction free = 1\n set backflow stabilization = 1\n"
      << " subsection velocity 1\n  set boundary ids = 0\n"
      << "  set function = 16*y*(1-y)*z*(1-z)*t/(t+0.02); 0.1*y*(1-y)*z*(1-z); 0\n end\n"
      << "end\n"
      << "subsection linear solvers\n set momentum preconditioner = jacobi\n"
      << " set momentum tolerance = 1e-13\n set pressure tolerance = 1e-13\n"
      << " set right-hand side evaluation = " << evaluation << "\nend\n"
      << "end\n";
    prm.parse_input_from_string(s.str());
    const auto             parameters = fluid::parse_fluid_parameters(prm, 3);
    fluid::NavierStokes<3> solver(parameters, MPI_COMM_WORLD);
    solver.make_grid();
    // hanging nodes: the upstream half refined once more
    solver.adapt_mesh([](dealii::parallel::distributed::Triangulation<3> &tria) {
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned() && cell->center()[0] < 1)
          cell->set_refine_flag();
    });
    solver.setup_and_initialize();
    State r;
    while (solver.time() < 0.08 - 1e-9)
      r.max_cfl = std::max(r.max_cfl, solver.advance().convective_cfl);
    r.eddy = solver.max_eddy_viscosity();
    r.u.reinit(solver.velocity_dof_handler().locally_owned_dofs(), MPI_COMM_WORLD);
    r.p.reinit(solver.pressure_dof_handler().locally_owned_dofs(), MPI_COMM_WORLD);
    r.u = solver.velocity();
    r.p = solver.pressure();
    return r;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  for (const std::string convection : {"explicit", "implicit"})
    {
      const State a  = run(convection, "matrix-free");
      const State b  = run(convection, "fe-values");
      auto        du = a.u, dp = a.p;
      du -= b.u;
      dp -= b.p;
      const double eu = du.linfty_norm() / b.u.linfty_norm();
      const double ep = dp.linfty_norm() / b.p.linfty_norm();
      dealii::deallog << convection << " convection: max |u| " << std::setprecision(5)
                      << b.u.linfty_norm() << ", max |p| " << b.p.linfty_norm()
                      << ", largest eddy viscosity " << b.eddy << "; matrix-free vs fe-values: "
                      << "velocity " << (eu < 1e-11 ? "equal" : "DIFFERENT") << ", pressure "
                      << (ep < 1e-11 ? "equal" : "DIFFERENT") << " (to 1e-11 relative)"
                      << std::endl;
      VALVEFSI_CHECK(eu < 1e-11, "matrix-free and FEValues velocities agree to rounding");
      VALVEFSI_CHECK(ep < 1e-11, "matrix-free and FEValues pressures agree to rounding");
      VALVEFSI_CHECK(std::abs(a.max_cfl - b.max_cfl) <= 1e-12 * b.max_cfl, "the same CFL number");
      VALVEFSI_CHECK(std::abs(a.eddy - b.eddy) <= 1e-10 * b.eddy, "the same eddy viscosity");
      VALVEFSI_CHECK(b.eddy > 0, "the Smagorinsky term is exercised");
    }
}
