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
    std::vector<std::array<int, 2>>    segments; // line cells (curves of 2D scenes), after them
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
    /// With @p keep_until (a restart into the directory of the run it continues), the
    /// entries of an existing @p pvd_path stamped up to that time whose files still exist are
    /// kept and the series goes on after them; otherwise the file starts empty.
    explicit PvdSeries(std::string pvd_path, double keep_until = -1e300);
    void
    add(double time, const std::string &relative_file_name);
    /// Entries taken over from an existing file.
    std::size_t
    n_kept() const
    {
      return kept;
    }
    /// The files of the entries taken over.
    std::vector<std::string>
    kept_files() const;
    /// Time of the last entry taken over (-1e300 if none).
    double
    last_kept_time() const
    {
      return kept ? entries[kept - 1].first : -1e300;
    }

  private:
    std::string                                 pvd_path;
    std::vector<std::pair<double, std::string>> entries;
    std::size_t                                 kept = 0;
  };

  /// A CSV file with a header row; the first column is time or load factor. Rows are flushed
  /// as they come, so a monitor can be watched while the run goes on.
  class CsvMonitor
  {
  public:
    /// With @p keep_until (a restart), the rows of an existing file with the same header
    /// whose first column is at most that value are kept (up to the first row that is not
    /// complete, e.g. cut off by a crash); an existing file with another header is moved to
    /// `<path>.before-restart` instead of being overwritten.
    CsvMonitor(const std::string              &path,
               const std::vector<std::string> &columns,
               double                          keep_until = -1e300);
    void
    add_row(const std::vector<double> &values);
    /// Rows taken over from an existing file.
    std::size_t
    n_kept() const
    {
      return kept;
    }
    /// First column of the last row taken over (-1e300 if none).
    double
    last_kept_value() const
    {
      return last_kept;
    }
    /// Where an existing file with another header was moved (empty if none was).
    const std::string &
    moved_to() const
    {
      return moved;
    }

  private:
    std::ofstream file;
    std::size_t   n_columns;
    std::size_t   kept      = 0;
    double        last_kept = -1e300;
    std::string   moved;
  };
} // namespace valvefsi

#endif
