// Shared by the tests that run the valvefsi executable on scenes they write (restarts, bad
// input): read a file, replace a line of a scene text, run a scene and return its exit status.
#ifndef valvefsi_tests_scene_tools_h
#define valvefsi_tests_scene_tools_h

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests.h"
#include <sys/wait.h>

namespace valvefsi_tests
{
  inline std::string
  read(const std::string &file)
  {
    std::ifstream      in(file);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// Replaces the first @p from in @p text; the test fails if there is none.
  inline void
  replace(std::string &text, const std::string &from, const std::string &to)
  {
    const auto pos = text.find(from);
    VALVEFSI_CHECK(pos != std::string::npos, "the scene has no '" << from << "'");
    text.replace(pos, from.size(), to);
  }

  /// Writes @p text to <name>.prm, runs the executable on it (screen output into <name>.log),
  /// with @p launcher in front (e.g. "mpirun -np 2 "), and returns the exit status.
  inline int
  run_scene(const std::string &name, const std::string &text, const std::string &launcher = "")
  {
    std::ofstream(name + ".prm") << text;
    const std::string command =
      launcher + std::string(VALVEFSI_EXECUTABLE) + " " + name + ".prm > " + name + ".log 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  /// Runs a restart-test scene: @p scene with the placeholders OUTPUT, END and CHECKPOINT
  /// replaced by the output directory, the end time and the checkpoint lines.
  inline int
  run_restart_scene(const std::string &name,
                    std::string        scene,
                    const std::string &output,
                    const std::string &end,
                    const std::string &checkpoint)
  {
    replace(scene, "OUTPUT", output);
    replace(scene, "END", end);
    replace(scene, "CHECKPOINT", checkpoint);
    return run_scene(name, scene);
  }

  /// True if monitor.csv and solver_log.csv in directory @p stopped (a run stopped at
  /// @p stop and continued) equal those in @p full byte for byte and monitor.csv has
  /// @p rows data rows; prints the comparison.
  inline bool
  restart_matches(const std::string &full,
                  const std::string &stopped,
                  const std::string &stop,
                  const std::string &end,
                  const long         rows)
  {
    const auto monitor_full = read(full + "/monitor.csv"), monitor = read(stopped + "/monitor.csv");
    const auto log_full = read(full + "/solver_log.csv"), log = read(stopped + "/solver_log.csv");
    const long n = std::count(monitor_full.begin(), monitor_full.end(), '\n') - 1;
    dealii::deallog << "stopped at " << stop << ", continued to t = " << end << ": monitor.csv "
                    << (monitor == monitor_full ? "equals" : "differs from")
                    << " the run without a stop (" << n << " rows), solver_log.csv "
                    << (log == log_full ? "equal" : "differs") << std::endl;
    return n == rows && monitor == monitor_full && log == log_full;
  }

  /// Runs the scene @p text (as <name>.prm, output directory 'bad_output') that must be refused
  /// as bad input: prints @p what, the exit status and the first error line, and checks exit
  /// status 2 and that nothing was written.
  inline void
  expect_bad_input(const std::string &what, const std::string &text, const std::string &name)
  {
    std::filesystem::remove_all("bad_output");
    const int          status = run_scene(name, text);
    std::string        message;
    std::istringstream log(read(name + ".log"));
    for (std::string line; std::getline(log, line);)
      if (line.find("error") != std::string::npos)
        {
          message = line;
          break;
        }
    dealii::deallog << what << ": exit " << status << ": " << message.substr(0, 170) << std::endl;
    VALVEFSI_CHECK(status == 2, what << ": exit status " << status << ", expected 2");
    VALVEFSI_CHECK(!std::filesystem::exists("bad_output"), what << ": output was written");
  }
} // namespace valvefsi_tests

#endif
