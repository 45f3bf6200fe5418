#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>

#include <cstdio>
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
      << d.triangles.size() << "\">\n";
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
    s << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < d.triangles.size(); ++i)
      s << 3 * (i + 1) << '\n';
    s << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < d.triangles.size(); ++i)
      s << "5\n";
    s << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    write_file_atomically(path, s.str());
  }

  PvdSeries::PvdSeries(std::string pvd_path)
    : pvd_path(std::move(pvd_path))
  {}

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

  CsvMonitor::CsvMonitor(const std::string &path, const std::vector<std::string> &columns)
    : file(path)
    , n_columns(columns.size())
  {
    if (!file)
      throw InputError("cannot write the monitor file '" + path + "'");
    for (std::size_t i = 0; i < columns.size(); ++i)
      file << (i ? "," : "") << columns[i];
    file << '\n' << std::setprecision(12);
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
