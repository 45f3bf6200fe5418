// Problem "fluid": incompressible flow on a body-fitted deal.II mesh.
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>
#include <valvefsi/core/problem.h>
#include <valvefsi/fluid/functions.h>
#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>


#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace valvefsi
{
  namespace fluid
  {
    namespace
    {
      class DriverBase
      {
      public:
        virtual ~DriverBase() = default;
        virtual void
        run(const RunContext &context) = 0;
      };

      std::string
      format(const double v, const int precision = 7)
      {
        std::ostringstream s;
        s << std::setprecision(precision) << v;
        return s.str();
      }

      /// Frequency of an oscillating signal from its upward crossings of the mean (linear
      /// interpolation between samples); NaN with fewer than two crossings.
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
            crossings.push_back(t[i - 1] +
                                (mean - v[i - 1]) / (v[i] - v[i - 1]) * (t[i] - t[i - 1]));
        if (crossings.size() < 2)
          return std::numeric_limits<double>::quiet_NaN();
        return (crossings.size() - 1) / (crossings.back() - crossings.front());
      }

      template <int dim>
      class Driver : public DriverBase
      {
      public:
        explicit Driver(FluidParameters p)
          : parameters(std::move(p))
          , solver(parameters, MPI_COMM_WORLD)
        {
          solver.make_grid();
          for (const auto &x : parameters.monitors.pressure_points)
            pressure_points.emplace_back(to_point(x));
          for (const auto &x : parameters.monitors.velocity_points)
            velocity_points.emplace_back(to_point(x));
          for (const auto &r : parameters.monitors.references)
            references.push_back(load_reference(r));
          // every checked column must exist
          const auto columns = monitor_columns();
          for (const auto &c : parameters.checks)
            if (std::find(columns.begin(), columns.end(), c.column) == columns.end())
              {
                std::string list;
                for (const auto &name : columns)
                  list += (list.empty() ? "" : ", ") + name;
                throw InputError("parameter 'fluid/checks/values': no monitor column '" +
                                 c.column + "' in this scene (columns: " + list + ")");
              }
        }

        void
        run(const RunContext &context) override
        {
          std::ostream &out   = *context.screen;
          const auto    start = std::chrono::steady_clock::now();
          const auto    wall  = [&]() {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          };
          solver.setup_and_initialize();
          const auto &t = parameters.time;
          out << "valvefsi: fluid, scene '" << context.scene_name << "', dimension " << dim
              << "\n  mesh: " << solver.mesh_description() << ", " << solver.n_cells()
              << " cells\n  Q" << parameters.velocity_degree << "/Q"
              << parameters.velocity_degree - 1 << ": " << solver.n_velocity_dofs()
              << " velocity + " << solver.n_pressure_dofs() << " pressure DoFs\n  nu = "
              << parameters.viscosity << ", dt = " << t.time_step << ", end time = " << t.end_time
              << ", scheme " << t.scheme << std::endl;
          if (!context.test_mode)
            out << "  MPI ranks: " << context.n_ranks << ", output: " << context.output_directory
                << std::endl;

          const auto columns = monitor_columns();
          std::unique_ptr<CsvMonitor> csv;
          if (context.is_root)
            csv = std::make_unique<CsvMonitor>(context.output_directory + "/monitor.csv", columns);
          PvdSeries pvd(context.output_directory + "/fluid.pvd");
          // linear-solver work of every step
          std::unique_ptr<CsvMonitor> solver_log;
          if (context.is_root)
            solver_log = std::make_unique<CsvMonitor>(
              context.output_directory + "/solver_log.csv",
              std::vector<std::string>{"time",
                                       "step",
                                       "momentum_iterations",
                                       "momentum_residual",
                                       "pressure_iterations",
                                       "pressure_residual",
                                       "projection_iterations",
                                       "preconditioner_rebuilt",
                                       "relative_change"});
          unsigned int output_index = 0;
          double       last_output_time = 0;
          double       next_output_time = parameters.output.time_interval;
          const auto   write_fields = [&]() {
            const std::string name =
              solver.write_output(context.output_directory, "fluid", output_index++);
            last_output_time = solver.time();
            if (context.is_root)
              pvd.add(solver.time(), name);
            write_profiles(context);
          };
          write_fields();

          std::map<std::string, std::vector<double>> history;
          const auto record = [&]() {
            const auto row = monitor_row();
            for (std::size_t i = 0; i < columns.size(); ++i)
              history[columns[i]].push_back(row[i]);
            if (csv)
              csv->add_row(row);
            return row;
          };
          std::vector<double> row = record();

          unsigned int total_momentum = 0, total_pressure = 0;
          double       last_print     = 0;
          bool         steady         = false;
          bool         cfl_warning    = false;
          const double eps            = 1e-9 * t.time_step;
          while (solver.time() < t.end_time - eps && solver.step_number() < t.max_steps)
            {
              StepStatistics stats;
              try
                {
                  stats = solver.advance();
                }
              catch (const SolverError &e)
                {
                  throw SolverError(std::string(e.what()) + ". The fields written last (t = " +
                                    format(last_output_time) + ") and the monitor rows up to t = " +
                                    format(solver.time()) + " stay in " +
                                    context.output_directory);
                }
              if (solver_log)
                solver_log->add_row({solver.time(),
                                     double(solver.step_number()),
                                     double(stats.momentum_iterations),
                                     stats.momentum_residual,
                                     double(stats.pressure_iterations),
                                     stats.pressure_residual,
                                     double(stats.projection_iterations),
                                     stats.amg_rebuilt ? 1.0 : 0.0,
                                     solver.relative_change()});
              total_momentum += stats.momentum_iterations;
              total_pressure += stats.pressure_iterations;
              const unsigned int n = solver.step_number();
              const bool last = !(solver.time() < t.end_time - eps) || n >= t.max_steps;
              steady = t.steady_tolerance > 0 && solver.relative_change() < t.steady_tolerance;
              if (parameters.adaptation.enabled && n % parameters.adaptation.interval == 0 &&
                  !last && !steady)
                solver.adapt_mesh();
              if (n % parameters.monitors.interval == 0 || last || steady)
                {
                  row = record();
                  const double cfl = history["max_cfl"].back();
                  if (cfl > 1.5 && !cfl_warning && !context.test_mode)
                    {
                      cfl_warning = true;
                      out << "  warning: max CFL " << format(cfl, 3) << " at t = "
                          << format(solver.time())
                          << ": the semi-implicit convection loses accuracy and stability above "
                             "CFL ~1.5-2 (DFG 2D-2 at CFL 2.5 ran without blowing up but gave "
                             "wrong forces); reduce the time step"
                          << std::endl;
                    }
                }
              if ((parameters.output.interval > 0 && n % parameters.output.interval == 0) ||
                  (parameters.output.time_interval > 0 &&
                   solver.time() >= next_output_time - eps))
                {
                  write_fields();
                  while (next_output_time <= solver.time() + eps &&
                         parameters.output.time_interval > 0)
                    next_output_time += parameters.output.time_interval;
                }
              if (!context.test_mode && (wall() - last_print > 2 || last || steady))
                {
                  last_print      = wall();
                  const double eta =
                    wall() / std::max(solver.time(), 1e-300) * (t.end_time - solver.time());
                  out << "  step " << std::setw(6) << n << "  t = " << std::setw(10)
                      << format(solver.time(), 6) << "  CFL " << std::setw(8)
                      << format(history["max_cfl"].back(), 3) << "  its " << std::setw(3)
                      << stats.momentum_iterations << "/" << std::setw(3)
                      << stats.pressure_iterations << (stats.amg_rebuilt ? "*" : " ")
                      << "  wall " << format(wall(), 4) << " s  ETA " << format(eta, 3)
                      << " s" << std::endl;
                }
              if (steady)
                break;
            }
          if (last_output_time != solver.time())
            write_fields();

          // final state and checks
          out << "  final state: step " << solver.step_number() << ", t = "
              << format(solver.time()) << (steady ? " (steady state reached)" : "") << "\n";
          for (std::size_t i = 0; i < columns.size(); ++i)
            if (columns[i] != "time" && columns[i] != "step")
              {
                if (context.test_mode && (columns[i] == "max_cfl" || columns[i] == "divergence_l2"))
                  continue; // not meaningful to diff
                out << "    " << std::left << std::setw(18) << columns[i] << std::right << " "
                    << format(row[i]) << "\n";
              }
          std::vector<std::string> failures;
          for (const auto &c : parameters.checks)
            {
              const auto          &times = history["time"];
              const auto          &all   = history[c.column];
              std::vector<double>  window_t, window;
              for (std::size_t i = 0; i < all.size(); ++i)
                if (times[i] >= parameters.check_start_time - 1e-12)
                  {
                    window_t.push_back(times[i]);
                    window.push_back(all[i]);
                  }
              double v = std::numeric_limits<double>::quiet_NaN();
              if (c.reduction == "final")
                v = all.back();
              else if (window.empty())
                v = std::numeric_limits<double>::quiet_NaN();
              else if (c.reduction == "max")
                v = *std::max_element(window.begin(), window.end());
              else if (c.reduction == "min")
                v = *std::min_element(window.begin(), window.end());
              else
                v = oscillation_frequency(window_t, window) *
                    parameters.monitors.reference_length / parameters.monitors.reference_velocity;
              const double err = c.expected != 0 ? std::abs(v - c.expected) / std::abs(c.expected) :
                                                   std::abs(v);
              const bool   ok  = std::isfinite(v) && err <= c.tolerance;
              const std::string name =
                c.reduction == "final" ? c.column : c.reduction + "(" + c.column + ")";
              out << "  check " << name << ": computed " << format(v, 8) << ", reference "
                  << format(c.expected, 8) << (c.expected != 0 ? ", relative" : ", absolute")
                  << " error " << std::scientific << std::setprecision(3) << err
                  << std::defaultfloat << " (tolerance " << c.tolerance << ") "
                  << (ok ? "ok" : "FAILED") << "\n";
              if (!ok)
                failures.push_back(name);
            }
          out << std::flush;
          if (!context.test_mode)
            out << "  wall time " << format(wall(), 4) << " s, " << solver.step_number()
                << " steps, momentum iterations " << total_momentum << ", pressure iterations "
                << total_pressure << std::endl;
          if (context.timer_output)
            solver.timer().print_summary();
          if (context.is_root)
            {
              std::ostringstream s;
              s << "scene " << context.scene_name << "\nproblem fluid, dimension " << dim
                << "\nmesh " << solver.mesh_description() << "\ncells " << solver.n_cells()
                << "\nvelocity dofs " << solver.n_velocity_dofs() << "\npressure dofs "
                << solver.n_pressure_dofs() << "\nsteps " << solver.step_number() << "\ntime "
                << format(solver.time(), 10) << "\nmpi ranks " << context.n_ranks
                << "\nwall time " << format(wall(), 5) << "\nmomentum iterations "
                << total_momentum << "\npressure iterations " << total_pressure << "\n";
              for (std::size_t i = 0; i < columns.size(); ++i)
                s << columns[i] << " " << format(row[i], 10) << "\n";
              write_file_atomically(context.output_directory + "/summary.txt", s.str());
            }
          if (!failures.empty())
            {
              std::string list;
              for (const auto &f : failures)
                list += (list.empty() ? "" : ", ") + f;
              throw CheckError(list);
            }
        }

      private:
        static dealii::Point<dim>
        to_point(const std::vector<double> &x)
        {
          dealii::Point<dim> p;
          for (unsigned int d = 0; d < dim; ++d)
            p[d] = x[d];
          return p;
        }

        bool
        has_exact() const
        {
          return !parameters.exact_velocity.empty() || parameters.exact_builtin != "none";
        }
        bool
        has_exact_pressure() const
        {
          return !parameters.exact_pressure.empty() || parameters.exact_builtin != "none";
        }

        std::vector<std::string>
        monitor_columns() const
        {
          std::vector<std::string> c = {"time", "step", "cells"};
          const char              *axis[] = {"x", "y", "z"};
          if (!parameters.monitors.force_boundaries.empty())
            {
              for (unsigned int d = 0; d < dim; ++d)
                c.push_back(std::string("F") + axis[d]);
              c.push_back("c_D");
              c.push_back("c_L");
            }
          if (!pressure_points.empty())
            c.push_back("dp");
          for (unsigned int i = 0; i < velocity_points.size(); ++i)
            for (unsigned int d = 0; d < dim; ++d)
              c.push_back("u" + std::string(axis[d]) + "_" + std::to_string(i + 1));
          for (const auto &r : references)
            c.push_back("dev_" + r.line + "_" + r.value_column);
          for (const char *name : {"kinetic_energy", "enstrophy", "divergence_l2", "max_cfl"})
            c.push_back(name);
          if (has_exact())
            {
              c.push_back("velocity_error");
              c.push_back("relative_velocity_error");
              c.push_back("max_velocity_error");
            }
          if (has_exact_pressure())
            c.push_back("pressure_error");
          return c;
        }

        std::vector<double>
        monitor_row() const
        {
          const auto          q = solver.compute_quantities();
          std::vector<double> r = {solver.time(),
                                   double(solver.step_number()),
                                   double(solver.n_cells())};
          if (!parameters.monitors.force_boundaries.empty())
            {
              for (unsigned int d = 0; d < dim; ++d)
                r.push_back(q.force[d]);
              const double U = parameters.monitors.reference_velocity;
              const double scale =
                2.0 / (parameters.density * U * U * parameters.monitors.reference_length);
              r.push_back(scale * q.force[0]);
              r.push_back(scale * q.force[1]);
            }
          if (!pressure_points.empty())
            {
              const auto v = solver.point_values(pressure_points);
              r.push_back(v[0][dim] - v[1][dim]);
            }
          if (!velocity_points.empty())
            for (const auto &v : solver.point_values(velocity_points))
              for (unsigned int d = 0; d < dim; ++d)
                r.push_back(v[d]);
          for (const auto &ref : references)
            {
              const auto values = solver.point_values(ref.points);
              double     dev    = 0;
              for (std::size_t i = 0; i < values.size(); ++i)
                {
                  const double d = std::abs(values[i][ref.component] - ref.values[i]);
                  // a reference point outside the mesh makes the deviation NaN (a check fails)
                  dev = std::isnan(d) ? d : std::isnan(dev) ? dev : std::max(dev, d);
                }
              r.push_back(dev);
            }
          r.push_back(q.kinetic_energy);
          r.push_back(q.enstrophy);
          r.push_back(q.divergence_l2);
          r.push_back(q.max_cfl);
          if (has_exact())
            {
              r.push_back(q.velocity_error);
              r.push_back(q.exact_velocity_norm > 0 ? q.velocity_error / q.exact_velocity_norm :
                                                      q.velocity_error);
              r.push_back(q.max_velocity_error);
            }
          if (has_exact_pressure())
            r.push_back(q.pressure_error);
          return r;
        }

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
              throw InputError("parameter '" + key + "': " + r.file + " has no column '" +
                               column + "'");
          const std::string &axis_name = r.coordinate_column;
          const unsigned int axis = axis_name == "x" ? 0 : axis_name == "y" ? 1 :
                                    axis_name == "z" ? 2 : 99;
          if (axis >= dim)
            throw InputError("parameter '" + key + "': the coordinate column must be named x, y" +
                             std::string(dim == 3 ? " or z" : "") + " (got '" + axis_name + "')");
          const auto line = std::find_if(parameters.monitors.lines.begin(),
                                         parameters.monitors.lines.end(),
                                         [&](const auto &l) { return l.name == r.line; });
          const auto a = to_point(line->a), b = to_point(line->b);
          if (std::abs(b[axis] - a[axis]) < 1e-14)
            throw InputError("parameter '" + key + "': line '" + r.line +
                             "' does not advance along " + axis_name);
          Reference ref;
          ref.line      = r.line;
          if (r.component == "uz" && dim == 2)
            throw InputError("parameter '" + key + "': no component uz in 2D");
          ref.component = r.component == "ux" ? 0 : r.component == "uy" ? 1 :
                          r.component == "uz" ? 2 : dim;
          ref.component_name = r.component;
          ref.value_column   = r.value_column;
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
            throw InputError("parameter '" + key + "': no row of " + r.file +
                             " lies on line '" + r.line + "'");
          return ref;
        }

        void
        write_profiles(const RunContext &context) const
        {
          for (const auto &line : parameters.monitors.lines)
            {
              const auto a = to_point(line.a), b = to_point(line.b);
              std::vector<dealii::Point<dim>> points;
              for (unsigned int i = 0; i < line.n_points; ++i)
                points.push_back(a + (double(i) / (line.n_points - 1)) * (b - a));
              const auto values = solver.point_values(points);
              if (!context.is_root)
                continue;
              std::ostringstream s;
              s << std::setprecision(10) << "s";
              const char *axis[] = {"x", "y", "z"};
              for (unsigned int d = 0; d < dim; ++d)
                s << "," << axis[d];
              for (unsigned int d = 0; d < dim; ++d)
                s << ",u" << axis[d];
              s << ",p\n";
              for (unsigned int i = 0; i < points.size(); ++i)
                {
                  s << (points[i] - a).norm();
                  for (unsigned int d = 0; d < dim; ++d)
                    s << "," << points[i][d];
                  for (unsigned int d = 0; d <= dim; ++d)
                    s << "," << values[i][d];
                  s << "\n";
                }
              write_file_atomically(context.output_directory + "/profile_" + line.name + ".csv",
                                    s.str());
            }
        }

        FluidParameters                 parameters;
        NavierStokes<dim>               solver;
        std::vector<Reference>          references;
        std::vector<dealii::Point<dim>> pressure_points, velocity_points;
      };
    } // namespace

    /**
     * Incompressible Navier-Stokes alone (no immersed bodies): Taylor-Hood elements on a
     * distributed mesh, rotational incremental pressure correction with BDF2, Trilinos solvers.
     * Writes fluid.pvd (+ .pvtu/.vtu), monitor.csv (time first) and summary.txt.
     */
    class FluidProblem : public Problem
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &)
      {}

      explicit FluidProblem(dealii::ParameterHandler &prm)
      {
        const unsigned int dim = prm.get_integer("dimension");
        auto               p   = parse_fluid_parameters(prm, dim);
        if (dim == 2)
          driver = std::make_unique<Driver<2>>(std::move(p));
        else
          driver = std::make_unique<Driver<3>>(std::move(p));
      }

      void
      run(const RunContext &context) override
      {
        driver->run(context);
      }

    private:
      std::unique_ptr<DriverBase> driver;
    };

    VALVEFSI_REGISTER_PROBLEM(FluidProblem,
                              "fluid",
                              "Incompressible Navier-Stokes on a body-fitted mesh (subsection "
                              "fluid).")
  } // namespace fluid
} // namespace valvefsi
