// Files a run leaves behind: ParaView series (.pvd + .vtu) and CSV monitors.
#ifndef valvefsi_core_output_h
#define valvefsi_core_output_h

#include <array>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace valvefsi
{
  /// Create a directory and its parents; throws InputError if that is impossible.
  void
  create_directories(const std::string &path);

  /// Write @p content to @p path atomically (temporary file + rename), so that a crash never
  /// leaves a half-written file behind.
  void
  write_file_atomically(const std::string &path, const std::string &content);

  /**
   * A triangle surface with point and cell fields, written as a VTK XML unstructured grid
   * (ASCII, readable by ParaView and by scripts).
   */
  struct SurfaceData
  {
    std::vector<std::array<double, 3>> points;
    std::vector<std::array<int, 3>>    triangles;
    /// name, number of components (1 or 3), values (n_points * components)
    std::vector<std::tuple<std::string, int, std::vector<double>>> point_data, cell_data;
  };
  void
  write_vtu(const std::string &path, const SurfaceData &data);

  /// A ParaView collection (.pvd) of time (or load-factor) stamped files, rewritten after each
  /// addition so that it is always complete.
  class PvdSeries
  {
  public:
    explicit PvdSeries(std::string pvd_path);
    void
    add(double time, const std::string &relative_file_name);

  private:
    std::string                                 pvd_path;
    std::vector<std::pair<double, std::string>> entries;
  };

  /// A CSV file with a header row; the first column is time or load factor. Rows are flushed
  /// as they come, so a monitor can be watched while the run goes on.
  class CsvMonitor
  {
  public:
    CsvMonitor(const std::string &path, const std::vector<std::string> &columns);
    void
    add_row(const std::vector<double> &values);

  private:
    std::ofstream file;
    std::size_t   n_columns;
  };
} // namespace valvefsi

#endif
