// The geometric multigrid for the pressure Poisson problem ('fluid/linear solvers/pressure
// preconditioner = multigrid') against ML AMG ('amg'), on the two kinds of problem it has to
// handle:
// - a 3D channel with hanging nodes (the upstream half refined once more: local smoothing with
//   refinement edges), a traction-free outflow (phi = 0 there: Dirichlet level constraints),
//   an inflow and no-slip walls;
// - the Womersley pipe slice: a curved wall (mapping of degree 2 on every level), periodic
//   along the axis (periodic level constraints, which deal.II's transfer does not handle by
//   itself) and no open boundary (the singular problem, solved without pinning a DoF);
// - a fully periodic box of one coarse cell (the smallest, singular coarse levels).
// Both preconditioners solve the same CG to 1e-12, so after a few steps the velocity and the
// pressure must agree to 1e-8 of their size. The multigrid's iterations per step must stay
// small and nearly flat when the pipe is refined (refinements 2 and 3), where AMG's grow
// (measured on one rank: 14 and 17.25 iterations per step, AMG 2 and 38.75; AMG is a direct
// solve on the smaller mesh).
#include <valvefsi/core/problem.h>

#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/distributed/tria.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tests.h"

using namespace valvefsi;

namespace
{
  struct State
  {
    dealii::TrilinosWrappers::MPI::Vector u, p;
    unsigned int                          max_iterations = 0, total_iterations = 0, steps = 0;
  };

  std::string
  channel()
  {
    return "subsection mesh\n set type = hyper rectangle\n set lower corner = 0, 0, 0\n"
           " set upper corner = 2, 1, 1\n set subdivisions = 4, 2, 2\n"
           " set initial refinement = 1\nend\n"
           "set kinematic viscosity = 0.02\n"
           "subsection time stepping\n set time step = 0.01\n set end time = 0.06\nend\n"
           "subsection boundary conditions\n set no slip = 2, 3, 4, 5\n"
           " set traction free = 1\n subsection velocity 1\n  set boundary ids = 0\n"
           "  set function = 16*y*(1-y)*z*(1-z)*t/(t+0.02); 0; 0\n end\nend\n";
  }

  std::string
  pipe(const unsigned int refinement)
  {
    return "set kinematic viscosity = 0.0436332313\nset mapping degree = 2\n"
           "subsection mesh\n set type = pipe\n set radius = 1\n set length = 0.25\n"
           " set axial cells = 1\n set initial refinement = " +
           std::to_string(refinement) +
           "\nend\n"
           "subsection time stepping\n set time step = 0.01\n set end time = 0.04\nend\n"
           "subsection boundary conditions\n set periodic = 1 : 2 : x\n set no slip = 0\nend\n"
           "subsection exact solution\n set built-in = womersley\n set radius = 1\n"
           " set amplitude = 6.283185307\n set angular frequency = 6.283185307\nend\n";
  }

  /// The ABC flow in a fully periodic box of one coarse cell: every level is singular and the
  /// coarse ones have 1 and 8 free DoFs (the Chebyshev eigenvalue estimate by CG broke down
  /// there on one rank, NaN, before the small levels got power iteration)
  std::string
  box()
  {
    return "subsection mesh\n set type = hyper rectangle\n set lower corner = 0, 0, 0\n"
           " set upper corner = 6.283185307179586, 6.283185307179586, 6.283185307179586\n"
           " set initial refinement = 3\nend\n"
           "set kinematic viscosity = 0.01\n"
           "subsection time stepping\n set time step = 0.0125\n set end time = 0.05\n"
           " set convection = explicit\nend\n"
           "subsection boundary conditions\n set periodic = 0 : 1 : x ; 2 : 3 : y ; 4 : 5 : z\n"
           "end\n"
           "subsection exact solution\n"
           " set velocity = (sin(z)+cos(y))*exp(-nu*t); (sin(x)+cos(z))*exp(-nu*t); "
           "(sin(y)+cos(x))*exp(-nu*t)\n"
           " set pressure = -0.5*((sin(z)+cos(y))^2+(sin(x)+cos(z))^2+(sin(y)+cos(x))^2)"
           "*exp(-2*nu*t)\n"
           " set constants = nu = 0.01\nend\n";
  }

  State
  run(const std::string &scene, const std::string &preconditioner, const bool refine_half)
  {
    dealii::ParameterHandler prm;
    declare_global_parameters(prm);
    ModuleParameters::declare_all(prm);
    std::ostringstream s;
    s << "set dimension = 3\nset problem = fluid\nsubsection fluid\n"
      << scene << "subsection linear solvers\n set momentum preconditioner = jacobi\n"
      << " set momentum tolerance = 1e-13\n set pressure tolerance = 1e-12\n"
      << " set pressure preconditioner = " << preconditioner << "\nend\nend\n";
    prm.parse_input_from_string(s.str());
    const auto             parameters = fluid::parse_fluid_parameters(prm, 3);
    fluid::NavierStokes<3> solver(parameters, MPI_COMM_WORLD);
    solver.make_grid();
    if (refine_half)
      solver.adapt_mesh([](dealii::parallel::distributed::Triangulation<3> &tria) {
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned() && cell->center()[0] < 1)
            cell->set_refine_flag();
      });
    solver.setup_and_initialize();
    State r;
    while (solver.time() < parameters.time.end_time - 1e-9)
      {
        const auto stats = solver.advance();
        r.max_iterations = std::max(r.max_iterations, stats.pressure_iterations);
        r.total_iterations += stats.pressure_iterations;
        ++r.steps;
      }
    r.u.reinit(solver.velocity_dof_handler().locally_owned_dofs(), MPI_COMM_WORLD);
    r.p.reinit(solver.pressure_dof_handler().locally_owned_dofs(), MPI_COMM_WORLD);
    r.u = solver.velocity();
    r.p = solver.pressure();
    return r;
  }

  void
  compare(const std::string &name, const State &mg, const State &amg)
  {
    auto du = mg.u, dp = mg.p;
    du -= amg.u;
    dp -= amg.p;
    // the pressure against its own size or the dynamic pressure |u|^2 (the pipe's exact
    // pressure is zero: the flow is driven by a body force)
    const double u2 = amg.u.linfty_norm() * amg.u.linfty_norm();
    const double eu = du.linfty_norm() / amg.u.linfty_norm();
    const double ep = dp.linfty_norm() / std::max(amg.p.linfty_norm(), u2);
    dealii::deallog << name << ": max |u| " << std::setprecision(5) << amg.u.linfty_norm()
                    << "; multigrid vs amg: velocity " << (eu < 1e-8 ? "equal" : "DIFFERENT")
                    << ", pressure " << (ep < 1e-8 ? "equal" : "DIFFERENT")
                    << " (to 1e-8 of max(|u|^2, |p|))" << std::endl;
    VALVEFSI_CHECK(eu < 1e-8, name + ": multigrid and AMG velocities agree");
    VALVEFSI_CHECK(ep < 1e-8, name + ": multigrid and AMG pressures agree");
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  {
    const State mg  = run(channel(), "multigrid", true);
    const State amg = run(channel(), "amg", true);
    compare("channel with hanging nodes and an outflow", mg, amg);
    dealii::deallog << "  multigrid: at most 12 CG iterations per step: "
                    << (mg.max_iterations <= 12 ? "yes" : "no") << std::endl;
    VALVEFSI_CHECK(mg.max_iterations <= 12, "multigrid iterations bounded on the channel");
  }
  {
    const State mg2  = run(pipe(2), "multigrid", false);
    const State amg2 = run(pipe(2), "amg", false);
    compare("periodic pipe, refinement 2", mg2, amg2);
    const State mg3  = run(pipe(3), "multigrid", false);
    const State amg3 = run(pipe(3), "amg", false);
    compare("periodic pipe, refinement 3", mg3, amg3);
    const double per_step2 = double(mg2.total_iterations) / mg2.steps;
    const double per_step3 = double(mg3.total_iterations) / mg3.steps;
    const double amg3_per  = double(amg3.total_iterations) / amg3.steps;
    dealii::deallog
      << "  multigrid: at most 20 CG iterations per step (to 1e-12) at both refinements: "
      << (std::max(mg2.max_iterations, mg3.max_iterations) <= 20 ? "yes" : "no")
      << "; refinement 3 needs at most 1.3 times the iterations of refinement 2: "
      << (per_step3 <= 1.3 * per_step2 ? "yes" : "no")
      << "; fewer than AMG at refinement 3: " << (per_step3 < amg3_per ? "yes" : "no") << std::endl;
    VALVEFSI_CHECK(std::max(mg2.max_iterations, mg3.max_iterations) <= 20,
                   "multigrid iterations bounded on the pipe");
    VALVEFSI_CHECK(per_step3 <= 1.3 * per_step2, "multigrid iterations nearly flat");
    VALVEFSI_CHECK(per_step3 < amg3_per, "multigrid needs fewer iterations than AMG");
  }
  {
    const State mg  = run(box(), "multigrid", false);
    const State amg = run(box(), "amg", false);
    compare("periodic box of one coarse cell", mg, amg);
  }
}
