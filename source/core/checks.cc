#include <valvefsi/core/checks.h>
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace valvefsi
{
  std::string
  MonitorCheck::name() const
  {
    return reduction == "final" ? column : reduction + "(" + column + ")";
  }

  std::vector<MonitorCheck>
  parse_monitor_checks(const std::string &text, const std::string &key)
  {
    std::vector<MonitorCheck> checks;
    for (const auto &item : split(text, ';'))
      {
        const auto parts = split(item, ':');
        if (parts.size() != 3)
          throw InputError("parameter '" + key + "': entry '" + item +
                           "' must read 'column : expected : tolerance'");
        MonitorCheck c;
        c.column = parts[0];
        for (const std::string r : {"max", "min", "strouhal"})
          if (c.column.rfind(r + "(", 0) == 0 && c.column.back() == ')')
            {
              c.reduction = r;
              c.column    = c.column.substr(r.size() + 1, c.column.size() - r.size() - 2);
            }
        std::string expected = parts[1];
        if (expected.rfind(">=", 0) == 0 || expected.rfind("<=", 0) == 0)
          {
            c.bound  = expected[0] == '>' ? 1 : -1;
            expected = expected.substr(2);
            expected.erase(0, expected.find_first_not_of(' '));
          }
        c.expected  = parse_double(expected, key);
        c.tolerance = parse_double(parts[2], key);
        checks.push_back(c);
      }
    return checks;
  }

  void
  require_columns(const std::vector<MonitorCheck> &checks,
                  const std::vector<std::string>  &columns,
                  const std::string               &key)
  {
    for (const auto &c : checks)
      if (std::find(columns.begin(), columns.end(), c.column) == columns.end())
        {
          std::string list;
          for (const auto &name : columns)
            list += (list.empty() ? "" : ", ") + name;
          throw InputError("parameter '" + key + "': no monitor column '" + c.column +
                           "' in this scene (columns: " + list + ")");
        }
  }

  double
  oscillation_frequency(const std::vector<double> &t, const std::vector<double> &v)
  {
    if (v.size() < 3)
      return std::numeric_limits<double>::quiet_NaN();
    double mean = 0;
    for (const double x : v)
      mean += x;
    mean /= v.size();
    std::vector<double> crossings;
    for (std::size_t i = 1; i < v.size(); ++i)
      if (v[i - 1] < mean && v[i] >= mean)
        crossings.push_back(t[i - 1] + (mean - v[i - 1]) / (v[i] - v[i - 1]) * (t[i] - t[i - 1]));
    if (crossings.size() < 2)
      return std::numeric_limits<double>::quiet_NaN();
    return (crossings.size() - 1) / (crossings.back() - crossings.front());
  }

  CheckResult
  evaluate_check(const MonitorCheck   &c,
                 const MonitorHistory &history,
                 const double          start_time,
                 const double          strouhal_scale)
  {
    const auto         &times = history.at("time");
    const auto         &all   = history.at(c.column);
    std::vector<double> window_t, window;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (times[i] >= start_time - 1e-12)
        {
          window_t.push_back(times[i]);
          window.push_back(all[i]);
        }
    double v = std::numeric_limits<double>::quiet_NaN();
    if (c.reduction == "final")
      v = all.empty() ? v : all.back();
    else if (window.empty())
      v = std::numeric_limits<double>::quiet_NaN();
    else if (c.reduction == "max")
      v = *std::max_element(window.begin(), window.end());
    else if (c.reduction == "min")
      v = *std::min_element(window.begin(), window.end());
    else
      v = oscillation_frequency(window_t, window) * strouhal_scale;
    CheckResult r;
    r.name      = c.name();
    r.computed  = v;
    r.expected  = c.expected;
    r.tolerance = c.tolerance;
    r.bound     = c.bound;
    if (c.bound != 0)
      r.error = std::max(0., c.bound * (c.expected - v)); // how far the bound is exceeded
    else
      r.error = c.expected != 0 ? std::abs(v - c.expected) / std::abs(c.expected) : std::abs(v);
    r.ok = std::isfinite(v) && r.error <= c.tolerance;
    return r;
  }

  std::vector<std::string>
  report_checks(const std::vector<MonitorCheck> &checks,
                const MonitorHistory            &history,
                const double                     start_time,
                const double                     strouhal_scale,
                std::ostream                    &out,
                std::ostream                    *summary)
  {
    const auto format = [](const double v) {
      std::ostringstream s;
      s << std::setprecision(8) << v;
      return s.str();
    };
    std::vector<std::string> failures;
    for (const auto &c : checks)
      {
        const auto         r = evaluate_check(c, history, start_time, strouhal_scale);
        std::ostringstream line;
        if (r.bound != 0)
          line << "check " << r.name << ": computed " << format(r.computed) << ", bound "
               << (r.bound > 0 ? ">= " : "<= ") << format(r.expected) << ", exceeded by "
               << std::scientific;
        else
          line << "check " << r.name << ": computed " << format(r.computed) << ", reference "
               << format(r.expected) << (r.expected != 0 ? ", relative" : ", absolute") << " error "
               << std::scientific;
        line << std::setprecision(3) << r.error << std::defaultfloat << " (tolerance "
             << r.tolerance << ") " << (r.ok ? "ok" : "FAILED") << "\n";
        out << "  " << line.str();
        if (summary)
          *summary << line.str();
        if (!r.ok)
          failures.push_back(r.name);
      }
    return failures;
  }

} // namespace valvefsi
