// Problem "shell static": equilibrium of a shell along a load path.
#include <valvefsi/core/checks.h>
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>
#include <valvefsi/core/problem.h>

#include <valvefsi/shell/shell_output.h>
#include <valvefsi/shell/shell_scene.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace valvefsi
{
  namespace problems
  {
    using shell::parse_shell_scene;
    using shell::ShellModel;
    using shell::ShellOutput;
    using shell::ShellScene;
    using shell::StaticSolver;
    using shell::StepInfo;

    /**
     * Statics of one shell: builds the control net with its ghost layer, the material and the
     * discrete model, then follows the load path with Newton's method (load control or arc
     * length). Writes the limit surface per step (.pvd/.vtu), monitor.csv (load factor first) and
     * summary.txt, and evaluates the scene's accuracy checks at the end.
     */
    class ShellStaticProblem : public Problem
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &)
      {}

      explicit ShellStaticProblem(dealii::ParameterHandler &prm)
      {
        if (prm.get_integer("dimension") != 3)
          throw InputError("problem 'shell static': shells are surfaces in 3D space; set "
                           "dimension = 3");
        scene = parse_shell_scene(prm, scene_directory());
        model = std::make_unique<ShellModel>(scene.mesh, scene.material, scene.settings);
        if (scene.solver.arc_length && !model->constrained_dofs().empty())
          throw InputError("shell/static solver: arc length does not support prescribed "
                           "displacements; use load control");
        for (const auto &m : scene.monitors)
          monitor_vertices.push_back(model->nearest_vertex(m.position));
        require_columns(scene.checks, monitor_columns(), "shell/checks/values");
      }

      void
      run(const RunContext &context) override
      {
        std::ostream       &out = *context.screen;
        dealii::TimerOutput timer(out,
                                  context.timer_output ? dealii::TimerOutput::summary
                                                       : dealii::TimerOutput::never,
                                  dealii::TimerOutput::wall_times);
        if (!context.is_root)
          return; // the shell solver is serial: other ranks have nothing to do
        const auto   start     = std::chrono::steady_clock::now();
        const auto  &mesh      = model->get_mesh();
        unsigned int irregular = 0;
        {
          const auto v2t = vertex_triangles(mesh);
          for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
            if (!mesh.ghost_vertex[v] && v2t[v].size() != 6)
              ++irregular;
        }
        out << "valvefsi: shell static, scene '" << context.scene_name << "'\n"
            << "  mesh: " << scene.mesh_description << "\n"
            << "  control vertices: " << mesh.n_physical_vertices() << " (+"
            << mesh.n_vertices() - mesh.n_physical_vertices()
            << " ghost), elements: " << mesh.n_physical_triangles()
            << ", extraordinary vertices: " << irregular << "\n"
            << "  unknowns: " << model->n_dofs() << ", material: " << scene.material_name
            << ", quadrature points: " << scene.settings.quadrature_points << "\n"
            << "  reference area: " << std::setprecision(8) << model->reference_area() << std::endl;

        const std::vector<std::string> columns = monitor_columns();
        CsvMonitor                     csv(context.output_directory + "/monitor.csv", columns);
        // the rows for the checks; their "time" is the load factor
        MonitorHistory  history;
        PvdSeries       pvd(context.output_directory + "/shell.pvd");
        ShellOutput     writer(*model, scene.output_subdivisions);
        unsigned int    n_written = 0;
        StepInfo        last{};
        Eigen::VectorXd u;

        auto write_surface = [&](const StepInfo &info, const Eigen::VectorXd &x) {
          dealii::TimerOutput::Scope t(timer, "output");
          std::ostringstream         name;
          name << "shell-" << std::setw(5) << std::setfill('0') << info.step << ".vtu";
          writer.write(context.output_directory + "/" + name.str(), x);
          pvd.add(info.lambda, name.str());
          ++n_written;
        };

        StaticSolver solver(*model, scene.solver, out, scene.verbose_iterations);
        const double expected_steps =
          scene.solver.arc_length
            ? 0.
            : (scene.solver.load_factors.empty() ? scene.solver.n_steps
                                                 : scene.solver.load_factors.size());
        unsigned long total_newton = 0;
        auto          on_step      = [&](const StepInfo &info, const Eigen::VectorXd &x) {
          last = info;
          total_newton += info.iterations;
          std::vector<double> row = {info.lambda, double(info.iterations)};
          std::ostringstream  line;
          line << "  step " << std::setw(3) << info.step << "  lambda = " << std::setprecision(6)
               << std::setw(10) << info.lambda;
          // iteration counts depend on round-off near convergence: not in test output
          if (!context.test_mode)
            line << "  newton: " << info.iterations;
          for (unsigned int k = 0; k < scene.monitors.size(); ++k)
            {
              const Eigen::Vector3d d = model->limit_point(monitor_vertices[k], x) -
                                        model->limit_point(monitor_vertices[k], Eigen::VectorXd());
              row.insert(row.end(), {d[0], d[1], d[2]});
              line << "  " << scene.monitors[k].name << " = (" << std::setprecision(6) << d[0]
                   << ", " << d[1] << ", " << d[2] << ")";
            }
          row.push_back(model->strain_energy(x));
          csv.add_row(row);
          history["time"].push_back(info.lambda);
          for (unsigned int i = 0; i < columns.size(); ++i)
            history[columns[i]].push_back(row[i]);
          if (!context.test_mode)
            {
              const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
              line << "  wall " << std::setprecision(3) << elapsed << " s";
              if (expected_steps > 0)
                line << "  ETA " << std::setprecision(3)
                     << elapsed * (expected_steps - info.step) / info.step << " s";
            }
          out << line.str() << std::endl;
          if (scene.output_every > 0 && info.step % scene.output_every == 0)
            write_surface(info, x);
        };
        {
          dealii::TimerOutput::Scope t(timer, "solve");
          try
            {
              solver.run(u, on_step);
            }
          catch (const SolverError &)
            {
              // keep what was written; make sure the last good state is on disk
              if (last.step > 0 && (scene.output_every == 0 || last.step % scene.output_every))
                write_surface(last, u);
              throw;
            }
        }
        if (scene.output_every == 0 || last.step % scene.output_every != 0)
          write_surface(last, u);

        // summary and checks
        std::ostringstream summary;
        summary << "scene: " << context.scene_name
                << "\nproblem: shell static\nmesh: " << scene.mesh_description
                << "\nvertices: " << mesh.n_physical_vertices()
                << "\nelements: " << mesh.n_physical_triangles()
                << "\nunknowns: " << model->n_dofs() << "\nsteps: " << last.step
                << "\nfinal load factor: " << std::setprecision(10) << last.lambda
                << "\nstrain energy: " << model->strain_energy(u) << "\n";
        // the checks of 'values' on the rows (the last row is the final state)
        std::vector<std::string> failures;
        for (const auto &f : report_checks(scene.checks, history, -1e300, 1., out, &summary))
          failures.push_back("check " + f + " FAILED");
        out << std::flush;
        if (!context.test_mode)
          {
            const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            // timings and iteration counts vary from run to run: not in test mode
            std::ostringstream split;
            solver.statistics().print(split);
            summary << "newton iterations: " << total_newton << "\n"
                    << split.str() << "wall time: " << elapsed << " s\n";
            out << "  " << last.step << " steps, " << total_newton << " Newton iterations; "
                << std::setprecision(4) << "assembly " << solver.statistics().assembly
                << " s, factorisation " << solver.statistics().factorization << " s, solves "
                << solver.statistics().solve << " s\n"
                << "  wall time " << elapsed << " s, " << n_written << " surfaces written to "
                << context.output_directory << std::endl;
          }
        write_file_atomically(context.output_directory + "/summary.txt", summary.str());
        if (!failures.empty())
          throw CheckError(failures.front());
      }

    private:
      /// load_factor, newton_iterations, <point>_ux, _uy, _uz per monitor point, strain_energy
      std::vector<std::string>
      monitor_columns() const
      {
        std::vector<std::string> columns = {"load_factor", "newton_iterations"};
        for (const auto &m : scene.monitors)
          for (const char *c : {"_ux", "_uy", "_uz"})
            columns.push_back(m.name + c);
        columns.push_back("strain_energy");
        return columns;
      }

      ShellScene                  scene;
      std::unique_ptr<ShellModel> model;
      std::vector<int>            monitor_vertices;
    };

    VALVEFSI_REGISTER_PROBLEM(ShellStaticProblem,
                              "shell static",
                              "statics of a thin shell (Loop subdivision, Kirchhoff-Love) along a "
                              "load path; parameters in subsection shell.")
  } // namespace problems
} // namespace valvefsi
