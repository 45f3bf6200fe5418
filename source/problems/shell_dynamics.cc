// Problem "shell dynamics": one to three shells in time, with contact between and within them.
// A scene driver on shell::ShellDynamics: parsing, outputs, monitors, checkpoints and checks.
#include <valvefsi/core/checkpoint.h>
#include <valvefsi/core/csv.h>
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>
#include <valvefsi/core/problem.h>
#include <valvefsi/core/time_control.h>

#include <valvefsi/analysis/coaptation.h>
#include <valvefsi/analysis/shell_postprocessor.h>
#include <valvefsi/contact/contact_bodies.h>
#include <valvefsi/contact/rigid_walls.h>
#include <valvefsi/problems/shell_dynamics.h>
#include <valvefsi/shell/shell_dynamics.h>
#include <valvefsi/shell/shell_output.h>
#include <valvefsi/shell/shell_scene.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <set>
#include <sstream>

namespace valvefsi
{
  namespace problems
  {
    using contact::ContactStatistics;

    void
    ShellDynamicsProblem::run(const RunContext &context)
    {
      std::ostream &out = *context.screen;
      if (!context.is_root)
        return; // the shell solver is serial
      const auto start = std::chrono::steady_clock::now();

      std::vector<shell::ShellModel *> bodies;
      std::vector<Eigen::VectorXd>     mass, damping;
      double                           min_thickness = std::numeric_limits<double>::max();
      out << "valvefsi: shell dynamics, scene '" << context.scene_name << "'\n";
      for (unsigned int b = 0; b < models.size(); ++b)
        {
          const auto &sc   = scenes[b];
          const auto &mesh = models[b]->get_mesh();
          min_thickness    = std::min(min_thickness, sc.settings.thickness);
          Eigen::VectorXd m, c;
          shell::lumped_mass_and_damping(sc, *models[b], m, c);
          bodies.push_back(models[b].get());
          mass.push_back(m);
          damping.push_back(c);
          out << "  " << sc.name << ": " << sc.mesh_description << ", "
              << mesh.n_physical_vertices() << " vertices (+"
              << mesh.n_vertices() - mesh.n_physical_vertices() << " ghost), "
              << mesh.n_physical_triangles() << " elements, " << sc.material_name
              << (sc.settings.linear_kinematics ? ", linear kinematics" : "") << "\n"
              << "    area " << std::setprecision(8) << models[b]->reference_area() << ", mass "
              << m.sum() << "\n";
        }
      shell::ShellDynamics          dynamics(bodies, mass, damping, settings, load_curve);
      const shell::NewmarkSolver   &solver  = dynamics.solver();
      const shell::NewmarkSettings &newmark = settings.newmark;
      out << "  unknowns: " << solver.n_dofs() << ", dt = " << dt << ", end time " << end_time
          << (generalized_alpha
                ? ", generalized-alpha: alpha_m = " + std::to_string(newmark.alpha_m) +
                    ", alpha_f = " + std::to_string(newmark.alpha_f) + ","
                : ", Newmark")
          << " beta = " << newmark.beta << ", gamma = " << newmark.gamma
          << ", load curve: " << load_curve_text << std::endl;

      contact::ContactResponse *response         = contact_setup.response.get();
      contact::ContactSettings &contact_settings = contact_setup.settings;
      // the contact surfaces (their areas for the coaptation measure)
      contact::ContactBodies cb;
      if (response)
        {
          double                   mean_edge = 0.;
          std::vector<std::string> names;
          for (const auto &sc : scenes)
            names.push_back(sc.name);
          cb = contact::make_contact_bodies(body_models(),
                                            names,
                                            solver,
                                            contact_setup.limit_surface,
                                            mean_edge);
          if (contact_settings.search_distance == 0.)
            contact_settings.search_distance = 0.5 * mean_edge;
          if (contact_settings.touch_distance == 0.)
            contact_settings.touch_distance = 0.02 * mean_edge;
          response->initialize(cb, contact_settings);
          dynamics.set_coupling(response);
          out << "  contact: " << contact_setup.response_name << ", "
              << (contact_settings.self_contact ? "with" : "without") << " self-contact, "
              << (contact_settings.two_sided ? "two-sided" : "outer side")
              << (contact_setup.limit_surface ? ", on the limit surfaces" : "")
              << ", search distance " << contact_settings.search_distance << ", touch distance "
              << contact_settings.touch_distance << std::endl;
        }
      // a rigid wall around the response (which may be none)
      std::vector<std::string> body_names;
      for (const auto &sc : scenes)
        body_names.push_back(sc.name);
      std::unique_ptr<contact::RigidWalls> walls =
        contact::make_rigid_walls(contact_setup.wall, body_models(), body_names, solver, response);
      if (walls)
        {
          dynamics.set_coupling(walls.get());
          out << "  wall: " << walls->description() << std::endl;
        }
      dynamics.set_log(&out, verbose ? &out : nullptr);

      // initial state
      {
        shell::DynamicState s0;
        s0.u.setZero(solver.n_dofs());
        s0.v.setZero(solver.n_dofs());
        for (unsigned int b = 0; b < models.size(); ++b)
          {
            const auto &mesh = models[b]->get_mesh();
            if (scenes[b].initial_displacement)
              s0.u.segment(solver.offset(b), models[b]->n_dofs()) =
                models[b]->l2_projection(scenes[b].initial_displacement);
            if (scenes[b].initial_velocity_field)
              s0.v.segment(solver.offset(b), models[b]->n_dofs()) =
                models[b]->l2_projection(scenes[b].initial_velocity_field);
            else
              for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
                s0.v.segment<3>(solver.offset(b) + 3 * v) = scenes[b].initial_velocity;
            for (const auto &[dof, value] : models[b]->constrained_dofs())
              s0.u[solver.offset(b) + dof]                         = load_curve(0.) * value,
                                      s0.v[solver.offset(b) + dof] = 0.;
          }
        dynamics.initialize(s0, 0.);
        if (walls)
          walls->set_displacement(s0.u);
      }
      const shell::DynamicState &s = dynamics.state();

      // outputs; a restart into the directory of the run it continues keeps what that run
      // wrote up to the restart time
      const double keep_until = restart_file.empty() ? -1e300 : checkpoint_time + 1e-6 * dt;
      std::vector<std::unique_ptr<shell::ShellOutput>> writers;
      std::vector<std::unique_ptr<PvdSeries>>          pvds;
      std::vector<std::string>                         file_base;
      for (unsigned int b = 0; b < models.size(); ++b)
        {
          std::string base = scenes[b].name;
          std::replace(base.begin(), base.end(), ' ', '_');
          file_base.push_back(base);
          writers.push_back(
            std::make_unique<shell::ShellOutput>(*models[b], scenes[b].output_subdivisions));
          pvds.push_back(std::make_unique<PvdSeries>(context.output_directory + "/" + base + ".pvd",
                                                     keep_until));
        }
      unsigned int n_written = 0, frame = 0;

      // the postprocessors of 'time integration/postprocessors/list'
      analysis::ShellPostprocessorSetup setup;
      setup.models = body_models();
      for (const auto &sc : scenes)
        setup.body_names.push_back(sc.name);
      for (const auto &m : monitors)
        setup.monitor_points.push_back({m.body, m.name, m.vertex});
      for (unsigned int b = 0; b < scenes.size(); ++b)
        if (scenes[b].valve.valid)
          setup.valves.emplace_back(b, scenes[b].valve);
      setup.has_contact      = response != nullptr;
      setup.free_edge_id     = contact_setup.free_edge_id;
      setup.limit_surface    = contact_setup.limit_surface;
      setup.touch_distance   = response ? contact_settings.touch_distance : 0.;
      setup.min_thickness    = min_thickness;
      setup.output_directory = context.output_directory;
      setup.keep_until       = keep_until;
      const auto postprocessors =
        analysis::ShellPostprocessorRegistry::instance().create(postprocessor_list,
                                                                setup,
                                                                postprocessor_key);
      // the contact statistics and coaptation area of the last step and the deepest
      // penetrations so far
      ContactStatistics        stats;
      analysis::CoaptationArea coaptation;
      double                   max_pen_after = 0., max_pen_before = 0.;
      auto                     pp_state = [&](const shell::EnergyAccount *e) {
        return analysis::ShellPostprocessorState{dynamics,
                                                 load_curve(dynamics.time()),
                                                 e,
                                                 response ? &stats : nullptr,
                                                 max_pen_before,
                                                 max_pen_after,
                                                 response ? &coaptation : nullptr};
      };
      auto write_surfaces = [&](const double time) {
        for (const auto &p : postprocessors)
          p.second->write_files(pp_state(nullptr));
        for (unsigned int b = 0; b < models.size(); ++b)
          {
            std::ostringstream name;
            name << file_base[b] << "-" << std::setw(5) << std::setfill('0') << frame << ".vtu";
            writers[b]->write(context.output_directory + "/" + name.str(),
                              solver.body_part(s.u, b));
            pvds[b]->add(time, name.str());
            ++n_written;
          }
        ++frame;
      };

      std::vector<std::string> columns = {"time", "step", "newton_iterations", "load_factor"};
      for (const auto &p : postprocessors)
        for (const auto &c : p.second->columns())
          columns.push_back(c);
      require_columns(value_checks, columns, "time integration/checks/values");
      CsvMonitor csv(context.output_directory + "/monitor.csv", columns, keep_until);
      // the rows for the checks of 'values': those kept by a restart, then those written
      MonitorHistory history;
      if (!value_checks.empty() && csv.n_kept() > 0)
        {
          const auto table = read_csv_table(context.output_directory + "/monitor.csv");
          for (const auto &c : columns)
            if (table.count(c))
              history[c] = table.at(c);
        }
      if (!restart_file.empty())
        {
          if (csv.n_kept() > 0 || (!pvds.empty() && pvds[0]->n_kept() > 0))
            out << "  kept " << csv.n_kept() << " rows of monitor.csv and "
                << (pvds.empty() ? 0 : pvds[0]->n_kept())
                << " frames of the .pvd series up to t = " << checkpoint_time << std::endl;
          if (!csv.moved_to().empty())
            out << "  note: monitor.csv had other columns; moved to " << csv.moved_to()
                << std::endl;
        }
      double       E0    = solver.kinetic_energy(s.v) + solver.strain_energy(s.u);
      double       E_ref = std::abs(E0), max_drift = 0., max_kinetic = 0., kinetic = 0.;
      unsigned int total_newton            = 0;
      auto         take_contact_statistics = [&]() {
        if (!response)
          return;
        stats          = response->statistics();
        coaptation     = analysis::coaptation_area(cb, stats);
        max_pen_before = response->max_penetration_before();
        max_pen_after  = response->max_penetration_after();
      };
      // the output mark of the checkpoint (the time of the next surfaces)
      double saved_next_output = 0.;

      // checkpoint: the state at the end of a step, the time of the next surfaces and the
      // running sums of the summary
      auto save_checkpoint = [&](const double next_output) {
        const std::string file = context.output_directory + "/checkpoint.bin";
        {
          std::ofstream    f(file + ".part", std::ios::binary);
          CheckpointWriter w(f);
          const auto      &n = dynamics.counters();
          w << checkpoint_tag << body_sizes() << dynamics.time()
            << std::uint64_t(dynamics.step_number()) << std::uint64_t(frame) << next_output;
          dynamics.save(w); // u, v, a, F_ext and the work of loads, dampers, contact
          w << E0 << E_ref << max_drift << max_kinetic << max_pen_before << max_pen_after
            << std::uint64_t(total_newton) << std::uint64_t(n.cuts) << std::uint64_t(n.travel_cuts)
            << std::uint64_t(n.revisions) << contact_setup.response_name
            << std::uint64_t(stats.candidates) << std::uint64_t(stats.active)
            << std::uint64_t(stats.corrected) << std::uint64_t(stats.predicted)
            << coaptation.reference << coaptation.current << stats.max_penetration
            << stats.max_penetration_after << stats.energy_change << coaptation.body;
          // the response's part as one block, so that a restart with another response can
          // take the watched sides and skip the rest
          std::ostringstream part;
          if (response)
            {
              CheckpointWriter pw(part);
              response->save(pw);
            }
          w << part.str();
          analysis::save_states(postprocessors, w);
          w << checkpoint_end_tag;
          if (!f)
            throw std::runtime_error("cannot write the checkpoint " + file + ".part");
        }
        std::filesystem::rename(file + ".part", file);
      };
      if (!restart_file.empty())
        {
          // header and end checked by the constructor
          std::istringstream         f(restart_data);
          CheckpointReader           r(f, restart_file);
          std::string                tag, name;
          std::vector<std::uint64_t> sizes;
          double                     time = 0.;
          std::uint64_t              n_step, n_frame, n_newton, n_cuts, n_travel, n_revisions;
          std::uint64_t              n_candidates, n_active, n_corrected, n_predicted;
          r >> tag >> sizes >> time >> n_step >> n_frame >> saved_next_output;
          dynamics.load(r);
          r >> E0 >> E_ref >> max_drift >> max_kinetic >> max_pen_before >> max_pen_after >>
            n_newton >> n_cuts >> n_travel >> n_revisions >> name >> n_candidates >> n_active >>
            n_corrected >> n_predicted >> coaptation.reference >> coaptation.current >>
            stats.max_penetration >> stats.max_penetration_after >> stats.energy_change >>
            coaptation.body;
          stats.candidates          = n_candidates;
          stats.active              = n_active;
          stats.corrected           = n_corrected;
          stats.predicted           = n_predicted;
          const bool  same_response = name == contact_setup.response_name;
          std::string part;
          r >> part;
          if (response && !part.empty())
            {
              std::istringstream pin(part);
              CheckpointReader   pr(pin, restart_file);
              response->load(pr, same_response);
            }
          if (response)
            response->set_statistics(stats, max_pen_before, max_pen_after);
          if (!same_response)
            out << "  note: the checkpoint was written with contact response '" << name
                << "'; continuing with '" << contact_setup.response_name
                << "' (the sides of watched pairs are kept, the rest of the response's state "
                   "starts afresh)"
                << std::endl;
          // the states of the postprocessors by name (one not in the checkpoint starts afresh)
          analysis::load_states(postprocessors, r);
          r >> tag;
          if (tag != checkpoint_end_tag)
            throw InputError("time integration/restart file: '" + restart_file +
                             "' is corrupt (its parts do not add up)");
          if (walls) // the deepest penetration counts from the restart on
            walls->set_displacement(dynamics.displacement());
          dynamics.set_time_and_step(time, n_step);
          dynamics.set_counters({static_cast<unsigned int>(n_cuts),
                                 static_cast<unsigned int>(n_travel),
                                 static_cast<unsigned int>(n_revisions)});
          frame        = n_frame;
          total_newton = n_newton;
          if (output_interval > 0.)
            saved_next_output = std::max(saved_next_output, time + 0.5 * output_interval);
          out << "  restart from " << restart_file << " at t = " << time << " (step " << n_step
              << ")" << std::endl;
          // frame numbers after those of the kept frames (the stopped run may have written
          // its last state after the checkpoint), so that no listed file is overwritten
          for (const auto &p : pvds)
            for (const std::string &f : p->kept_files())
              {
                const auto dash = f.rfind('-'), dot = f.rfind(".vtu");
                if (dash != std::string::npos && dot != std::string::npos && dot > dash + 1 &&
                    std::all_of(f.begin() + dash + 1, f.begin() + dot, ::isdigit))
                  frame = std::max<unsigned int>(frame, std::stoul(f.substr(dash + 1)) + 1);
              }
        }
      // the clock: end after a whole number of steps (to the end time rounded to a multiple of
      // dt), monitor rows every 'monitor every' steps, surfaces every 'output interval' and
      // checkpoints every 'checkpoint interval' of simulated time (and after the last step),
      // progress lines every 'progress every' steps
      const double       restart_time = dynamics.time();
      const unsigned int restart_step = dynamics.step_number();
      const unsigned int n_steps =
        restart_step + std::max(1., std::round((end_time - restart_time) / dt));
      TimeControl::Settings time_settings;
      time_settings.time_step                = dt;
      time_settings.end_time                 = restart_time + (n_steps - restart_step) * dt;
      time_settings.max_steps                = n_steps;
      time_settings.monitor_interval         = monitor_every;
      time_settings.output_interval          = 0;
      time_settings.output_time_interval     = output_interval;
      time_settings.checkpoint_time_interval = checkpoint_interval;
      time_settings.progress_interval        = progress_every;
      TimeControl clock(time_settings, restart_time);
      if (!restart_file.empty())
        clock.set_next_output_time(saved_next_output);

      auto monitor_row = [&](const unsigned int iterations, const bool write = true) {
        const double        t   = dynamics.time();
        std::vector<double> row = {t,
                                   double(dynamics.step_number()),
                                   double(iterations),
                                   load_curve(t)};
        // the running energy sums of the checks, then the postprocessors' columns
        const shell::EnergyAccount e = dynamics.energy();
        kinetic                      = e.kinetic;
        max_kinetic                  = std::max(max_kinetic, kinetic);
        E_ref                        = std::max({E_ref, kinetic, e.strain});
        max_drift                    = std::max(max_drift, std::abs(e.total() - E0));
        const auto state             = pp_state(&e);
        for (const auto &p : postprocessors)
          p.second->execute(state, row);
        if (write)
          {
            csv.add_row(row);
            if (!value_checks.empty())
              for (unsigned int i = 0; i < columns.size(); ++i)
                history[columns[i]].push_back(row[i]);
          }
        return row;
      };
      // exact-solution checks sample every step
      auto sample_exact = [&]() {
        const double t = dynamics.time();
        for (auto &c : exact)
          {
            if (t < c.start - 1e-12 * end_time)
              continue;
            const auto &m = *std::find_if(monitors.begin(), monitors.end(), [&](const auto &x) {
              return x.name == c.monitor;
            });
            const Eigen::VectorXd ub = solver.body_part(s.u, m.body);
            const double          u =
              (models[m.body]->limit_point(m.vertex, ub) -
               models[m.body]->limit_point(m.vertex, Eigen::VectorXd()))[c.component];
            const double ue = c.f->value(dealii::Point<1>(t));
            c.max_error     = std::max(c.max_error, std::abs(u - ue));
            c.max_value     = std::max(c.max_value, std::abs(ue));
          }
      };

      // the state at the start; a resumed series has it already (the row and frame that the
      // stopped run wrote at the restart time)
      const auto resumed = [&](const double last) {
        return std::abs(last - dynamics.time()) <= 1e-6 * dt;
      };
      monitor_row(0, !resumed(csv.last_kept_value()));
      sample_exact();
      if (pvds.empty() || !resumed(pvds[0]->last_kept_time()))
        write_surfaces(dynamics.time());

      if (std::abs(time_settings.end_time - end_time) > 1e-9 * end_time)
        out << "  note: end time " << end_time << " is not a multiple of dt; running "
            << n_steps - restart_step << " steps to t = " << time_settings.end_time << std::endl;
      const auto wall = [&]() {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      };
      while (clock.running(dynamics.time(), dynamics.step_number()))
        {
          unsigned int iterations = 0;
          try
            {
              iterations = dynamics.advance(dt);
            }
          catch (const SolverError &)
            {
              // keep what was written and put the last good state on disk
              take_contact_statistics();
              write_surfaces(dynamics.time());
              if (checkpoint_interval > 0.)
                save_checkpoint(clock.next_output_time());
              throw;
            }
          take_contact_statistics();
          const unsigned int step = dynamics.step_number();
          const double       t    = dynamics.time();
          total_newton += iterations;
          sample_exact();
          const bool last = clock.is_last(t, step);
          if (clock.monitor_due(step) || last)
            monitor_row(iterations);
          if (clock.progress_due(step, wall(), last))
            {
              std::ostringstream line;
              line << "  step " << std::setw(6) << step << "  t = " << std::setprecision(6)
                   << std::setw(10) << t << "  E_kin = " << std::setprecision(5) << kinetic;
              if (response)
                line << "  contacts " << stats.active << "  area " << coaptation.reference;
              if (!context.test_mode)
                {
                  const double el = wall();
                  line << "  newton " << iterations << "  wall " << std::setprecision(3) << el
                       << " s  ETA " << clock.eta(el, t) << " s";
                }
              out << line.str() << std::endl;
            }
          if (clock.output_due(t, step))
            write_surfaces(t);
          if (clock.checkpoint_due(t, step))
            save_checkpoint(clock.next_output_time());
        }
      if (output_interval == 0. || frame == 0 || pvds.empty())
        write_surfaces(dynamics.time());

      // summary and checks
      const unsigned int step      = dynamics.step_number();
      const double       t         = dynamics.time();
      const auto        &n         = dynamics.counters();
      const double       W_contact = dynamics.energy().coupling_work;
      std::ostringstream summary;
      summary << "scene: " << context.scene_name
              << "\nproblem: shell dynamics\nbodies: " << models.size()
              << "\nunknowns: " << solver.n_dofs() << "\nsteps: " << step
              << "\nfinal time: " << std::setprecision(10) << t << "\n";
      std::vector<std::string> failures;
      auto                     report = [&](const std::string &text, const bool ok) {
        out << "  " << text << std::endl;
        summary << text << "\n";
        if (!ok)
          failures.push_back(text);
      };
      {
        std::ostringstream l;
        l << "energy: initial " << std::setprecision(8) << E0 << ", max drift of the total "
          << std::setprecision(3) << std::scientific << max_drift / std::max(E_ref, 1e-300)
          << std::defaultfloat << " (relative to " << std::setprecision(6) << E_ref
          << "), work of the contact response " << W_contact;
        report(l.str(), true);
      }
      if (energy_tolerance > 0.)
        {
          const double       drift = max_drift / std::max(E_ref, 1e-300);
          std::ostringstream l;
          l << "check energy drift: " << std::setprecision(3) << std::scientific << drift
            << std::defaultfloat << " (tolerance " << energy_tolerance << ") "
            << (drift <= energy_tolerance ? "ok" : "FAILED");
          report(l.str(), drift <= energy_tolerance);
        }
      for (const auto &c : exact)
        {
          const double       e = c.max_error / std::max(c.max_value, 1e-300);
          std::ostringstream l;
          l << "check " << c.monitor << " u" << char('x' + c.component) << " vs " << c.expression
            << " for t >= " << c.start << ": max error " << std::setprecision(3) << std::scientific
            << e << std::defaultfloat << " of max " << std::setprecision(6) << c.max_value
            << " (tolerance " << c.tolerance << ") " << (e <= c.tolerance ? "ok" : "FAILED");
          report(l.str(), e <= c.tolerance);
        }
      {
        const shell::EnergyAccount e     = dynamics.energy();
        const auto                 state = pp_state(&e);
        for (const auto &p : postprocessors)
          for (const std::string &line : p.second->summary(state))
            report(line, true);
      }
      if (area_expected >= 0.)
        {
          const double       area = area_deformed ? coaptation.current : coaptation.reference;
          const double       e    = std::abs(area - area_expected) / area_expected;
          std::ostringstream l;
          l << "check " << (area_deformed ? "deformed " : "")
            << "coaptation area: " << std::setprecision(6) << area << ", expected " << area_expected
            << ", relative error " << std::setprecision(3) << e << " (tolerance " << area_tolerance
            << ") " << (e <= area_tolerance ? "ok" : "FAILED");
          report(l.str(), e <= area_tolerance);
        }
      if (walls)
        {
          std::ostringstream l;
          l << "wall: deepest penetration " << std::setprecision(4) << walls->max_penetration_seen()
            << " m, at the end " << walls->statistics().active << " nodes behind it, stored energy "
            << walls->statistics().stored << " J";
          report(l.str(), true);
        }
      if (penetration_tolerance > 0.)
        {
          const double       p = max_pen_after / min_thickness;
          std::ostringstream l;
          l << "check penetration: " << std::setprecision(3) << p << " of the thickness (bound "
            << penetration_tolerance << ") " << (p <= penetration_tolerance ? "ok" : "FAILED");
          report(l.str(), p <= penetration_tolerance);
        }
      if (rest_tolerance > 0.)
        {
          const double       r = kinetic / std::max(max_kinetic, 1e-300);
          std::ostringstream l;
          l << "check rest: final kinetic energy " << std::setprecision(3) << r
            << " of its maximum (bound " << rest_tolerance << ") "
            << (r <= rest_tolerance ? "ok" : "FAILED");
          report(l.str(), r <= rest_tolerance);
        }
      for (const auto &f :
           report_checks(value_checks, history, value_check_start, 1., out, &summary))
        failures.push_back("check " + f + " FAILED");
      if (!context.test_mode)
        {
          const double       el = wall();
          std::ostringstream split;
          solver.statistics().print(split);
          summary << "newton iterations: " << total_newton << "\n"
                  << split.str() << "step cuts: " << n.cuts
                  << "\nstep cuts for the travel limit: " << n.travel_cuts
                  << "\nsteps solved again with revised contact pairs: " << n.revisions
                  << "\nwall time: " << el << " s\n";
          out << "  " << step << " steps, " << total_newton << " Newton iterations, " << n.cuts
              << " step cuts (+" << n.travel_cuts << " for the travel limit), " << n.revisions
              << " steps solved again with revised contact pairs; assembly " << std::setprecision(4)
              << solver.statistics().assembly << " s, factorisation "
              << solver.statistics().factorization << " s, solves " << solver.statistics().solve
              << " s, wall time " << std::setprecision(4) << el << " s, " << n_written
              << " surfaces written to " << context.output_directory << std::endl;
        }
      write_file_atomically(context.output_directory + "/summary.txt", summary.str());
      if (!failures.empty())
        throw CheckError(failures.front());
    }

    VALVEFSI_REGISTER_PROBLEM(ShellDynamicsProblem,
                              "shell dynamics",
                              "dynamics of one to three thin shells (Newmark, lumped mass and "
                              "damping) with optional contact; parameters in subsections shell, "
                              "shell 2, shell 3, time integration and contact.")
  } // namespace problems
} // namespace valvefsi
