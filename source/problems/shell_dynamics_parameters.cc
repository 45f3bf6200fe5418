// Parameters of the problem "shell dynamics": `subsection time integration` (the bodies, the
// scheme and its step control, outputs, checkpoints, checks). The shells and the contact declare
// their own subsections.
#include <valvefsi/core/checks.h>
#include <valvefsi/core/csv.h>
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/expression.h>
#include <valvefsi/core/parameters.h>
#include <valvefsi/core/problem.h>

#include <valvefsi/analysis/shell_postprocessor.h>
#include <valvefsi/problems/shell_dynamics.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

namespace valvefsi
{
  namespace problems
  {
    using namespace dealii::Patterns;

    namespace
    {
      void
      declare_dynamics_parameters(dealii::ParameterHandler &prm)
      {
        prm.enter_subsection("time integration");
        prm.declare_entry("bodies",
                          "shell",
                          Anything(),
                          "Comma-separated shell subsections that take part: shell, shell 2, "
                          "shell 3.");
        prm.declare_entry("end time", "1", Double(0.), "Final time (s).");
        prm.declare_entry("time step", "1e-3", Double(0.), "Time step dt (s).");
        prm.declare_entry("scheme",
                          "newmark",
                          Selection("newmark|generalized-alpha"),
                          "newmark: beta and gamma below (thesis 2.2.2); generalized-alpha: "
                          "Chung and Hulbert's scheme with the spectral radius below (second "
                          "order, damps the highest frequencies; beta and gamma are derived "
                          "from the spectral radius and the entries below are ignored).");
        prm.declare_entry("beta", "0.25", Double(0.), "Newmark beta (0.25: trapezoidal rule).");
        prm.declare_entry("gamma",
                          "0.5",
                          Double(0.5),
                          "Newmark gamma (0.5: no numerical damping; above 0.5 the scheme damps "
                          "and is first order).");
        prm.declare_entry("spectral radius",
                          "0.8",
                          Double(0., 1.),
                          "Generalized-alpha: amplification of the highest frequencies per step "
                          "(1: no damping, as the trapezoidal rule; 0: annihilated in one "
                          "step). alpha_m = (2 rho - 1) / (rho + 1), alpha_f = rho / (rho + 1), "
                          "gamma = 1/2 - alpha_m + alpha_f, beta = (1 - alpha_m + alpha_f)^2 / 4.");
        prm.declare_entry("max iterations", "20", Integer(1), "Newton iterations per step.");
        prm.declare_entry("backtrack growth",
                          "4",
                          Double(0.),
                          "Damped Newton: an update that makes the residual grow by more than "
                          "this factor, or leaves the material's range, is halved (up to 8 "
                          "times). 0: plain Newton.");
        prm.declare_entry("tolerance",
                          "1e-8",
                          Double(0.),
                          "Newton tolerance relative to max(|F_int|, |F_ext|, |M a|, |C v|).");
        prm.declare_entry("max step cuts",
                          "4",
                          Integer(0, 12),
                          "A step whose Newton iteration fails is done as two halves, at most "
                          "this many times nested.");
        prm.declare_entry("load curve",
                          "1",
                          Anything(),
                          "Load factor lambda(t) that multiplies every load and prescribed "
                          "displacement: a muParser expression in t.");
        prm.declare_entry("load curve file",
                          "",
                          Anything(),
                          "Alternative: CSV file (time, value), linearly interpolated and "
                          "repeated with its last time as period if 'periodic load curve'; "
                          "relative to the parameter file.");
        prm.declare_entry("load curve scale",
                          "1",
                          Double(),
                          "Factor on the values of the load curve file.");
        prm.declare_entry("periodic load curve", "false", Bool(), "Repeat the load curve file.");
        prm.declare_entry("output interval",
                          "0",
                          Double(0.),
                          "Write the surfaces every this much time (0: first and last only).");
        prm.declare_entry("monitor every",
                          "1",
                          Integer(1),
                          "Write a monitor.csv row every n steps.");
        prm.declare_entry("progress every",
                          "100",
                          Integer(1),
                          "Print a progress line every n steps.");
        prm.declare_entry("verbose iterations", "false", Bool(), "Print every Newton residual.");
        prm.declare_entry("checkpoint interval",
                          "0",
                          Double(0.),
                          "Write the state (displacements, velocities, accelerations, energy "
                          "sums, contact sides) to checkpoint.bin in the output directory every "
                          "this much time, after the last step and at a solver failure (the "
                          "last good state; 0: never). The file is replaced atomically.");
        prm.declare_entry("restart file",
                          "",
                          Anything(),
                          "Continue from a checkpoint (relative to the parameter file) to 'end "
                          "time' instead of starting at t = 0. The scene must have the same "
                          "bodies and nets; time step, damping, contact and solver settings may "
                          "differ (to study a late phase without repeating the early one; another "
                          "contact response takes only the sides of the watched pairs). The "
                          "restarted run continues monitor.csv, regions.csv and the .pvd series "
                          "of its output directory: rows and frames from before the restart time "
                          "are kept (all of them in a new directory start afresh; a monitor.csv "
                          "with other columns is moved to monitor.csv.before-restart), frame "
                          "numbers continue, later ones are replaced; the penetration and energy "
                          "checks include the maxima carried in the checkpoint, the exact "
                          "displacement check covers the restarted part only.");
        prm.enter_subsection("postprocessors");
        prm.declare_entry(
          "list",
          "automatic",
          Anything(),
          "Shell postprocessors, separated by commas, in the order of their monitor.csv "
          "columns (after time, step, newton_iterations, load_factor); 'automatic': every "
          "postprocessor the scene has the settings for (monitor displacements, energies, "
          "contact statistics, region strains, free edge gaps in this order). Available:" +
            analysis::ShellPostprocessorRegistry::instance().documentation());
        prm.leave_subsection();
        prm.enter_subsection("checks");
        prm.declare_entry("values",
                          "",
                          Anything(),
                          "Checks of monitor.csv columns, 'column : expected : tolerance ; ...' "
                          "(the syntax of fluid/checks/values): the final value, or "
                          "'max(column)' / 'min(column)' over the rows from 'values start "
                          "time' on, or 'strouhal(column)': the frequency (Hz) of the column's "
                          "oscillation. Relative tolerance (absolute if expected = 0; an expected "
                          "'>= b' or '<= b' is a bound with an absolute tolerance). A failed "
                          "check exits with status 4.");
        prm.declare_entry("values start time",
                          "0",
                          Double(0),
                          "Start of the window of the max, min and strouhal checks of "
                          "'values'.");
        prm.declare_entry("exact displacement",
                          "",
                          Anything(),
                          "'point : component : expression in t : start time : tolerance ; ...': "
                          "max |u - u_exact| over t >= start time, relative to max |u_exact| "
                          "there; exit 4 above the tolerance.");
        prm.declare_entry("energy tolerance",
                          "0",
                          Double(0.),
                          "If > 0: max |E_total(t) - E_total(0)| relative to the largest kinetic, "
                          "strain or initial total energy must stay below it.");
        prm.declare_entry("final contact area",
                          "",
                          Anything(),
                          "'expected : relative tolerance [: deformed]' for the coaptation area "
                          "at the end (with 'deformed': the area in the current configuration).");
        prm.declare_entry("max penetration",
                          "0",
                          Double(0.),
                          "If > 0: the deepest penetration left after the contact response, "
                          "relative to the smallest thickness, must stay below it.");
        prm.declare_entry("final kinetic energy",
                          "0",
                          Double(0.),
                          "If > 0: kinetic energy at the end relative to its maximum must stay "
                          "below it (the body has come to rest).");
        prm.leave_subsection();
        prm.leave_subsection();
      }

      const bool registered = ModuleParameters::add("shell dynamics", declare_dynamics_parameters);
    } // namespace

    ShellDynamicsProblem::ShellDynamicsProblem(dealii::ParameterHandler &prm)
    {
      if (prm.get_integer("dimension") != 3)
        throw InputError("problem 'shell dynamics': shells are surfaces in 3D space; set "
                         "dimension = 3");
      prm.enter_subsection("time integration");
      std::set<std::string> seen;
      for (const auto &name : split(prm.get("bodies"), ','))
        {
          if (name != "shell" && name != "shell 2" && name != "shell 3")
            throw InputError("time integration/bodies: unknown body '" + name +
                             "' (use shell, shell 2, shell 3)");
          if (!seen.insert(name).second)
            throw InputError("time integration/bodies: '" + name + "' listed twice");
          body_names.push_back(name);
        }
      if (body_names.empty())
        throw InputError("time integration/bodies: no body");
      end_time = prm.get_double("end time");
      dt       = prm.get_double("time step");
      if (!(dt > 0.) || !(end_time > 0.))
        throw InputError("time integration: 'time step' and 'end time' must be > 0");
      shell::NewmarkSettings &newmark = settings.newmark;
      newmark.beta                    = prm.get_double("beta");
      newmark.gamma                   = prm.get_double("gamma");
      generalized_alpha               = prm.get("scheme") == "generalized-alpha";
      if (generalized_alpha)
        newmark.set_generalized_alpha(prm.get_double("spectral radius"));
      newmark.max_iterations   = prm.get_integer("max iterations");
      newmark.tolerance        = prm.get_double("tolerance");
      newmark.backtrack_growth = prm.get_double("backtrack growth");
      settings.max_cuts        = prm.get_integer("max step cuts");
      output_interval          = prm.get_double("output interval");
      monitor_every            = prm.get_integer("monitor every");
      progress_every           = prm.get_integer("progress every");
      verbose                  = prm.get_bool("verbose iterations");
      checkpoint_interval      = prm.get_double("checkpoint interval");
      if (!prm.get("restart file").empty())
        {
          restart_file = scene_file(prm.get("restart file"));
          if (!std::filesystem::is_regular_file(restart_file))
            throw InputError("time integration/restart file: no file '" + restart_file + "'");
        }
      if (!prm.get("load curve file").empty())
        {
          const std::string file = scene_file(prm.get("load curve file"));
          auto table = std::make_shared<Waveform>(file, 1, prm.get_bool("periodic load curve"));
          const double sc = prm.get_double("load curve scale");
          load_curve      = [table, sc](double t) { return sc * table->value(t); };
          load_curve_text = "table " + std::filesystem::path(file).filename().string();
        }
      else
        {
          std::shared_ptr<dealii::FunctionParser<1>> f =
            parse_function<1>(prm.get("load curve"), 1, "t", false, "time integration/load curve");
          load_curve      = [f](double t) { return f->value(dealii::Point<1>(t)); };
          load_curve_text = prm.get("load curve");
        }
      prm.enter_subsection("postprocessors");
      postprocessor_list = split(prm.get("list"), ',');
      analysis::ShellPostprocessorRegistry::instance().check_names(postprocessor_list,
                                                                   postprocessor_key);
      prm.leave_subsection();
      prm.enter_subsection("checks");
      energy_tolerance      = prm.get_double("energy tolerance");
      penetration_tolerance = prm.get_double("max penetration");
      rest_tolerance        = prm.get_double("final kinetic energy");
      if (!prm.get("final contact area").empty())
        {
          const auto parts = split(prm.get("final contact area"), ':');
          if (parts.size() < 2 || parts.size() > 3 || (parts.size() == 3 && parts[2] != "deformed"))
            throw InputError("time integration/checks/final contact area: expected "
                             "'expected : tolerance' or 'expected : tolerance : deformed'");
          area_expected  = parse_double(parts[0], "time integration/checks/final contact area");
          area_tolerance = parse_double(parts[1], "time integration/checks/final contact area");
          area_deformed  = parts.size() == 3;
        }
      exact_text        = prm.get("exact displacement");
      value_checks      = parse_monitor_checks(prm.get("values"), "time integration/checks/values");
      value_check_start = prm.get_double("values start time");
      prm.leave_subsection();
      prm.leave_subsection();

      for (const auto &name : body_names)
        scenes.push_back(shell::parse_shell_body(prm, scene_directory(), name));
      for (unsigned int b = 0; b < scenes.size(); ++b)
        {
          const auto &sc = scenes[b];
          if (!(sc.density > 0.))
            throw InputError(sc.name + "/density: a dynamic run needs a density > 0");
          models.push_back(std::make_unique<shell::ShellModel>(sc.mesh, sc.material, sc.settings));
          for (const auto &m : sc.monitors)
            monitors.push_back({b, m.name, models.back()->nearest_vertex(m.position)});
        }
      for (const auto &item : split(exact_text, ';'))
        {
          const auto        parts = split(item, ':');
          const std::string key   = "time integration/checks/exact displacement";
          if (parts.size() != 5)
            throw InputError("parameter '" + key + "': entry '" + item +
                             "' must read 'point : component : expression : start : tol'");
          ExactCheck c;
          c.monitor                            = parts[0];
          const std::vector<std::string> comps = {"ux", "uy", "uz"};
          c.component = std::find(comps.begin(), comps.end(), parts[1]) - comps.begin();
          if (c.component > 2)
            throw InputError("parameter '" + key + "': component '" + parts[1] +
                             "' is not ux, uy or uz");
          if (std::none_of(monitors.begin(), monitors.end(), [&](const auto &m) {
                return m.name == c.monitor;
              }))
            throw InputError("parameter '" + key + "': no monitor point '" + c.monitor + "'");
          c.expression = parts[2];
          c.f          = parse_function<1>(c.expression, 1, "t", false, key);
          c.start      = parse_double(parts[3], key);
          c.tolerance  = parse_double(parts[4], key);
          exact.push_back(c);
        }

      contact_setup       = contact::parse_parameters(prm);
      settings.max_travel = contact_setup.max_travel;

      if (!restart_file.empty())
        {
          // read and check the checkpoint now, before anything is written
          std::ifstream      f(restart_file, std::ios::binary);
          std::ostringstream buffer;
          buffer << f.rdbuf();
          restart_data           = buffer.str();
          const std::string what = "time integration/restart file: '" + restart_file + "' ";
          if (restart_data.size() < checkpoint_end_tag.size() ||
              restart_data.compare(restart_data.size() - checkpoint_end_tag.size(),
                                   checkpoint_end_tag.size(),
                                   checkpoint_end_tag) != 0)
            throw InputError(what + "is not a complete shell dynamics checkpoint");
          std::istringstream         in(restart_data);
          CheckpointReader           r(in, restart_file);
          std::string                tag;
          std::vector<std::uint64_t> sizes;
          r >> tag;
          if (tag != checkpoint_tag)
            throw InputError(what + "is not a shell dynamics checkpoint of this version");
          r >> sizes;
          const std::vector<std::uint64_t> here = body_sizes();
          if (sizes != here)
            throw InputError(what + "holds other bodies or nets than this scene (" +
                             std::to_string(sizes.size()) + " bodies with " +
                             std::to_string(std::accumulate(sizes.begin(), sizes.end(), 0ul)) +
                             " unknowns; here " + std::to_string(here.size()) + " with " +
                             std::to_string(std::accumulate(here.begin(), here.end(), 0ul)) + ")");
          double time = 0.;
          r >> time;
          checkpoint_time = time;
          if (!(end_time > time + 0.5 * dt))
            throw InputError(what + "ends at t = " + std::to_string(time) +
                             ", not before the end time " + std::to_string(end_time));
        }
    }
  } // namespace problems
} // namespace valvefsi
