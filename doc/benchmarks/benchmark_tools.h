// Shared by the benchmark programs: read a scene file and change some of its parameters.
#ifndef valvefsi_benchmark_tools_h
#define valvefsi_benchmark_tools_h

#include <valvefsi/core/problem.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace valvefsi_benchmarks
{
  /// (subsection path "a/b/c", key, value)
  using Override = std::array<std::string, 3>;

  /// Declare every parameter, parse @p scene (relative files refer to its directory), then
  /// apply @p overrides in order.
  inline void
  read_scene(dealii::ParameterHandler    &prm,
             const std::string           &scene,
             const std::vector<Override> &overrides)
  {
    valvefsi::declare_global_parameters(prm);
    valvefsi::ModuleParameters::declare_all(prm);
    const auto slash = scene.find_last_of('/');
    valvefsi::set_scene_directory(slash == std::string::npos ? "." : scene.substr(0, slash));
    prm.parse_input(scene);
    for (const auto &o : overrides)
      {
        std::vector<std::string> path;
        std::stringstream        s(o[0]);
        for (std::string piece; std::getline(s, piece, '/');)
          path.push_back(piece);
        for (const auto &p : path)
          prm.enter_subsection(p);
        prm.set(o[1], o[2]);
        for (unsigned int i = 0; i < path.size(); ++i)
          prm.leave_subsection();
      }
  }
  /// A double as text that reads back to the same value (time steps given as overrides).
  inline std::string
  exact_string(const double v)
  {
    std::ostringstream s;
    s << std::setprecision(17) << v;
    return s.str();
  }

  /// Run the problem of @p prm in test mode, screen output discarded, outputs in @p directory.
  inline void
  run_quietly(dealii::ParameterHandler &prm,
              const std::string        &scene_name,
              const std::string        &directory)
  {
    std::filesystem::create_directories(directory);
    valvefsi::RunContext context;
    context.scene_name       = scene_name;
    context.output_directory = directory;
    context.test_mode        = true;
    context.timer_output     = false;
    std::ostringstream screen;
    context.screen = &screen;
    valvefsi::ProblemRegistry::instance().create(prm, "problem", false)->run(context);
  }
} // namespace valvefsi_benchmarks

#endif
