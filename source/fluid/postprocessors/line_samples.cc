// Postprocessor "line samples": straight lines sampled at equidistant points into
// profile_<line>.csv whenever fields are written, and the deviation of a sampled component from
// a reference table (columns dev_<line>_<value column>).
#include <valvefsi/core/csv.h>
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>

#include <valvefsi/fluid/postprocessor.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class LineSamplesPostprocessor : public Postprocessor<dim>
    {
    public:
      explicit LineSamplesPostprocessor(const FluidParameters &p)
        : lines(p.monitors.lines)
      {
        for (const auto &r : p.monitors.references)
          references.push_back(load_reference(r));
      }
      static bool
      implied(const FluidParameters &p)
      {
        return !p.monitors.lines.empty();
      }
      std::vector<std::string>
      columns() const override
      {
        std::vector<std::string> c;
        for (const auto &r : references)
          c.push_back("dev_" + r.line + "_" + r.value_column);
        return c;
      }
      void
      execute(const NavierStokes<dim> &s,
              const FlowQuantities<dim> &,
              std::vector<double> &row) override
      {
        for (const auto &ref : references)
          {
            const auto values = s.point_values(ref.points);
            double     dev    = 0;
            for (std::size_t i = 0; i < values.size(); ++i)
              {
                const double d = std::abs(values[i][ref.component] - ref.values[i]);
                // a reference point outside the mesh makes the deviation NaN (a check fails)
                dev = std::isnan(d) ? d : std::isnan(dev) ? dev : std::max(dev, d);
              }
            row.push_back(dev);
          }
      }
      void
      write_files(const NavierStokes<dim> &s,
                  const std::string       &directory,
                  const bool               is_root) const override
      {
        for (const auto &line : lines)
          {
            const auto                      a = to_point<dim>(line.a), b = to_point<dim>(line.b);
            std::vector<dealii::Point<dim>> points;
            for (unsigned int i = 0; i < line.n_points; ++i)
              points.push_back(a + (double(i) / (line.n_points - 1)) * (b - a));
            const auto values = s.point_values(points);
            if (!is_root)
              continue;
            std::ostringstream out;
            out << std::setprecision(10) << "s";
            const char *axis[] = {"x", "y", "z"};
            for (unsigned int d = 0; d < dim; ++d)
              out << "," << axis[d];
            for (unsigned int d = 0; d < dim; ++d)
              out << ",u" << axis[d];
            out << ",p\n";
            for (unsigned int i = 0; i < points.size(); ++i)
              {
                out << (points[i] - a).norm();
                for (unsigned int d = 0; d < dim; ++d)
                  out << "," << points[i][d];
                for (unsigned int d = 0; d <= dim; ++d)
                  out << "," << values[i][d];
                out << "\n";
              }
            write_file_atomically(directory + "/profile_" + line.name + ".csv", out.str());
          }
      }

    private:
      struct Reference
      {
        std::string                     line, component_name, value_column;
        unsigned int                    component = 0;
        std::vector<dealii::Point<dim>> points;
        std::vector<double>             values;
      };

      Reference
      load_reference(const MonitorParameters::ProfileReference &r) const
      {
        const std::string key   = "fluid/monitors/profile references";
        const auto        table = read_csv_table(r.file);
        for (const auto &column : {r.coordinate_column, r.value_column})
          if (table.count(column) == 0)
            throw InputError("parameter '" + key + "': " + r.file + " has no column '" + column +
                             "'");
        const std::string &axis_name = r.coordinate_column;
        const unsigned int axis      = axis_name == "x"   ? 0
                                       : axis_name == "y" ? 1
                                       : axis_name == "z" ? 2
                                                          : 99;
        if (axis >= dim)
          throw InputError("parameter '" + key + "': the coordinate column must be named x, y" +
                           std::string(dim == 3 ? " or z" : "") + " (got '" + axis_name + "')");
        const auto line =
          std::find_if(lines.begin(), lines.end(), [&](const auto &l) { return l.name == r.line; });
        const auto a = to_point<dim>(line->a), b = to_point<dim>(line->b);
        if (std::abs(b[axis] - a[axis]) < 1e-14)
          throw InputError("parameter '" + key + "': line '" + r.line +
                           "' does not advance along " + axis_name);
        Reference ref;
        ref.line = r.line;
        if (r.component == "uz" && dim == 2)
          throw InputError("parameter '" + key + "': no component uz in 2D");
        ref.component           = r.component == "ux"   ? 0
                                  : r.component == "uy" ? 1
                                  : r.component == "uz" ? 2
                                                        : dim;
        ref.component_name      = r.component;
        ref.value_column        = r.value_column;
        const auto &coordinates = table.at(r.coordinate_column);
        const auto &values      = table.at(r.value_column);
        for (std::size_t i = 0; i < coordinates.size(); ++i)
          {
            const double t = (coordinates[i] - a[axis]) / (b[axis] - a[axis]);
            if (t < -1e-12 || t > 1 + 1e-12)
              continue;
            ref.points.push_back(a + t * (b - a));
            ref.values.push_back(values[i]);
          }
        if (ref.points.empty())
          throw InputError("parameter '" + key + "': no row of " + r.file + " lies on line '" +
                           r.line + "'");
        return ref;
      }

      const std::vector<MonitorParameters::Line> lines;
      std::vector<Reference>                     references;
    };

    VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(LineSamplesPostprocessor,
                                          "line samples",
                                          30,
                                          "'fluid/monitors/line samples'",
                                          "files profile_<line>.csv (s, coordinates, velocity, "
                                          "pressure) of the sampled lines at every field output, "
                                          "and columns dev_<line>_<value column> for the profile "
                                          "references.")
  } // namespace fluid
} // namespace valvefsi
