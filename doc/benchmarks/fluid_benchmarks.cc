// Fluid benchmark program: work-precision tables (error against wall time) of the Navier-Stokes
// solver, and a time-step stability sweep. Reads the scenes of parameters/fluid and overrides
// resolution and time step; runs on as many MPI ranks as it is started with (strong scaling:
// run it with mpirun -np 1 and -np 2 and compare the wall times).
//
//   [mpirun -np N] build/fluid_benchmarks <repository root> [output.md] [all]
//
// Without 'all' the DFG 2D-1 table stops at 2 refinements (about 2 minutes in all).
#include <valvefsi/core/problem.h>

#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "benchmark_tools.h"

using namespace valvefsi;

namespace
{
  using valvefsi_benchmarks::Override;

  struct Run
  {
    dealii::types::global_dof_index dofs    = 0;
    unsigned int                    steps   = 0;
    double                          seconds = 0;
    fluid::FlowQuantities<2>        q;
    bool                            failed = false;
    std::string                     failure;
    std::vector<double>             dp;
  };

  Run
  run(const std::string &scene, const std::vector<Override> &overrides, const bool steady = false)
  {
    dealii::ParameterHandler prm;
    valvefsi_benchmarks::read_scene(prm, scene, overrides);
    const auto parameters = fluid::parse_fluid_parameters(prm, 2);
    Run        r;
    const auto start = std::chrono::steady_clock::now();
    try
      {
        fluid::NavierStokes<2> solver(parameters, MPI_COMM_WORLD);
        solver.make_grid();
        solver.setup_and_initialize();
        r.dofs = solver.n_velocity_dofs() + solver.n_pressure_dofs();
        while (solver.time() < parameters.time.end_time - 1e-9 * parameters.time.time_step)
          {
            solver.advance();
            if (steady && solver.relative_change() < parameters.time.steady_tolerance)
              break;
          }
        r.steps = solver.step_number();
        r.q     = solver.compute_quantities();
        if (!parameters.monitors.pressure_points.empty())
          {
            std::vector<dealii::Point<2>> points;
            for (const auto &x : parameters.monitors.pressure_points)
              points.emplace_back(x[0], x[1]);
            const auto v = solver.point_values(points);
            r.dp.push_back(v[0][2] - v[1][2]);
          }
      }
    catch (const std::exception &e)
      {
        r.failed  = true;
        r.failure = e.what();
      }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }

  /// Everything goes to the Markdown table and, as it comes, to the screen.
  struct Tee
  {
    explicit Tee(const bool print)
      : print(print)
    {}
    std::ostringstream all;
    bool               print;
    template <typename T>
    Tee &
    operator<<(const T &x)
    {
      all << x;
      if (print)
        std::cout << x << std::flush;
      return *this;
    }
    std::string
    str() const
    {
      return all.str();
    }
  };

  std::string
  sci(const double v, const int digits = 3)
  {
    std::ostringstream s;
    s << std::scientific << std::setprecision(digits - 1) << v;
    return s.str();
  }
  std::string
  fix(const double v, const int digits = 2)
  {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  if (argc < 2)
    {
      if (root)
        std::cerr << "usage: fluid_benchmarks <repository root> [output.md] [all]\n";
      return 1;
    }
  const std::string  repo = argv[1];
  const bool         all  = argc > 3 && std::string(argv[3]) == "all";
  Tee                md(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0);
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  md << "MPI ranks: " << ranks << "\n\n";

  // ---------------------------------------------------------------- Taylor-Green, space
  const std::string tg = repo + "/parameters/fluid/taylor_green_2d.prm";
  md << "### Taylor-Green vortex (2D, periodic, nu = 0.1, T = 0.2, dt = 0.002): space\n\n"
     << "| cells | DoFs | steps | wall [s] | velocity L2 error | order | pressure L2 error | "
        "order |\n|---|---|---|---|---|---|---|---|\n";
  double pu = 0, pp = 0;
  for (const unsigned int r : {3u, 4u, 5u, 6u})
    {
      const auto res = run(tg,
                           {{{"fluid/mesh", "initial refinement", std::to_string(r)}},
                            {{"fluid/time stepping", "time step", "0.002"}},
                            {{"fluid/time stepping", "end time", "0.2"}}});
      md << "| " << (1u << r) << "^2 | " << res.dofs << " | " << res.steps << " | "
         << fix(res.seconds) << " | " << sci(res.q.velocity_error) << " | "
         << (pu > 0 ? fix(std::log2(pu / res.q.velocity_error)) : "") << " | "
         << sci(res.q.pressure_error) << " | "
         << (pp > 0 ? fix(std::log2(pp / res.q.pressure_error)) : "") << " |\n";
      pu = res.q.velocity_error;
      pp = res.q.pressure_error;
    }

  // ---------------------------------------------------------------- Taylor-Green, time
  md << "\n### Taylor-Green vortex: time (64^2 cells, T = 1)\n\n"
     << "| scheme | dt | steps | wall [s] | velocity L2 error | order | pressure L2 error | "
        "order |\n|---|---|---|---|---|---|---|---|\n";
  for (const std::string scheme : {"bdf1", "bdf2"})
    {
      pu = pp = 0;
      for (const double dt : {0.2, 0.1, 0.05, 0.025, 0.0125})
        {
          const auto res = run(tg,
                               {{{"fluid/mesh", "initial refinement", "6"}},
                                {{"fluid/time stepping", "scheme", scheme}},
                                {{"fluid/time stepping", "time step", fix(dt, 4)}},
                                {{"fluid/time stepping", "end time", "1"}}});
          md << "| " << scheme << " | " << dt << " | " << res.steps << " | " << fix(res.seconds)
             << " | " << sci(res.q.velocity_error) << " | "
             << (pu > 0 ? fix(std::log2(pu / res.q.velocity_error)) : "") << " | "
             << sci(res.q.pressure_error) << " | "
             << (pp > 0 ? fix(std::log2(pp / res.q.pressure_error)) : "") << " |\n";
          pu = res.q.velocity_error;
          pp = res.q.pressure_error;
        }
    }
  // ---------------------------------------------------------------- DFG 2D-1
  const double cd_ref = 5.57953523384, cl_ref = 0.010618948146, dp_ref = 0.11752016697;
  md << "\n### DFG 2D-1 (Re 20), steady state by time marching (relative change < 1e-7)\n\n"
     << "References: c_D = 5.57953523384, c_L = 0.010618948146, dp = 0.11752016697 (John & "
        "Matthies 2001).\n\n"
     << "| refinements | DoFs | dt | steps | wall [s] | c_D | error | c_L | error | dp | error "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<unsigned int> levels = {1, 2};
  if (all)
    levels.push_back(3);
  for (const unsigned int r : levels)
    {
      const std::string dt    = r == 1 ? "0.05" : "0.02";
      const auto        res   = run(repo + "/parameters/fluid/dfg_2d_1.prm",
                           {{{"fluid/mesh", "initial refinement", std::to_string(r)}},
                                     {{"fluid/time stepping", "time step", dt}}},
                           true);
      const double      scale = 2.0 / (0.2 * 0.2 * 0.1);
      const double      cd = scale * res.q.force[0], cl = scale * res.q.force[1];
      md << "| " << r << " | " << res.dofs << " | " << dt << " | " << res.steps << " | "
         << fix(res.seconds, 1) << " | " << fix(cd, 6) << " | "
         << sci(std::abs(cd - cd_ref) / cd_ref) << " | " << fix(cl, 7) << " | "
         << sci(std::abs(cl - cl_ref) / cl_ref) << " | " << fix(res.dp[0], 6) << " | "
         << sci(std::abs(res.dp[0] - dp_ref) / dp_ref) << " |\n";
    }

  // ---------------------------------------------------------------- stability sweep
  // Taylor-Green at nu = 1e-3 (Re = 1000 on the vortex scale), 32^2 cells, T = 2: the largest
  // stable CFL of each scheme; 'blow-up' marks a NaN or a failed solve, 'inaccurate' an error
  // above 10x the finest time step's
  md << "\n### Stability: Taylor-Green at nu = 1e-3, 32^2 cells, T = 2\n\n"
     << "| scheme | dt | max CFL | velocity L2 error | status |\n|---|---|---|---|---|\n";
  for (const std::string scheme : {"bdf1", "bdf2"})
    {
      double reference = -1;
      for (const double dt : {0.01, 0.05, 0.1, 0.2, 0.25, 0.3, 0.4})
        {
          const auto res = run(tg,
                               {{{"fluid", "kinematic viscosity", "0.001"}},
                                {{"fluid/mesh", "initial refinement", "5"}},
                                {{"fluid/time stepping", "scheme", scheme}},
                                {{"fluid/time stepping", "time step", fix(dt, 3)}},
                                {{"fluid/time stepping", "end time", "2"}},
                                {{"fluid/exact solution", "constants", "nu = 0.001"}}});
          (void)res;
          if (reference < 0 && !res.failed)
            reference = res.q.velocity_error;
          const bool        bad    = res.failed || !std::isfinite(res.q.velocity_error);
          const std::string status = bad                                     ? "blow-up"
                                     : res.q.velocity_error > 10 * reference ? "inaccurate"
                                                                             : "stable";
          md << "| " << scheme << " | " << dt << " | "
             << (bad ? std::string("-") : fix(res.q.max_cfl)) << " | "
             << (bad ? std::string("-") : sci(res.q.velocity_error)) << " | " << status << " |\n";
        }
    }
  if (root)
    {
      if (argc > 2)
        std::ofstream(argv[2]) << md.str();
    }
}
