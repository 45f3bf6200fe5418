// Problem "fluid": incompressible flow on a body-fitted deal.II mesh.
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>
#include <valvefsi/core/problem.h>
#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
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
          unsigned int output_index = 0;
          double       next_output_time = parameters.output.time_interval;
          const auto   write_fields = [&]() {
            const std::string name =
              solver.write_output(context.output_directory, "fluid", output_index++);
            if (context.is_root)
              pvd.add(solver.time(), name);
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
                  throw SolverError(std::string(e.what()) + ". Fields written up to t = " +
                                    format(solver.time()) + " stay in " +
                                    context.output_directory);
                }
              total_momentum += stats.momentum_iterations;
              total_pressure += stats.pressure_iterations;
              const unsigned int n = solver.step_number();
              const bool last = !(solver.time() < t.end_time - eps) || n >= t.max_steps;
              steady = t.steady_tolerance > 0 && solver.relative_change() < t.steady_tolerance;
              if (parameters.adaptation.enabled && n % parameters.adaptation.interval == 0 &&
                  !last && !steady)
                solver.adapt_mesh();
              if (n % parameters.monitors.interval == 0 || last || steady)
                row = record();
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
          if (parameters.output.interval == 0 || solver.step_number() % parameters.output.interval)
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
              const auto  &values = history[c.column];
              const double v = c.reduction == "max" ? *std::max_element(values.begin(), values.end()) :
                               c.reduction == "min" ? *std::min_element(values.begin(), values.end()) :
                                                      values.back();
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
          for (const char *name : {"kinetic_energy", "enstrophy", "divergence_l2", "max_cfl"})
            c.push_back(name);
          if (!parameters.exact_velocity.empty())
            {
              c.push_back("velocity_error");
              c.push_back("relative_velocity_error");
            }
          if (!parameters.exact_pressure.empty())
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
          r.push_back(q.kinetic_energy);
          r.push_back(q.enstrophy);
          r.push_back(q.divergence_l2);
          r.push_back(q.max_cfl);
          if (!parameters.exact_velocity.empty())
            {
              r.push_back(q.velocity_error);
              r.push_back(q.exact_velocity_norm > 0 ? q.velocity_error / q.exact_velocity_norm :
                                                      q.velocity_error);
            }
          if (!parameters.exact_pressure.empty())
            r.push_back(q.pressure_error);
          return r;
        }

        FluidParameters                 parameters;
        NavierStokes<dim>               solver;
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
