// The fluid step opened for coupling (prepare_step / solve_step / accept_step):
// 1. a ForcingTerm adding f gives the solution of the parsed body force f, to round-off
//    (channel flow driven by a volume force, periodic in x, no-slip walls);
// 2. solve_step() called twice from the same prepared state gives the same trial level bit for
//    bit, and save_state/restore_state return the solver to a state exactly;
// 3. a run stopped at a checkpoint and continued from it gives the monitors of the run without a
//    stop: bitwise when the checkpoint falls on a preconditioner rebuild (step 10, ILU rebuilt
//    every 10 steps), within the solver tolerances otherwise (step 7); DFG 2D channel with the
//    cylinder (curved boundary, parabolic inflow, outflow), Re 20.
// Runs serially and on two ranks with the same output.
#include <valvefsi/core/problem.h>

#include <valvefsi/fluid/forcing.h>
#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "tests.h"

using namespace valvefsi;

namespace
{
  fluid::FluidParameters
  parse(const std::string &fluid_subsection)
  {
    dealii::ParameterHandler prm;
    declare_global_parameters(prm);
    ModuleParameters::declare_all(prm);
    prm.parse_input_from_string("set dimension = 2\nset problem = fluid\nsubsection fluid\n" +
                                fluid_subsection + "end\n");
    return fluid::parse_fluid_parameters(prm, 2);
  }

  const std::string channel =
    "set kinematic viscosity = 0.05\n"
    "subsection mesh\n set lower corner = 0, 0\n set upper corner = 2, 1\n"
    " set subdivisions = 2, 1\n set initial refinement = 3\nend\n"
    "subsection time stepping\n set time step = 0.02\n set end time = 1\nend\n"
    "subsection boundary conditions\n set periodic = 0 : 1 : x\n set no slip = 2, 3\nend\n";

  const std::string dfg =
    "set kinematic viscosity = 1e-3\n"
    "subsection mesh\n set type = channel with cylinder\n set initial refinement = 1\nend\n"
    "subsection time stepping\n set time step = 0.05\n set end time = 10\nend\n"
    "subsection boundary conditions\n set no slip = 2, 3\n set traction free = 1\n"
    " subsection velocity 1\n  set boundary ids = 0\n  set function = 4*Um*y*(H-y)/H^2; 0\n"
    "  set constants = Um = 0.3, H = 0.41\n end\nend\n"
    "subsection monitors\n set force boundaries = 2\nend\n";

  /// max |a - b| over all entries, and max |a|
  std::pair<double, double>
  difference(const dealii::TrilinosWrappers::MPI::Vector &a,
             const dealii::TrilinosWrappers::MPI::Vector &b)
  {
    dealii::TrilinosWrappers::MPI::Vector d(a.locally_owned_elements(), MPI_COMM_WORLD),
      x(a.locally_owned_elements(), MPI_COMM_WORLD);
    d = a;
    x = b;
    d -= x;
    x = a;
    return {d.linfty_norm(), x.linfty_norm()};
  }

  // -------------------------------------------------------------------------------- 1
  void
  forcing_equals_body_force()
  {
    const std::string force = "1 + 0.5*sin(pi*x)*y; 0.2*cos(pi*x)*sin(pi*y)*t";
    auto parsed = parse(channel + "subsection body force\n set function = " + force + "\nend\n");
    auto plain  = parse(channel);

    fluid::NavierStokes<2> a(parsed, MPI_COMM_WORLD), b(plain, MPI_COMM_WORLD);
    for (auto *s : {&a, &b})
      {
        s->make_grid();
        s->setup_and_initialize();
      }
    dealii::FunctionParser<2> f(2);
    f.initialize("x,y,t", force, {{"pi", M_PI}}, true);
    fluid::VolumeForcing<2> forcing(f);
    b.add_forcing_term(forcing);

    for (unsigned int n = 0; n < 25; ++n)
      {
        a.advance();
        b.advance();
      }
    const auto [du, umax] = difference(a.velocity(), b.velocity());
    const auto [dp, pmax] = difference(a.pressure(), b.pressure());
    dealii::deallog << "forcing term vs parsed body force, 25 steps: max|u| "
                    << std::setprecision(4) << umax << ", max|p| " << pmax
                    << "; relative differences "
                    << (du / umax < 1e-12 ? "below 1e-12" : "ABOVE 1e-12") << " (u), "
                    << (dp / pmax < 1e-12 ? "below 1e-12" : "ABOVE 1e-12") << " (p)" << std::endl;
    VALVEFSI_CHECK(umax > 0.1, "the volume force drives the flow");
    VALVEFSI_CHECK(du <= 1e-12 * umax && dp <= 1e-12 * pmax,
                   "a ForcingTerm adding f gives the solution of the body force f");
  }

  // -------------------------------------------------------------------------------- 2
  void
  repeated_solve_is_identical()
  {
    auto                   parameters = parse(dfg);
    fluid::NavierStokes<2> s(parameters, MPI_COMM_WORLD);
    s.make_grid();
    s.setup_and_initialize();
    for (unsigned int n = 0; n < 5; ++n)
      s.advance();
    const auto before = s.save_state();

    s.prepare_step();
    const auto first      = s.solve_step();
    const auto u1         = s.trial_velocity();
    const auto p1         = s.trial_pressure();
    const auto second     = s.solve_step();
    const auto [du, umax] = difference(u1, s.trial_velocity());
    const auto [dp, pmax] = difference(p1, s.trial_pressure());
    dealii::deallog << "two solve_step() from one prepared state: max |du| = " << du
                    << ", max |dp| = " << dp << ", GMRES iterations " << first.momentum_iterations
                    << " and " << second.momentum_iterations << std::endl;
    VALVEFSI_CHECK(du == 0 && dp == 0, "solve_step is repeatable");
    const auto [dn, un] = difference(before.u_n, s.velocity());
    VALVEFSI_CHECK(dn == 0 && s.step_number() == 5, "solve_step commits nothing");
    s.accept_step();
    VALVEFSI_CHECK(s.step_number() == 6, "accept_step commits the step");

    // roll back to the saved state and take the step again
    const auto u6 = s.velocity();
    s.restore_state(before);
    s.advance();
    const auto [dr, ur] = difference(u6, s.velocity());
    dealii::deallog << "step 6 again after restore_state: max |du| = " << dr << std::endl;
    VALVEFSI_CHECK(dr == 0, "restore_state returns to the saved state");
  }

  // -------------------------------------------------------------------------------- 3
  struct Row
  {
    double       drag, lift, energy;
    unsigned int iterations;
  };

  Row
  row(const fluid::NavierStokes<2> &s, unsigned int iterations)
  {
    const auto q = s.compute_quantities();
    return {q.force[0], q.force[1], q.kinetic_energy, iterations};
  }

  void
  restart(const unsigned int stop, const unsigned int total)
  {
    auto              parameters = parse(dfg);
    const std::string prefix     = "checkpoint_" + std::to_string(stop);
    std::vector<Row>  straight, resumed;
    {
      fluid::NavierStokes<2> s(parameters, MPI_COMM_WORLD);
      s.make_grid();
      s.setup_and_initialize();
      while (s.step_number() < total)
        {
          const auto stats = s.advance();
          straight.push_back(row(s, stats.momentum_iterations));
          if (s.step_number() == stop)
            s.save_checkpoint(prefix);
        }
    }
    {
      fluid::NavierStokes<2> s(parameters, MPI_COMM_WORLD);
      s.load_checkpoint(prefix);
      VALVEFSI_CHECK(s.step_number() == stop, "the checkpoint restores the step number");
      while (s.step_number() < total)
        {
          const auto stats = s.advance();
          resumed.push_back(row(s, stats.momentum_iterations));
        }
    }
    double worst           = 0;
    bool   same_iterations = true;
    for (unsigned int i = 0; i < resumed.size(); ++i)
      {
        const Row &a = straight[stop + i], &b = resumed[i];
        worst           = std::max({worst,
                                    std::abs(a.drag - b.drag) / std::abs(a.drag),
                                    std::abs(a.lift - b.lift) / std::abs(a.drag),
                                    std::abs(a.energy - b.energy) / a.energy});
        same_iterations = same_iterations && a.iterations == b.iterations;
      }
    dealii::deallog << "checkpoint at step " << stop << ", continued to step " << total << ": drag "
                    << std::setprecision(8) << resumed.back().drag << " (run without a stop "
                    << straight.back().drag << "); largest relative "
                    << "difference of drag, lift, energy "
                    << (worst == 0     ? std::string("0 (bitwise)")
                        : worst < 1e-7 ? std::string("below 1e-7")
                                       : std::string("ABOVE 1e-7"))
                    << (same_iterations ? ", same GMRES iterations" : "") << std::endl;
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::cout << "restart at step " << stop << ": largest relative difference " << worst
                << std::endl;
    if (stop % parameters.solver.preconditioner_rebuild_interval == 0)
      VALVEFSI_CHECK(worst == 0, "a restart on a preconditioner rebuild is bitwise");
    else
      VALVEFSI_CHECK(worst < 1e-7, "a restart elsewhere agrees within the solver tolerances");

    // a missing checkpoint is an input error that names the file
    fluid::NavierStokes<2> s(parameters, MPI_COMM_WORLD);
    try
      {
        s.load_checkpoint("no_such_checkpoint");
        VALVEFSI_CHECK(false, "loading a missing checkpoint fails");
      }
    catch (const std::exception &e)
      {
        if (stop == 10)
          dealii::deallog << "missing checkpoint: " << e.what() << std::endl;
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  // rank 0 writes the output; the others only compute
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    initlog();
  else
    dealii::deallog.depth_console(0);
  forcing_equals_body_force();
  repeated_solve_is_identical();
  restart(10, 20);
  restart(7, 20);
}
