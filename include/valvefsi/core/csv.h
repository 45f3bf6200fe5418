// CSV inputs of scenes: time series (waveforms, load curves) and named-column tables.
#ifndef valvefsi_core_csv_h
#define valvefsi_core_csv_h

#include <map>
#include <string>
#include <vector>

namespace valvefsi
{
  /// A data row of a CSV file and where it came from (file:line, for messages).
  struct CsvRow
  {
    std::string              where;
    std::vector<std::string> fields;
  };

  /// The data rows of a CSV file (blank lines and lines starting with '#' skipped); a first
  /// row whose first field is not a number is the header. @p what names the file in messages.
  std::vector<CsvRow>
  read_csv_rows(const std::string &file, const std::string &what, std::vector<std::string> &header);

  /// A time series read from a CSV file (header row, then rows of numbers), interpolated
  /// linearly, optionally repeated with the period of its time span.
  class Waveform
  {
  public:
    Waveform(const std::string &file, unsigned int column, bool periodic);
    double
    value(double t) const;
    double
    period() const
    {
      return times.back() - times.front();
    }

  private:
    std::vector<double> times, values;
    bool                periodic;
  };

  /// Named columns of a CSV file with a header row (lines starting with '#' are comments).
  std::map<std::string, std::vector<double>>
  read_csv_table(const std::string &file);
} // namespace valvefsi

#endif
