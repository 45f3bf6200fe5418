// A scene's driver: what `valvefsi scene.prm` builds and runs.
#ifndef valvefsi_core_problem_h
#define valvefsi_core_problem_h

#include <valvefsi/core/registry.h>

#include <functional>
#include <map>
#include <ostream>
#include <string>

namespace valvefsi
{
  /// Everything a problem needs to know about the run besides its parameters.
  struct RunContext
  {
    std::string   parameter_file;
    std::string   scene_name;
    std::string   output_directory;
    unsigned int  dimension    = 3;
    bool          test_mode    = false; // deterministic screen output: no timings, no paths
    bool          timer_output = true;
    bool          is_root      = true; // MPI rank 0
    unsigned int  n_ranks      = 1;
    std::ostream *screen       = nullptr;
  };

  /**
   * A problem (statics of a shell, a fluid run, an FSI run ...) is registered by name and selected
   * with `set problem = ...`. Its constructor reads and checks all of its parameters and builds
   * the modules the scene uses, writing nothing; run() computes and writes the outputs.
   */
  class Problem
  {
  public:
    virtual ~Problem() = default;
    virtual void
    run(const RunContext &context) = 0;
    static void
    declare_parameters(dealii::ParameterHandler &)
    {}
  };

  using ProblemRegistry = Registry<Problem>;

  /**
   * Modules declare their parameter subsections here (one registration per module) so that
   * every scene file can be checked against, and --print-parameters lists, all of them.
   */
  class ModuleParameters
  {
  public:
    static bool
    add(const std::string &module, std::function<void(dealii::ParameterHandler &)> f);
    static void
    declare_all(dealii::ParameterHandler &prm);

  private:
    static std::map<std::string, std::function<void(dealii::ParameterHandler &)>> &
    list();
  };

  /// Directory of the parameter file being read; relative input file names refer to it.
  const std::string &
  scene_directory();
  void
  set_scene_directory(const std::string &directory);

  /// @p file as given if absolute, else relative to @p directory (default: the scene's).
  std::string
  relative_to(const std::string &directory, const std::string &file);
  inline std::string
  scene_file(const std::string &file)
  {
    return relative_to(scene_directory(), file);
  }

  /// Top-level entries: dimension, problem, output directory, test mode, timer output.
  void
  declare_global_parameters(dealii::ParameterHandler &prm);
} // namespace valvefsi

#define VALVEFSI_REGISTER_PROBLEM(classname, name, description) \
  VALVEFSI_REGISTER(::valvefsi::Problem, classname, name, description)

#endif
