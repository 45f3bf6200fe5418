// The checks of the shell static problem in the syntax of every problem (core/checks.h):
// 'column : expected : tolerance' on the monitor.csv columns, with max() and min(); a failed
// check exits with 4; the retired 'final values' ('point : component : expected : tolerance')
// and unknown columns are refused with exit 2 before anything is computed, the first with the
// 'values' entry that means the same.
#include <string>

#include "scene_tools.h"

namespace
{
  using valvefsi_tests::read;
  using valvefsi_tests::replace;

  /// The scene shell_plate_linear with its checks line replaced by @p checks; runs it and
  /// prints the exit status and the lines of its log that contain @p what.
  void
  check(const std::string &name,
        const std::string &checks,
        const int          expected_status,
        const std::string &what)
  {
    std::string scene = read(std::string(VALVEFSI_TESTS_DIR) + "/shell_plate_linear.prm");
    replace(scene, "set values = centre_uz : 2.0245105e-4 : 0.005", checks);
    replace(scene, "set output directory = output_plate_linear", "set output directory = " + name);
    const int status = valvefsi_tests::run_scene(name, scene);
    VALVEFSI_CHECK(status == expected_status,
                   name << ": exit " << status << ", expected " << expected_status);
    std::istringstream log(read(name + ".log"));
    unsigned int       found = 0;
    for (std::string line; std::getline(log, line);)
      if (line.find(what) != std::string::npos)
        {
          dealii::deallog << name << ": exit " << status << ": " << line << std::endl;
          ++found;
        }
    VALVEFSI_CHECK(found > 0, name << ": no line with '" << what << "' in " << name << ".log");
  }
} // namespace

int
main()
{
  initlog();
  check("checks_max_min",
        "set values = max(centre_uz) : 2.0245105e-4 : 0.005 ; min(strain_energy) : 0 : 1e-7",
        0,
        "check ");
  check("checks_failed", "set values = centre_uz : 1 : 0.005", 4, "FAILED");
  check("checks_retired",
        "set final values = centre : uz : 2.0245105e-4 : 0.005",
        2,
        "set values = centre_uz : 2.0245105e-4 : 0.005");
  check("checks_retired_component",
        "set final values = centre : |u| : 2.0245105e-4 : 0.005",
        2,
        "has no monitor column");
  check("checks_unknown_column", "set values = centre_w : 1 : 0.1", 2, "no monitor column");
  check("checks_old_syntax", "set values = centre : uz : 1 : 0.1", 2, "must read");
  check("checks_strouhal", "set values = strouhal(centre_uz) : 1 : 0.1", 2, "time-dependent");
}
