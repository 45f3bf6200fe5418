// Shell dynamics benchmark program: the manufactured dynamic cantilever of thesis 3.2.5
// (parameters/shell/dynamic_cantilever.prm), tip error against the exact solution
// W = a x^2 cos(eta t) over the last of three excited periods, as a function of the time step
// (fixed mesh) and of the mesh (fixed small time step), with wall times.
//
//   build/dynamics_benchmarks <repository root> [output.md] [dt-only]
#include <valvefsi/core/csv.h>
#include <valvefsi/core/problem.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "benchmark_tools.h"

using namespace valvefsi;

namespace
{
  using valvefsi_benchmarks::exact_string;
  using valvefsi_benchmarks::Override;

  constexpr double a = 0.5, eta = 1.9;

  struct Run
  {
    double              error = 0, seconds = 0;
    std::vector<double> t, w; // tip uz over the last period
  };

  Run
  run(const std::string &scene, const std::vector<Override> &overrides, const std::string &dir)
  {
    dealii::ParameterHandler prm;
    auto                     all = overrides;
    // the scene's own 2 % check would stop the coarse runs; the error is computed here
    all.push_back(Override{"time integration/checks", "exact displacement", ""});
    valvefsi_benchmarks::read_scene(prm, scene, all);
    Run        r;
    const auto start = std::chrono::steady_clock::now();
    valvefsi_benchmarks::run_quietly(prm, "dynamic_cantilever", dir);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // tip uz column of monitor.csv
    const auto   table  = read_csv_table(dir + "/monitor.csv");
    const auto  &time   = table.at("time");
    const auto  &tip    = table.at("tip_uz");
    const double period = 2 * M_PI / eta, t0 = 2 * period;
    double       max_exact = 0;
    for (unsigned int k = 0; k < time.size(); ++k)
      {
        if (time[k] < t0 - 1e-9)
          continue;
        const double exact = a * std::cos(eta * time[k]);
        r.error            = std::max(r.error, std::abs(tip[k] - exact));
        max_exact          = std::max(max_exact, std::abs(exact));
        r.t.push_back(time[k]);
        r.w.push_back(tip[k]);
      }
    r.error /= max_exact;
    return r;
  }

  std::string
  sci(const double v)
  {
    std::ostringstream s;
    s << std::scientific << std::setprecision(2) << v;
    return s.str();
  }
} // namespace

int
main(int argc, char **argv)
{
  if (argc < 2)
    {
      std::cerr << "usage: dynamics_benchmarks <repository root> [output.md]\n";
      return 1;
    }
  const std::string  scene  = std::string(argv[1]) + "/parameters/shell/dynamic_cantilever.prm";
  const double       period = 2 * M_PI / eta;
  std::ostringstream md;
  md << "# Dynamic cantilever (thesis 3.2.5): tip error over the last of three periods\n\n"
     << "Exact W(1, t) = 0.5 cos(1.9 t); error = max |w_tip - W| / 0.5 for 2T <= t <= 3T.\n\n";
  std::cout << md.str() << std::flush;
  const std::vector<int> per_period = {25, 50, 100, 200, 400};
  // the time-step table for one scheme (Newmark's trapezoidal rule or generalized-alpha)
  auto dt_table = [&](const std::string           &title,
                      const std::vector<Override> &scheme,
                      const std::string           &tag) {
    std::ostringstream head;
    head << "## Time step (mesh 40 x 4), " << title << "\n\n"
         << "| steps per period | dt | error vs exact | rate | change of w(1, 3T) to dt/2 | rate | "
            "wall (s) |\n"
         << "|---|---|---|---|---|---|---|\n";
    md << head.str();
    std::cout << head.str() << std::flush;
    std::vector<Run> runs;
    for (const int n : per_period)
      {
        const double          dt = period / n;
        std::vector<Override> o  = {Override{"time integration", "time step", exact_string(dt)},
                                    Override{"time integration",
                                            "end time",
                                            exact_string(3 * period)},
                                    Override{"time integration", "output interval", "0"}};
        o.insert(o.end(), scheme.begin(), scheme.end());
        runs.push_back(run(scene, o, "output/dynamics_benchmark/" + tag + std::to_string(n)));
      }
    for (unsigned int k = 0; k < runs.size(); ++k)
      {
        std::ostringstream row;
        row << "| " << per_period[k] << " | " << sci(period / per_period[k]) << " | "
            << sci(runs[k].error) << " | ";
        if (k > 0)
          row << std::fixed << std::setprecision(2) << std::log2(runs[k - 1].error / runs[k].error);
        row << " | ";
        // self-convergence: change of the tip value at t = 3T when dt is halved
        double diff = -1;
        if (k + 1 < runs.size())
          {
            diff = std::abs(runs[k].w.back() - runs[k + 1].w.back()) / a;
            row << sci(diff);
          }
        row << " | ";
        if (k > 0 && k + 1 < runs.size())
          {
            const double prev = std::abs(runs[k - 1].w.back() - runs[k].w.back()) / a;
            row << std::fixed << std::setprecision(2) << std::log2(prev / diff);
          }
        row << " | " << std::fixed << std::setprecision(1) << runs[k].seconds << " |\n";
        md << row.str();
        std::cout << row.str() << std::flush;
      }
    md << "\n";
    std::cout << "\n";
  };
  dt_table("Newmark beta = 1/4, gamma = 1/2", {}, "dt");
  dt_table("generalized-alpha, spectral radius 0.8",
           {Override{"time integration", "scheme", "generalized-alpha"},
            Override{"time integration", "spectral radius", "0.8"}},
           "ga");

  if (argc > 3 && std::string(argv[3]) == "dt-only")
    {
      if (argc > 2)
        std::ofstream(argv[2]) << md.str();
      return 0;
    }
  std::ostringstream mesh;
  mesh
    << "\n## Mesh (dt = T/200)\n\n| mesh | error vs exact | rate | wall (s) |\n|---|---|---|---|\n";
  std::cout << mesh.str() << std::flush;
  md << mesh.str();
  double last = 0;
  for (const int nx : {10, 20, 40, 80})
    {
      const int          ny = std::max(1, nx / 10);
      const Run          r  = run(scene,
                        {Override{"shell/mesh/rectangle", "subdivisions x", std::to_string(nx)},
                                   Override{"shell/mesh/rectangle", "subdivisions y", std::to_string(ny)},
                                   Override{"time integration", "time step", exact_string(period / 200)},
                                   Override{"time integration", "end time", exact_string(3 * period)},
                                   Override{"time integration", "output interval", "0"}},
                        "output/dynamics_benchmark/mesh" + std::to_string(nx));
      std::ostringstream row;
      row << "| " << nx << " x " << ny << " | " << sci(r.error) << " | ";
      if (last > 0)
        row << std::fixed << std::setprecision(2) << std::log2(last / r.error);
      row << " | " << std::fixed << std::setprecision(1) << r.seconds << " |\n";
      last = r.error;
      md << row.str();
      std::cout << row.str() << std::flush;
    }
  if (argc > 2)
    std::ofstream(argv[2]) << md.str();
  return 0;
}
