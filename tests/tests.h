// Minimal test support in the style of deal.II's tests/tests.h (which is not installed).
#ifndef valvefsi_tests_tests_h
#define valvefsi_tests_tests_h

#include <deal.II/base/logstream.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>

namespace valvefsi_tests
{
  inline std::ofstream &
  logfile()
  {
    static std::ofstream file("output");
    return file;
  }
} // namespace valvefsi_tests

/// Attach deallog to the file "output" that the test harness compares; no timestamps.
inline void
initlog(const int precision = 8)
{
  dealii::deallog.attach(valvefsi_tests::logfile(), false);
  dealii::deallog.depth_console(0);
  dealii::deallog << std::setprecision(precision);
}

/**
 * A physical assertion: print a readable line and abort the test (non-zero exit) when it fails,
 * so that a regenerated .output file cannot hide a loss of accuracy.
 */
#define VALVEFSI_CHECK(condition, what)                                              \
  do                                                                                 \
    {                                                                                \
      if (!(condition))                                                              \
        {                                                                            \
          std::cerr << "CHECK FAILED: " << what << " (" #condition ")" << std::endl; \
          dealii::deallog << "CHECK FAILED: " << what << std::endl;                  \
          std::exit(1);                                                              \
        }                                                                            \
  } while (false)

#endif
