#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace valvefsi
{
  void
  create_directories(const std::string &path)
  {
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec || !std::filesystem::is_directory(path))
      throw InputError("cannot create the output directory '" + path + "': " + ec.message());
  }

  void
  write_file_atomically(const std::string &path, const std::string &content)
  {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp);
      if (!out)
        throw InputError("cannot write the file '" + path + "'");
      out << content;
      if (!out)
        throw InputError("writing '" + path + "' failed (disk full?)");
    }
    std::filesystem::rename(tmp, path);
  }

  void
  write_vtu(const std::string &path, const SurfaceData &d)
  {
    std::ostringstream s;
    s << std::setprecision(10);
    s << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << d.points.size() << "\" NumberOfCells=\""
      << d.triangles.size() + d.segments.size() << "\">\n";
    auto arrays = [&](const auto &fields) {
      for (const auto &[name, components, values] : fields)
        {
          s << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\""
            << components << "\" format=\"ascii\">\n";
          for (std::size_t i = 0; i < values.size(); ++i)
            s << values[i] << ((i + 1) % components == 0 ? '\n' : ' ');
          s << "</DataArray>\n";
        }
    };
    s << "<PointData>\n";
    arrays(d.point_data);
    s << "</PointData>\n<CellData>\n";
    arrays(d.cell_data);
    s << "</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
    for (const auto &p : d.points)
      s << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    s << "</DataArray>\n</Points>\n<Cells>\n"
      << "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto &t : d.triangles)
      s << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    for (const auto &e : d.segments)
      s << e[0] << ' ' << e[1] << '\n';
    s << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < d.triangles.size(); ++i)
      s << 3 * (i + 1) << '\n';
    for (std::size_t i = 0; i < d.segments.size(); ++i)
      s << 3 * d.triangles.size() + 2 * (i + 1) << '\n';
    s << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < d.triangles.size(); ++i)
      s << "5\n";
    for (std::size_t i = 0; i < d.segments.size(); ++i)
      s << "3\n";
    s << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    write_file_atomically(path, s.str());
  }

  namespace
  {
    /// The whole of a file, or nothing if it cannot be read.
    bool
    read_whole_file(const std::string &path, std::string &content)
    {
      std::ifstream in(path, std::ios::binary);
      if (!in)
        return false;
      std::ostringstream s;
      s << in.rdbuf();
      content = s.str();
      return true;
    }

    /// The value of attribute @p name in one XML element, or false.
    bool
    attribute(const std::string &element, const std::string &name, std::string &value)
    {
      const std::string key = name + "=\"";
      const auto        pos = element.find(key);
      if (pos == std::string::npos)
        return false;
      const auto end = element.find('"', pos + key.size());
      if (end == std::string::npos)
        return false;
      value = element.substr(pos + key.size(), end - pos - key.size());
      return true;
    }
  } // namespace

  PvdSeries::PvdSeries(std::string pvd_path_in, const double keep_until)
    : pvd_path(std::move(pvd_path_in))
  {
    std::string text;
    if (keep_until <= -1e300 || !read_whole_file(pvd_path, text))
      return;
    const std::filesystem::path dir = std::filesystem::path(pvd_path).parent_path();
    std::size_t                 pos = text.find("<DataSet");
    while (pos != std::string::npos)
      {
        const std::string element = text.substr(pos, text.find('>', pos) - pos);
        std::string       stamp, file;
        if (!attribute(element, "timestep", stamp) || !attribute(element, "file", file))
          break;
        char        *end  = nullptr;
        const double time = std::strtod(stamp.c_str(), &end);
        if (end == stamp.c_str() || !(time <= keep_until))
          break;
        if (std::filesystem::is_regular_file(dir / file))
          entries.emplace_back(time, file);
        pos = text.find("<DataSet", pos + 1);
      }
    kept = entries.size();
  }

  std::vector<std::string>
  PvdSeries::kept_files() const
  {
    std::vector<std::string> files;
    for (std::size_t i = 0; i < kept; ++i)
      files.push_back(entries[i].second);
    return files;
  }

  void
  PvdSeries::add(const double time, const std::string &file)
  {
    entries.emplace_back(time, file);
    std::ostringstream s;
    s << std::setprecision(12)
      << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<Collection>\n";
    for (const auto &[t, f] : entries)
      s << "  <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
    s << "</Collection>\n</VTKFile>\n";
    write_file_atomically(pvd_path, s.str());
  }

  CsvMonitor::CsvMonitor(const std::string              &path,
                         const std::vector<std::string> &columns,
                         const double                    keep_until)
    : n_columns(columns.size())
  {
    std::string header;
    for (std::size_t i = 0; i < columns.size(); ++i)
      header += (i ? "," : "") + columns[i];
    // rows of the run a restart continues: read them before the file is truncated
    std::string old, rows;
    if (keep_until > -1e300 && read_whole_file(path, old))
      {
        std::istringstream in(old);
        std::string        line;
        std::getline(in, line);
        if (line == header)
          while (std::getline(in, line) && !in.eof())
            {
              // a complete row: n_columns numbers, ended by a newline, first up to keep_until
              std::size_t fields = 0;
              const char *c      = line.c_str();
              double      first  = 0.;
              bool        ok     = true;
              while (ok)
                {
                  char        *end = nullptr;
                  const double x   = std::strtod(c, &end);
                  ok               = end != c;
                  if (fields == 0)
                    first = x;
                  ++fields;
                  c = end;
                  if (*c != ',')
                    break;
                  ++c;
                }
              if (!ok || *c != '\0' || fields != n_columns || !(first <= keep_until))
                break;
              rows += line + '\n';
              last_kept = first;
              ++kept;
            }
        else if (!old.empty())
          {
            moved = path + ".before-restart";
            std::filesystem::rename(path, moved);
          }
      }
    file.open(path);
    if (!file)
      throw InputError("cannot write the monitor file '" + path + "'");
    file << header << '\n' << rows << std::setprecision(12);
    file.flush();
  }

  void
  CsvMonitor::add_row(const std::vector<double> &values)
  {
    if (values.size() != n_columns)
      throw std::logic_error("CSV row has the wrong number of columns");
    for (std::size_t i = 0; i < values.size(); ++i)
      file << (i ? "," : "") << values[i];
    file << '\n';
    file.flush();
  }
} // namespace valvefsi
