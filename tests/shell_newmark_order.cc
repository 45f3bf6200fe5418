// Order of the Newmark trapezoidal rule (beta = 1/4, gamma = 1/2) in time, free of spatial
// error: the cantilever of tests/shell_dynamic_cantilever.prm (20 x 2 mesh, variable modulus,
// the same load pattern) starts at rest and is loaded by the smooth pulse sin^4(eta t / 2) over
// one period T = 2 pi / eta; runs with 20, 40, 80 steps per period are compared with a run of
// 640 steps per period on the same mesh, so the difference is the time-integration error only.
// A smooth start leaves the high, undamped modes of the mesh unexcited (starting on the exact
// beam solution excites them through the spatial error, and their phase error is not in the
// asymptotic range: the dynamics benchmark shows that). The test asserts rates >= 1.85, for
// the trapezoidal rule and for generalized-alpha with spectral radius 0.8.
#include <valvefsi/core/csv.h>
#include <valvefsi/core/problem.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "../doc/benchmarks/benchmark_tools.h"
#include "tests.h"

using namespace valvefsi;
using valvefsi_benchmarks::exact_string;
using valvefsi_benchmarks::Override;

namespace
{
  const double eta = 1.9, period = 2. * M_PI / eta;

  /// tip uz at every step of one period with n steps per period
  std::vector<double>
  tip_history(const unsigned int n, const std::string &scheme)
  {
    dealii::ParameterHandler prm;
    const std::string        dir = "run_" + scheme + std::to_string(n);
    valvefsi_benchmarks::read_scene(
      prm,
      VALVEFSI_TESTS_DIR "/shell_dynamic_cantilever.prm",
      {Override{"", "output directory", dir},
       Override{"time integration", "scheme", scheme},
       Override{"time integration", "spectral radius", "0.8"},
       Override{"shell", "initial displacement", "0; 0; 0"},
       Override{"time integration", "load curve", "sin(0.95 * t)^4"},
       Override{"time integration", "time step", exact_string(period / n)},
       Override{"time integration", "end time", exact_string(period)},
       Override{"time integration", "progress every", "100000"},
       Override{"time integration/checks", "exact displacement", ""},
       Override{"time integration/checks", "energy tolerance", "0"}});
    valvefsi_benchmarks::run_quietly(prm, "newmark_order", dir);

    const auto table = read_csv_table(dir + "/monitor.csv");
    VALVEFSI_CHECK(table.count("tip_uz"), "monitor.csv has a tip_uz column");
    const std::vector<double> w = table.at("tip_uz");
    return w;
  }
  void
  order(const std::string &scheme)
  {
    const unsigned int        n_ref = 640;
    const std::vector<double> ref   = tip_history(n_ref, scheme);
    VALVEFSI_CHECK(ref.size() >= n_ref, "the reference run wrote every step");
    double w_max = 0.;
    for (const double w : ref)
      w_max = std::max(w_max, std::abs(w));
    dealii::deallog << "reference (640 steps per period): max |w_tip| = " << std::setprecision(3)
                    << w_max << std::endl;
    VALVEFSI_CHECK(w_max > 0.1, "the pulse deflects the tip");
    std::vector<double> errors;
    for (const unsigned int n : {20u, 40u, 80u})
      {
        const std::vector<double> w = tip_history(n, scheme);
        VALVEFSI_CHECK(w.size() + 1 >= n, "the run wrote every step");
        // rows: step 0 (if written) .. n; align from the end (t = T)
        double error = 0.;
        for (unsigned int k = 0; k < std::min<std::size_t>(w.size(), n); ++k)
          {
            const std::size_t i = w.size() - 1 - k, j = ref.size() - 1 - k * (n_ref / n);
            error = std::max(error, std::abs(w[i] - ref[j]));
          }
        errors.push_back(error / w_max);
        dealii::deallog << n
                        << " steps per period: max |w - w_ref| / max |w_ref| = " << std::scientific
                        << std::setprecision(2) << errors.back() << std::defaultfloat;
        if (errors.size() > 1)
          {
            const double rate = std::log2(errors[errors.size() - 2] / errors.back());
            dealii::deallog << ", rate " << std::fixed << std::setprecision(2) << rate
                            << std::defaultfloat;
            VALVEFSI_CHECK(rate >= 1.85, "second order in dt");
          }
        dealii::deallog << std::endl;
      }
  }
} // namespace

int
main()
{
  initlog();
  order("newmark");
  dealii::deallog << "generalized-alpha, spectral radius 0.8:" << std::endl;
  order("generalized-alpha");
  return 0;
}
