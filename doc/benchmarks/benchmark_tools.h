// Shared by the benchmark programs: read a scene file and change some of its parameters.
#ifndef valvefsi_benchmark_tools_h
#define valvefsi_benchmark_tools_h

#include <valvefsi/core/problem.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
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
} // namespace valvefsi_benchmarks

#endif
