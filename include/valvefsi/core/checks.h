// Accuracy checks of a scene on its monitor columns: the final value, the maximum or minimum
// over a time window, or the Strouhal number of an oscillating column, against an expected value
// with a tolerance. One syntax for every problem: 'column : expected : tolerance' with column
// optionally written 'max(column)', 'min(column)' or 'strouhal(column)'; an expected value
// written '>= b' or '<= b' is a bound, met within the (absolute) tolerance.
#ifndef valvefsi_core_checks_h
#define valvefsi_core_checks_h

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace valvefsi
{
  struct MonitorCheck
  {
    std::string column;
    std::string reduction = "final"; // final | max | min | strouhal
    double      expected  = 0;
    double      tolerance = 0; // relative, absolute if expected == 0 or a bound
    int         bound     = 0; // +1: computed >= expected, -1: computed <= expected, 0: equal

    /// 'column' or 'reduction(column)'
    std::string
    name() const;
  };

  /// Parses 'column : expected : tolerance ; ...'; errors name the parameter @p key.
  std::vector<MonitorCheck>
  parse_monitor_checks(const std::string &text, const std::string &key);

  /// Throws InputError (naming @p key and listing the columns) if a check's column is not one of
  /// @p columns.
  void
  require_columns(const std::vector<MonitorCheck> &checks,
                  const std::vector<std::string>  &columns,
                  const std::string               &key);

  /// The rows of a monitor by column name; column "time" holds the first column.
  using MonitorHistory = std::map<std::string, std::vector<double>>;

  /// Frequency of an oscillating signal from its upward crossings of the mean (linear
  /// interpolation between samples); NaN with fewer than two crossings.
  double
  oscillation_frequency(const std::vector<double> &t, const std::vector<double> &v);

  struct CheckResult
  {
    std::string name;
    double      computed = 0, expected = 0, error = 0, tolerance = 0;
    int         bound = 0;
    bool        ok    = false;
  };

  /// Evaluates @p check on the rows with time >= @p start_time (max, min, strouhal) or on the
  /// last row (final). A Strouhal number is the frequency times @p strouhal_scale (L / U).
  CheckResult
  evaluate_check(const MonitorCheck   &check,
                 const MonitorHistory &history,
                 double                start_time,
                 double                strouhal_scale);

  /// Evaluates all checks, writes one line per check ('  check name: computed ..., reference
  /// ..., relative error ... (tolerance ...) ok|FAILED') to @p out and, without the
  /// indentation, to @p summary (summary.txt) if given; returns the names of the failed ones.
  std::vector<std::string>
  report_checks(const std::vector<MonitorCheck> &checks,
                const MonitorHistory            &history,
                double                           start_time,
                double                           strouhal_scale,
                std::ostream                    &out,
                std::ostream                    *summary = nullptr);
} // namespace valvefsi

#endif
