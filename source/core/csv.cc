#include <valvefsi/core/csv.h>
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

namespace valvefsi
{
  /// The data rows of a CSV file (blank lines and lines starting with '#' skipped); a first
  /// row whose first field is not a number is the header.
  std::vector<CsvRow>
  read_csv_rows(const std::string &file, const std::string &what, std::vector<std::string> &header)
  {
    std::ifstream in(file);
    if (!in)
      throw InputError(file + ": cannot open the " + what);
    std::vector<CsvRow> rows;
    std::string         line;
    unsigned int        line_number = 0;
    header.clear();
    while (std::getline(in, line))
      {
        ++line_number;
        if (line.empty() || line[0] == '#')
          continue;
        auto fields = split(line, ',');
        if (fields.empty())
          continue;
        char *end = nullptr;
        std::strtod(fields[0].c_str(), &end);
        if (rows.empty() && header.empty() && end == fields[0].c_str())
          header = std::move(fields);
        else
          rows.push_back({file + ":" + std::to_string(line_number), std::move(fields)});
      }
    return rows;
  }

  Waveform::Waveform(const std::string &file, const unsigned int column, const bool periodic)
    : periodic(periodic)
  {
    std::vector<std::string> header;
    for (const auto &row : read_csv_rows(file, "waveform file", header))
      {
        if (row.fields.size() <= column)
          throw InputError(row.where + ": no column " + std::to_string(column) + " in this row");
        const double t = parse_double(row.fields[0], row.where);
        const double v = parse_double(row.fields[column], row.where);
        if (!times.empty() && !(t > times.back()))
          throw InputError(row.where + ": times must increase");
        times.push_back(t);
        values.push_back(v);
      }
    if (times.size() < 2)
      throw InputError(file + ": a waveform needs at least two rows of numbers");
  }

  double
  Waveform::value(double t) const
  {
    if (periodic)
      {
        const double T = period();
        t              = times.front() + std::fmod(t - times.front(), T);
        if (t < times.front())
          t += T;
      }
    if (t <= times.front())
      return values.front();
    if (t >= times.back())
      return values.back();
    const auto   it = std::upper_bound(times.begin(), times.end(), t);
    const auto   i  = static_cast<std::size_t>(it - times.begin());
    const double s  = (t - times[i - 1]) / (times[i] - times[i - 1]);
    return (1 - s) * values[i - 1] + s * values[i];
  }

  std::map<std::string, std::vector<double>>
  read_csv_table(const std::string &file)
  {
    std::vector<std::string> names;
    const auto               rows = read_csv_rows(file, "table", names);
    if (names.empty())
      throw InputError(file + ": the table needs a header row naming its columns");
    std::map<std::string, std::vector<double>> table;
    for (const auto &row : rows)
      {
        if (row.fields.size() != names.size())
          throw InputError(row.where + ": " + std::to_string(row.fields.size()) +
                           " fields, the header has " + std::to_string(names.size()));
        for (std::size_t i = 0; i < names.size(); ++i)
          table[names[i]].push_back(parse_double(row.fields[i], row.where));
      }
    if (table.empty())
      throw InputError(file + ": no data rows");
    return table;
  }

} // namespace valvefsi
