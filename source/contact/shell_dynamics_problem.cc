// Problem "shell dynamics": one to three shells in time, with contact between and within them.
#include <valvefsi/core/checkpoint.h>
#include <valvefsi/core/csv.h>
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/expression.h>
#include <valvefsi/core/output.h>
#include <valvefsi/core/parameters.h>
#include <valvefsi/core/problem.h>

#include <valvefsi/contact/response.h>
#include <valvefsi/shell/newmark.h>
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
  namespace contact
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;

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
        prm.enter_subsection("checks");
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

        prm.enter_subsection("contact");
        ContactResponseRegistry::instance().declare(prm,
                                                    "response",
                                                    "none",
                                                    "contact response (none: no contact search)");
        prm.declare_entry("self contact",
                          "false",
                          Bool(),
                          "Also search contacts of a body with itself (not within two rings of "
                          "a node, and only between surfaces that face each other).");
        prm.declare_entry("sides",
                          "both",
                          Selection("both|outer"),
                          "both: a node contacts a triangle from whichever side it comes "
                          "(two-sided thin shells); outer: only from the side the triangle "
                          "normal points to (thesis 2.3).");
        prm.declare_entry("search distance",
                          "0",
                          Double(0.),
                          "Pairs closer than this at the start of a step are watched during it; "
                          "must exceed the distance a node travels per step (0: half the mean "
                          "control-net edge length).");
        prm.declare_entry("free edge",
                          "-1",
                          Integer(-1),
                          "Boundary id of free edges (valve leaflets) whose gap to the other "
                          "parts of the bodies goes into monitor.csv (-1: none).");
        prm.declare_entry("surface",
                          "control net",
                          Selection("control net|limit"),
                          "Contact nodes and triangles: the control vertices and triangles of "
                          "the control nets (thesis 2.3), or the limit points of the control "
                          "vertices (the Loop limit stencil; forces, projections and velocity "
                          "changes are spread over the stencil's control vertices). On coarse "
                          "curved nets the two differ by a few per cent of the curvature radius.");
        prm.declare_entry("max travel",
                          "0.5",
                          Double(0.),
                          "A converged step in which a vertex moved further than this fraction "
                          "of the search distance is repeated as two half steps (at most 'max "
                          "step cuts' deep), so that a node and a triangle cannot approach each "
                          "other by more than the search distance unwatched (0: no limit, a "
                          "warning only).");
        prm.declare_entry("touch distance",
                          "0",
                          Double(0.),
                          "Nodes closer than this to a watched triangle count as touching for the "
                          "coaptation area (0: 2 % of the mean edge length).");
        prm.leave_subsection();
      }

      // first and last item of a checkpoint file (a file cut short lacks the last)
      const std::string checkpoint_tag     = "valvefsi shell dynamics checkpoint 3";
      const std::string checkpoint_end_tag = "end of checkpoint";

      const bool dynamics_parameters_registered =
        ModuleParameters::add("shell dynamics", declare_dynamics_parameters);

      struct ExactCheck
      {
        std::string                                monitor;
        int                                        component;
        std::string                                expression;
        std::shared_ptr<dealii::FunctionParser<1>> f;
        double                                     start, tolerance;
        double                                     max_error = 0., max_value = 0.;
      };
    } // namespace

    /**
     * Dynamics of one to three shells (thesis 2.2.2): lumped masses and dampers, Newmark's
     * method with Newton iterations, optional contact (detection of 2.3 with a registered
     * response). Writes per body a .pvd series of limit surfaces, monitor.csv (time, monitor
     * displacements, energies, contact statistics), summary.txt, and evaluates the checks.
     */
    class ShellDynamicsProblem : public Problem
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &)
      {}

      explicit ShellDynamicsProblem(dealii::ParameterHandler &prm)
      {
        (void)dynamics_parameters_registered;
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
        newmark.beta      = prm.get_double("beta");
        newmark.gamma     = prm.get_double("gamma");
        generalized_alpha = prm.get("scheme") == "generalized-alpha";
        if (generalized_alpha)
          {
            const double rho = prm.get_double("spectral radius");
            newmark.alpha_m  = (2. * rho - 1.) / (rho + 1.);
            newmark.alpha_f  = rho / (rho + 1.);
            newmark.gamma    = 0.5 - newmark.alpha_m + newmark.alpha_f;
            newmark.beta     = 0.25 * std::pow(1. - newmark.alpha_m + newmark.alpha_f, 2);
          }
        newmark.max_iterations   = prm.get_integer("max iterations");
        newmark.tolerance        = prm.get_double("tolerance");
        newmark.backtrack_growth = prm.get_double("backtrack growth");
        max_cuts                 = prm.get_integer("max step cuts");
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
              parse_function<1>(prm.get("load curve"),
                                1,
                                "t",
                                false,
                                "time integration/load curve");
            load_curve      = [f](double t) { return f->value(dealii::Point<1>(t)); };
            load_curve_text = prm.get("load curve");
          }
        prm.enter_subsection("checks");
        energy_tolerance      = prm.get_double("energy tolerance");
        penetration_tolerance = prm.get_double("max penetration");
        rest_tolerance        = prm.get_double("final kinetic energy");
        if (!prm.get("final contact area").empty())
          {
            const auto parts = split(prm.get("final contact area"), ':');
            if (parts.size() < 2 || parts.size() > 3 ||
                (parts.size() == 3 && parts[2] != "deformed"))
              throw InputError("time integration/checks/final contact area: expected "
                               "'expected : tolerance' or 'expected : tolerance : deformed'");
            area_expected  = parse_double(parts[0], "time integration/checks/final contact area");
            area_tolerance = parse_double(parts[1], "time integration/checks/final contact area");
            area_deformed  = parts.size() == 3;
          }
        exact_text = prm.get("exact displacement");
        prm.leave_subsection();
        prm.leave_subsection();

        for (const auto &name : body_names)
          scenes.push_back(shell::parse_shell_body(prm, scene_directory(), name));
        for (unsigned int b = 0; b < scenes.size(); ++b)
          {
            const auto &sc = scenes[b];
            if (!(sc.density > 0.))
              throw InputError(sc.name + "/density: a dynamic run needs a density > 0");
            models.push_back(
              std::make_unique<shell::ShellModel>(sc.mesh, sc.material, sc.settings));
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

        prm.enter_subsection("contact");
        response_name = prm.get("response");
        if (response_name != "none")
          {
            response = ContactResponseRegistry::instance().create(prm, "response");
            contact_settings.self_contact    = prm.get_bool("self contact");
            contact_settings.two_sided       = prm.get("sides") == "both";
            contact_settings.search_distance = prm.get_double("search distance");
            contact_settings.touch_distance  = prm.get_double("touch distance");
            max_travel                       = prm.get_double("max travel");
            limit_surface_contact            = prm.get("surface") == "limit";
          }
        free_edge_id = prm.get_integer("free edge");
        prm.leave_subsection();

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
                               std::to_string(std::accumulate(here.begin(), here.end(), 0ul)) +
                               ")");
            double time = 0.;
            r >> time;
            checkpoint_time = time;
            if (!(end_time > time + 0.5 * dt))
              throw InputError(what + "ends at t = " + std::to_string(time) +
                               ", not before the end time " + std::to_string(end_time));
          }
      }

      void
      run(const RunContext &context) override;

    private:
      /// Unknowns per body (the checkpoint's fingerprint of the nets).
      std::vector<std::uint64_t>
      body_sizes() const
      {
        std::vector<std::uint64_t> n;
        for (const auto &m : models)
          n.push_back(m->n_dofs());
        return n;
      }

      struct Monitor
      {
        unsigned int body;
        std::string  name;
        int          vertex;
      };

      ContactBodies
      make_contact_bodies(const shell::NewmarkSolver &solver, double &mean_edge) const;

      std::vector<std::string>                        body_names;
      std::vector<shell::ShellScene>                  scenes;
      std::vector<std::unique_ptr<shell::ShellModel>> models;
      std::vector<Monitor>                            monitors;
      std::vector<ExactCheck>                         exact;
      std::string                                     exact_text;
      shell::NewmarkSettings                          newmark;
      double                                          end_time = 1., dt = 1e-3;
      unsigned int                                    max_cuts          = 4;
      double                                          max_travel        = 0.5;
      bool                                            generalized_alpha = false;
      double                                          output_interval   = 0.;
      unsigned int                                    monitor_every = 1, progress_every = 100;
      bool                                            verbose             = false;
      double                                          checkpoint_interval = 0.;
      std::string                                     restart_file, restart_data;
      double                                          checkpoint_time = 0.;
      std::function<double(double)>                   load_curve;
      std::string                                     load_curve_text;
      double      energy_tolerance = 0., penetration_tolerance = 0., rest_tolerance = 0.;
      double      area_expected = -1., area_tolerance = 0.;
      bool        area_deformed = false;
      std::string response_name;
      std::unique_ptr<ContactResponse> response;
      ContactSettings                  contact_settings;
      bool                             limit_surface_contact = false;
      int                              free_edge_id          = -1;

      /// Area-weighted mean major and minor principal strains per region (triangle tag % 10)
      /// of every body whose mesh has tags: (body, region) -> (major, minor, area).
      std::map<std::pair<unsigned int, int>, std::array<double, 3>>
      region_strains(const shell::NewmarkSolver &solver, const Eigen::VectorXd &u) const;

      /// Gap of every free-edge node to the nearest triangle of another connected part of the
      /// same or another body: fraction within @p touch, median and maximum; then the median
      /// and maximum opening, per node the smaller of its gap and that of the nearest
      /// free-edge node of another part. Where two free edges meet at different heights, the
      /// higher one's gap is the height difference although the lower one rests on the other
      /// leaflet; the valve leaks only where neither does, so the opening is the through-gap.
      std::array<double, 5>
      free_edge_gaps(const shell::NewmarkSolver &solver,
                     const Eigen::VectorXd      &u,
                     double                      touch) const;
    };

    std::map<std::pair<unsigned int, int>, std::array<double, 3>>
    ShellDynamicsProblem::region_strains(const shell::NewmarkSolver &solver,
                                         const Eigen::VectorXd      &u) const
    {
      std::map<std::pair<unsigned int, int>, std::array<double, 3>> r;
      for (unsigned int b = 0; b < models.size(); ++b)
        {
          const auto &mesh = models[b]->get_mesh();
          if (mesh.triangle_tag.empty())
            continue;
          const auto  states = models[b]->element_states(solver.body_part(u, b));
          const auto  areas  = models[b]->element_areas();
          const auto &tri    = models[b]->physical_triangles();
          for (unsigned int e = 0; e < states.size(); ++e)
            {
              const int tag = mesh.triangle_tag[tri[e]];
              if (tag < 0 || tag % 10 == 0)
                continue;
              auto &x = r[{b, tag % 10}];
              x[0] += areas[e] * states[e].major_strain;
              x[1] += areas[e] * states[e].minor_strain;
              x[2] += areas[e];
            }
        }
      for (auto &[key, x] : r)
        x[0] /= x[2], x[1] /= x[2];
      return r;
    }

    std::array<double, 5>
    ShellDynamicsProblem::free_edge_gaps(const shell::NewmarkSolver &solver,
                                         const Eigen::VectorXd      &u,
                                         const double                touch) const
    {
      // all physical triangles with their connected part, current positions
      struct Tri
      {
        Eigen::Vector3d x[3];
        int             part;
      };
      std::vector<Tri>                             tris;
      std::vector<std::pair<Eigen::Vector3d, int>> nodes; // free-edge node, part
      int                                          part_offset = 0;
      for (unsigned int b = 0; b < models.size(); ++b)
        {
          const auto           &mesh = models[b]->get_mesh();
          const Eigen::VectorXd ub   = solver.body_part(u, b);
          // connected parts by union-find over physical triangles
          std::vector<int> parent(mesh.n_vertices());
          std::iota(parent.begin(), parent.end(), 0);
          std::function<int(int)> find = [&](int v) {
            return parent[v] == v ? v : parent[v] = find(parent[v]);
          };
          for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
            if (mesh.ghost_triangle.empty() || !mesh.ghost_triangle[t])
              for (int k = 1; k < 3; ++k)
                parent[find(mesh.triangles[t][k])] = find(mesh.triangles[t][0]);
          // on the surface where the contact acts: control vertices or their limit points
          // (each vertex once: a limit point is a stencil sum, and vertices share triangles)
          std::vector<Eigen::Vector3d> position(mesh.n_vertices());
          std::vector<char>            known(mesh.n_vertices(), 0);
          auto                         x = [&](int v) -> const Eigen::Vector3d                         &{
            if (!known[v])
              {
                position[v] = limit_surface_contact
                                                        ? models[b]->limit_point(v, ub)
                                                        : Eigen::Vector3d(mesh.vertices[v] + ub.segment<3>(3 * v));
                known[v]    = 1;
              }
            return position[v];
          };
          for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
            if (mesh.ghost_triangle.empty() || !mesh.ghost_triangle[t])
              tris.push_back(
                {{x(mesh.triangles[t][0]), x(mesh.triangles[t][1]), x(mesh.triangles[t][2])},
                 part_offset + find(mesh.triangles[t][0])});
          std::set<int> edge_nodes;
          for (const auto &e : mesh.boundary_edges)
            if (e.boundary_id == free_edge_id)
              edge_nodes.insert({e.a, e.b});
          for (const int v : edge_nodes)
            nodes.emplace_back(x(v), part_offset + find(v));
          part_offset += mesh.n_vertices();
        }
      std::vector<double> gaps;
      for (const auto &[p, part] : nodes)
        {
          double best = std::numeric_limits<double>::max();
          for (const auto &t : tris)
            if (t.part != part)
              {
                double xi, eta;
                best = std::min(
                  best,
                  (p - closest_point_on_triangle(p, t.x[0], t.x[1], t.x[2], xi, eta)).norm());
              }
          gaps.push_back(best);
        }
      if (gaps.empty())
        return {{0., 0., 0., 0., 0.}};
      std::vector<double> openings(gaps.size());
      for (unsigned int i = 0; i < nodes.size(); ++i)
        {
          double       nearest = std::numeric_limits<double>::max();
          unsigned int other   = i;
          for (unsigned int j = 0; j < nodes.size(); ++j)
            if (nodes[j].second != nodes[i].second &&
                (nodes[j].first - nodes[i].first).squaredNorm() < nearest)
              {
                nearest = (nodes[j].first - nodes[i].first).squaredNorm();
                other   = j;
              }
          openings[i] = std::min(gaps[i], gaps[other]);
        }
      std::sort(gaps.begin(), gaps.end());
      std::sort(openings.begin(), openings.end());
      const double within =
        std::count_if(gaps.begin(), gaps.end(), [&](double g) { return g <= touch; }) /
        double(gaps.size());
      return {{within,
               gaps[gaps.size() / 2],
               gaps.back(),
               openings[openings.size() / 2],
               openings.back()}};
    }

    ContactBodies
    ShellDynamicsProblem::make_contact_bodies(const shell::NewmarkSolver &solver,
                                              double                     &mean_edge) const
    {
      ContactBodies cb;
      cb.limit_surface      = limit_surface_contact;
      double       edge_sum = 0.;
      unsigned int n_edges  = 0;
      for (unsigned int b = 0; b < models.size(); ++b)
        {
          const auto           &mesh = models[b]->get_mesh();
          const Eigen::VectorXd area = models[b]->lumped_vertex_areas();
          std::vector<int>      node_of(mesh.n_vertices(), -1);
          const unsigned int    first = cb.reference.size();
          std::vector<char>     fixed(mesh.n_vertices(), 0);
          for (const auto &c : models[b]->constrained_dofs())
            fixed[c.first / 3] = 1;
          for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
            if (mesh.ghost_vertex.empty() || !mesh.ghost_vertex[v])
              {
                node_of[v]              = cb.reference.size();
                const Eigen::Vector3d X = limit_surface_contact
                                            ? models[b]->limit_point(v, Eigen::VectorXd())
                                            : Eigen::Vector3d(mesh.vertices[v]);
                cb.reference.push_back(X);
                cb.surfaces.x.push_back(X);
                // on the control net the node is its vertex (which projections may move even
                // where it is prescribed, as the thesis' projection does)
                std::vector<ContactBodies::Weight> stencil;
                double                             norm = 0.;
                if (limit_surface_contact)
                  for (const auto &[w, weight] : models[b]->limit_point_stencil(v))
                    {
                      stencil.push_back({int(solver.offset(b) + 3 * w), w, weight, bool(fixed[w])});
                      if (!fixed[w])
                        norm += weight * weight;
                    }
                else
                  {
                    stencil.push_back({int(solver.offset(b) + 3 * v), int(v), 1., false});
                    norm = 1.;
                  }
                cb.stencil.push_back(stencil);
                cb.weight_norm.push_back(norm);
                cb.surfaces.node_body.push_back(b);
                cb.dof.push_back(solver.offset(b) + 3 * v);
                cb.vertex.push_back(v);
                cb.fixed.push_back(fixed[v]);
                cb.mass.push_back(solver.mass()[solver.offset(b) + 3 * v]);
                cb.area.push_back(area[v]);
              }
          std::vector<std::set<int>> ring(cb.reference.size() - first);
          for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
            {
              if (!mesh.ghost_triangle.empty() && mesh.ghost_triangle[t])
                continue;
              std::array<int, 3> tri;
              for (int k = 0; k < 3; ++k)
                {
                  tri[k] = node_of[mesh.triangles[t][k]];
                  if (tri[k] < 0)
                    throw std::logic_error("contact: a physical triangle has a ghost vertex");
                }
              cb.surfaces.triangles.push_back(tri);
              cb.surfaces.triangle_body.push_back(b);
              for (int k = 0; k < 3; ++k)
                {
                  edge_sum += (mesh.vertices[mesh.triangles[t][k]] -
                               mesh.vertices[mesh.triangles[t][(k + 1) % 3]])
                                .norm();
                  ++n_edges;
                  for (int l = 0; l < 3; ++l)
                    ring[tri[k] - first].insert(tri[l]);
                }
            }
          for (unsigned int i = 0; i < ring.size(); ++i)
            {
              std::set<int> two = ring[i];
              for (const int j : ring[i])
                two.insert(ring[j - first].begin(), ring[j - first].end());
              cb.near.emplace_back(two.begin(), two.end());
            }
          cb.body_name.push_back(scenes[b].name);
          cb.body_area.push_back(models[b]->reference_area());
        }
      mean_edge = edge_sum / std::max(1u, n_edges);
      return cb;
    }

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
          const auto           &sc   = scenes[b];
          const Eigen::VectorXd area = models[b]->lumped_vertex_areas();
          const auto           &mesh = models[b]->get_mesh();
          const double          h    = sc.settings.thickness;
          min_thickness              = std::min(min_thickness, h);
          Eigen::VectorXd m = sc.density * h * area, c = sc.damping * area;
          for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
            if (mesh.ghost_vertex.empty() || !mesh.ghost_vertex[v])
              c[v] += sc.nodal_damping;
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
      shell::NewmarkSolver solver(bodies, mass, damping, newmark);
      out << "  unknowns: " << solver.n_dofs() << ", dt = " << dt << ", end time " << end_time
          << (generalized_alpha
                ? ", generalized-alpha: alpha_m = " + std::to_string(newmark.alpha_m) +
                    ", alpha_f = " + std::to_string(newmark.alpha_f) + ","
                : ", Newmark")
          << " beta = " << newmark.beta << ", gamma = " << newmark.gamma
          << ", load curve: " << load_curve_text << std::endl;

      double mean_edge = 0.;
      if (response)
        {
          ContactBodies cb = make_contact_bodies(solver, mean_edge);
          cb.strain_energy = [this, &solver](const Eigen::VectorXd  &u,
                                             const int               b,
                                             const std::vector<int> &vertices) {
            return models[b]->strain_energy_near(solver.body_part(u, b), vertices);
          };
          if (contact_settings.search_distance == 0.)
            contact_settings.search_distance = 0.5 * mean_edge;
          if (contact_settings.touch_distance == 0.)
            contact_settings.touch_distance = 0.02 * mean_edge;
          response->initialize(cb, contact_settings);
          if (response->has_constraints())
            {
              // resting contacts: gaps held at zero to 0.1 % of the touch distance
              auto *r = response.get();
              solver.set_step_constraints(
                [r](const Eigen::VectorXd &u, std::vector<shell::StepConstraint> &rows) {
                  r->constraints(u, rows);
                },
                1e-3 * contact_settings.touch_distance);
            }
          out << "  contact: " << response_name << ", "
              << (contact_settings.self_contact ? "with" : "without") << " self-contact, "
              << (contact_settings.two_sided ? "two-sided" : "outer side")
              << (limit_surface_contact ? ", on the limit surfaces" : "") << ", search distance "
              << contact_settings.search_distance << ", touch distance "
              << contact_settings.touch_distance << std::endl;
        }

      // initial state
      shell::DynamicState s;
      s.u.setZero(solver.n_dofs());
      s.v.setZero(solver.n_dofs());
      for (unsigned int b = 0; b < models.size(); ++b)
        {
          const auto &mesh = models[b]->get_mesh();
          if (scenes[b].initial_displacement)
            s.u.segment(solver.offset(b), models[b]->n_dofs()) =
              models[b]->l2_projection(scenes[b].initial_displacement);
          for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
            s.v.segment<3>(solver.offset(b) + 3 * v) = scenes[b].initial_velocity;
          for (const auto &[dof, value] : models[b]->constrained_dofs())
            s.u[solver.offset(b) + dof] = load_curve(0.) * value, s.v[solver.offset(b) + dof] = 0.;
        }
      double t = 0.;
      solver.consistent_acceleration(s, load_curve(0.));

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
      // region strains of tagged meshes (the valve) at every surface output
      std::unique_ptr<CsvMonitor> region_csv;
      for (const auto &m : models)
        if (!m->get_mesh().triangle_tag.empty() && !region_csv)
          region_csv = std::make_unique<CsvMonitor>(context.output_directory + "/regions.csv",
                                                    std::vector<std::string>{"time",
                                                                             "load_factor",
                                                                             "body",
                                                                             "region",
                                                                             "major_strain",
                                                                             "minor_strain",
                                                                             "area"},
                                                    keep_until);
      auto write_surfaces = [&](const double time) {
        if (region_csv)
          for (const auto &[key, x] : region_strains(solver, s.u))
            region_csv->add_row(
              {time, load_curve(time), double(key.first), double(key.second), x[0], x[1], x[2]});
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
      for (const auto &m : monitors)
        for (const char *c : {"_ux", "_uy", "_uz"})
          columns.push_back(m.name + c);
      for (const char *c :
           {"kinetic", "strain", "external_work", "damping_work", "contact_energy", "total"})
        columns.push_back(c);
      if (response)
        for (const char *c : {"contact_candidates",
                              "active_contacts",
                              "predicted_impacts",
                              "corrected_nodes",
                              "coaptation_area",
                              "contact_area_current",
                              "max_penetration",
                              "max_penetration_after",
                              "contact_work"})
          columns.push_back(c);
      if (free_edge_id >= 0)
        for (const char *c : {"free_edge_touching_fraction",
                              "free_edge_median_gap",
                              "free_edge_max_gap",
                              "free_edge_median_opening",
                              "free_edge_max_opening"})
          columns.push_back(c);
      CsvMonitor csv(context.output_directory + "/monitor.csv", columns, keep_until);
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
      const double          touch     = response ? contact_settings.touch_distance : 0.;
      std::array<double, 5> last_gaps = {{0., 0., 0., 0., 0.}};

      Eigen::VectorXd F_ext;
      {
        Eigen::VectorXd R;
        solver.static_forces(s.u, load_curve(0.), R, &F_ext);
      }
      double             W_ext = 0., W_damp = 0., W_contact = 0.;
      double             E0    = solver.kinetic_energy(s.v) + solver.strain_energy(s.u);
      double             E_ref = std::abs(E0), max_drift = 0., max_kinetic = 0., kinetic = 0.;
      double             max_pen_after = 0., max_pen_before = 0.;
      unsigned int       step = 0, total_newton = 0, cuts = 0, travel_cuts = 0, revisions = 0;
      const unsigned int max_revisions = 4; // re-solves of one step with revised contact pairs
      ContactStatistics  stats;
      bool               warned_search = false;
      double             next_output   = output_interval;

      // checkpoint: the state at the end of a step and the running sums of the summary
      auto save_checkpoint = [&]() {
        const std::string file = context.output_directory + "/checkpoint.bin";
        {
          std::ofstream    f(file + ".part", std::ios::binary);
          CheckpointWriter w(f);
          w << checkpoint_tag << body_sizes() << t << std::uint64_t(step) << std::uint64_t(frame)
            << next_output << s.u << s.v << s.a << F_ext << W_ext << W_damp << W_contact << E0
            << E_ref << max_drift << max_kinetic << max_pen_before << max_pen_after
            << std::uint64_t(total_newton) << std::uint64_t(cuts) << std::uint64_t(travel_cuts)
            << std::uint64_t(revisions) << response_name << std::uint64_t(stats.candidates)
            << std::uint64_t(stats.active) << std::uint64_t(stats.corrected)
            << std::uint64_t(stats.predicted) << stats.area << stats.area_current
            << stats.max_penetration << stats.max_penetration_after << stats.energy_change
            << stats.body_area;
          // the response's part as one block, so that a restart with another response can
          // take the watched sides and skip the rest
          std::ostringstream part;
          if (response)
            {
              CheckpointWriter pw(part);
              response->save(pw);
            }
          w << part.str() << checkpoint_end_tag;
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
          std::uint64_t              n_step, n_frame, n_newton, n_cuts, n_travel, n_revisions;
          std::uint64_t              n_candidates, n_active, n_corrected, n_predicted;
          r >> tag >> sizes >> t >> n_step >> n_frame >> next_output >> s.u >> s.v >> s.a >>
            F_ext >> W_ext >> W_damp >> W_contact >> E0 >> E_ref >> max_drift >> max_kinetic >>
            max_pen_before >> max_pen_after >> n_newton >> n_cuts >> n_travel >> n_revisions >>
            name >> n_candidates >> n_active >> n_corrected >> n_predicted >> stats.area >>
            stats.area_current >> stats.max_penetration >> stats.max_penetration_after >>
            stats.energy_change >> stats.body_area;
          stats.candidates          = n_candidates;
          stats.active              = n_active;
          stats.corrected           = n_corrected;
          stats.predicted           = n_predicted;
          const bool  same_response = name == response_name;
          std::string part;
          r >> part;
          if (response && !part.empty())
            {
              std::istringstream pin(part);
              CheckpointReader   pr(pin, restart_file);
              response->load(pr, same_response);
            }
          if (!same_response)
            out << "  note: the checkpoint was written with contact response '" << name
                << "'; continuing with '" << response_name
                << "' (the sides of watched pairs are kept, the rest of the response's state "
                   "starts afresh)"
                << std::endl;
          r >> tag;
          if (tag != checkpoint_end_tag)
            throw InputError("time integration/restart file: '" + restart_file +
                             "' is corrupt (its parts do not add up)");
          step         = n_step;
          frame        = n_frame;
          total_newton = n_newton;
          cuts         = n_cuts;
          travel_cuts  = n_travel;
          revisions    = n_revisions;
          if (output_interval > 0.)
            next_output = std::max(next_output, t + 0.5 * output_interval);
          solver.accept(s.u);
          out << "  restart from " << restart_file << " at t = " << t << " (step " << step << ")"
              << std::endl;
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
      const double       restart_time    = t;
      const unsigned int restart_step    = step;
      double             next_checkpoint = t + checkpoint_interval;

      auto monitor_row = [&](const unsigned int iterations, const bool write = true) {
        std::vector<double> row = {t, double(step), double(iterations), load_curve(t)};
        for (const auto &m : monitors)
          {
            const Eigen::VectorXd ub = solver.body_part(s.u, m.body);
            const Eigen::Vector3d d  = models[m.body]->limit_point(m.vertex, ub) -
                                      models[m.body]->limit_point(m.vertex, Eigen::VectorXd());
            row.insert(row.end(), {d[0], d[1], d[2]});
          }
        kinetic             = solver.kinetic_energy(s.v);
        const double strain = solver.strain_energy(s.u);
        const double stored = response ? response->stored_energy() : 0.;
        const double total  = kinetic + strain + stored - W_ext + W_damp;
        max_kinetic         = std::max(max_kinetic, kinetic);
        E_ref               = std::max({E_ref, kinetic, strain});
        max_drift           = std::max(max_drift, std::abs(total - E0));
        row.insert(row.end(), {kinetic, strain, W_ext, W_damp, stored, total});
        if (response)
          row.insert(row.end(),
                     {double(stats.candidates),
                      double(stats.active),
                      double(stats.predicted),
                      double(stats.corrected),
                      stats.area,
                      stats.area_current,
                      stats.max_penetration,
                      stats.max_penetration_after,
                      W_contact});
        if (free_edge_id >= 0)
          {
            last_gaps = free_edge_gaps(solver, s.u, touch);
            row.insert(row.end(), last_gaps.begin(), last_gaps.end());
          }
        if (write)
          csv.add_row(row);
        return row;
      };
      // exact-solution checks sample every step
      auto sample_exact = [&]() {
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
      const auto resumed = [&](const double last) { return std::abs(last - t) <= 1e-6 * dt; };
      monitor_row(0, !resumed(csv.last_kept_value()));
      sample_exact();
      if (pvds.empty() || !resumed(pvds[0]->last_kept_time()))
        write_surfaces(t);

      // one step of size h from the current state, halved on failure
      std::function<void(double, unsigned int, unsigned int &)> advance =
        [&](const double h, const unsigned int depth, unsigned int &iterations) {
          const shell::DynamicState old    = s;
          const Eigen::VectorXd     F_old  = F_ext;
          const double              lambda = load_curve(t + h);
          if (response)
            {
              response->begin_step(s.u, F_ext);
              if (response->predict(s.u, s.v, s.a, h))
                W_contact += solver.kinetic_energy(s.v) - solver.kinetic_energy(old.v);
            }
          const Eigen::VectorXd v_start = s.v;
          shell::CouplingForces coupling;
          if (response)
            coupling = [&](const Eigen::VectorXd               &u,
                           Eigen::VectorXd                     &R,
                           std::vector<Eigen::Triplet<double>> *tr) {
              response->coupling(u, R, tr);
            };
          shell::NewmarkSolver::StepReport report;
          // F_ext at the converged state comes with the step; recomputed below only if the
          // contact response moves nodes (follower loads depend on the positions)
          const shell::DynamicState start = s;
          bool                      ok    = false;
          for (unsigned int revision = 0;; ++revision)
            {
              ok = solver.step(s,
                               h,
                               lambda,
                               coupling,
                               report,
                               verbose ? &out : nullptr,
                               &F_ext,
                               load_curve(t));
              if (ok && response)
                response->take_multipliers(report.multipliers);
              // the response may choose other pairs for the converged state (penalty: a node
              // that ended behind a triangle other than its own; restitution: resting contacts
              // that pull or new penetrations); then solve the step again
              if (!ok || !response || revision >= max_revisions || !response->revise(s.u))
                break;
              iterations += report.iterations;
              ++revisions;
              s     = start;
              F_ext = F_old;
            }
          if (ok && response && response->has_constraints() && !report.multipliers.empty())
            {
              // work of the held gaps' forces over the step, mu (g_end - g_start): zero for a
              // pair held at zero gap throughout, mu d for one added within the step from a
              // depth d behind its triangle (the response's own energy changes come below)
              std::vector<double> at_start, at_end;
              response->constraint_values(start.u, at_start);
              response->constraint_values(s.u, at_end); // the response's surfaces back at s.u
              if (at_start.size() == report.multipliers.size() && at_end.size() == at_start.size())
                for (std::size_t j = 0; j < at_start.size(); ++j)
                  W_contact += report.multipliers[j] * (at_end[j] - at_start[j]);
            }
          // back to the start of the step, then two half steps
          auto in_halves = [&]() {
            s     = old;
            F_ext = F_old;
            advance(0.5 * h, depth + 1, iterations);
            advance(0.5 * h, depth + 1, iterations);
          };
          if (!ok)
            {
              if (depth >= max_cuts)
                {
                  s     = old; // the caller reports the state at the start of the step
                  F_ext = F_old;
                  std::ostringstream msg;
                  msg << "shell dynamics: Newton's method failed at t = " << t + h << " (step "
                      << step + 1 << ") after " << max_cuts << " step cuts (dt = " << h << ")";
                  throw SolverError(msg.str());
                }
              ++cuts;
              in_halves();
              return;
            }
          iterations += report.iterations;
          double travel = 0.; // largest displacement of a vertex in this step
          if (response)
            for (unsigned int i = 0; i + 2 < s.u.size(); i += 3)
              if (solver.mass()[i] > 0.)
                travel = std::max(travel, (s.u.segment<3>(i) - old.u.segment<3>(i)).norm());
          if (response && max_travel > 0. &&
              travel > max_travel * contact_settings.search_distance && depth < max_cuts)
            {
              // pairs are watched from the start of the step: a node and a triangle that
              // approach each other by more than the search distance could pass unseen
              ++travel_cuts;
              in_halves();
              return;
            }
          bool moved = false;
          if (response)
            {
              const double          ke0      = solver.kinetic_energy(s.v);
              const Eigen::VectorXd u_before = s.u;
              response->end_step(s.u, s.v, s.a, stats);
              W_contact += response->take_energy_jump();
              moved = s.u != u_before;
              if (moved)
                {
                  solver.enforce_linear_constraints(s); // ghosts follow projected nodes
                  if (response->needs_consistent_acceleration())
                    solver.consistent_acceleration(s, lambda);
                  // strain energies only when a projection changed them
                  W_contact += solver.strain_energy(s.u) - solver.strain_energy(u_before);
                }
              W_contact += solver.kinetic_energy(s.v) - ke0;
              max_pen_before = std::max(max_pen_before, stats.max_penetration);
              max_pen_after  = std::max(max_pen_after, stats.max_penetration_after);
              if (!warned_search && travel > contact_settings.search_distance)
                {
                  out << "  warning: a node moved " << travel << " in one step at t = " << t + h
                      << ", more than the contact search distance "
                      << contact_settings.search_distance
                      << "; contacts may be missed (reduce the time step or raise the search "
                         "distance)"
                      << std::endl;
                  warned_search = true;
                }
            }
          if (!s.u.allFinite() || !s.v.allFinite())
            {
              std::ostringstream msg;
              msg << "shell dynamics: the solution is not finite at t = " << t + h << " (step "
                  << step + 1 << ")";
              throw SolverError(msg.str());
            }
          if (moved)
            {
              Eigen::VectorXd R;
              solver.static_forces(s.u, lambda, R, &F_ext);
            }
          W_ext += 0.5 * (F_old + F_ext).dot(s.u - old.u);
          W_damp += 0.5 * (solver.damping().cwiseProduct(v_start + s.v)).dot(s.u - old.u);
          solver.accept(s.u);
          t += h;
        };

      const unsigned int n_steps =
        restart_step + std::max(1., std::round((end_time - restart_time) / dt));
      if (std::abs(restart_time + (n_steps - restart_step) * dt - end_time) > 1e-9 * end_time)
        out << "  note: end time " << end_time << " is not a multiple of dt; running "
            << n_steps - restart_step
            << " steps to t = " << restart_time + (n_steps - restart_step) * dt << std::endl;
      while (step < n_steps)
        {
          unsigned int iterations = 0;
          try
            {
              advance(dt, 0, iterations);
            }
          catch (const SolverError &)
            {
              // keep what was written and put the last good state on disk
              write_surfaces(t);
              if (checkpoint_interval > 0.)
                save_checkpoint();
              throw;
            }
          ++step;
          total_newton += iterations;
          sample_exact();
          if (step % monitor_every == 0 || step == n_steps)
            monitor_row(iterations);
          if (step % progress_every == 0 || step == n_steps)
            {
              std::ostringstream line;
              line << "  step " << std::setw(6) << step << "  t = " << std::setprecision(6)
                   << std::setw(10) << t << "  E_kin = " << std::setprecision(5) << kinetic;
              if (response)
                line << "  contacts " << stats.active << "  area " << stats.area;
              if (!context.test_mode)
                {
                  const double el =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                  line << "  newton " << iterations << "  wall " << std::setprecision(3) << el
                       << " s  ETA " << el * (n_steps - step) / (step - restart_step) << " s";
                }
              out << line.str() << std::endl;
            }
          if (output_interval > 0. && t >= next_output - 1e-9 * dt)
            {
              write_surfaces(t);
              next_output += output_interval;
            }
          if (checkpoint_interval > 0. && (t >= next_checkpoint - 1e-9 * dt || step == n_steps))
            {
              save_checkpoint();
              next_checkpoint += checkpoint_interval;
            }
        }
      if (output_interval == 0. || frame == 0 || pvds.empty())
        write_surfaces(t);

      // summary and checks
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
      if (response)
        {
          std::ostringstream l;
          l << "contact: final active nodes " << stats.active << ", coaptation area "
            << std::setprecision(6) << stats.area;
          for (unsigned int b = 0; b < models.size(); ++b)
            l << ", " << scenes[b].name << " "
              << (stats.body_area.size() > b ? stats.body_area[b] : 0.);
          l << " (reference); deformed " << stats.area_current;
          l << "; deepest penetration before the response " << std::setprecision(3)
            << max_pen_before / min_thickness << ", after it " << max_pen_after / min_thickness
            << " of the thickness";
          report(l.str(), true);
        }
      {
        const auto  regions  = region_strains(solver, s.u);
        const char *names[4] = {"", "commissure (attachment)", "central free edge", "belly"};
        for (const auto &[key, x] : regions)
          {
            std::ostringstream l;
            l << "region " << scenes[key.first].name << " " << key.second << " ("
              << (key.second < 4 ? names[key.second] : "") << "): mean major strain "
              << std::setprecision(4) << x[0] << ", minor " << x[1] << ", area " << x[2];
            report(l.str(), true);
          }
      }
      if (free_edge_id >= 0)
        {
          std::ostringstream l;
          l << "free edges: " << std::setprecision(3) << 100. * last_gaps[0]
            << " % of the nodes within the touch distance, median gap " << last_gaps[1]
            << ", max gap " << last_gaps[2] << "; opening (through-gap) median " << last_gaps[3]
            << ", max " << last_gaps[4];
          report(l.str(), true);
        }
      if (area_expected >= 0.)
        {
          const double       area = area_deformed ? stats.area_current : stats.area;
          const double       e    = std::abs(area - area_expected) / area_expected;
          std::ostringstream l;
          l << "check " << (area_deformed ? "deformed " : "")
            << "coaptation area: " << std::setprecision(6) << area << ", expected " << area_expected
            << ", relative error " << std::setprecision(3) << e << " (tolerance " << area_tolerance
            << ") " << (e <= area_tolerance ? "ok" : "FAILED");
          report(l.str(), e <= area_tolerance);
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
      if (!context.test_mode)
        {
          const double el =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          summary << "newton iterations: " << total_newton << "\nstep cuts: " << cuts
                  << "\nstep cuts for the travel limit: " << travel_cuts
                  << "\nsteps solved again with revised contact pairs: " << revisions
                  << "\nwall time: " << el << " s\n";
          out << "  " << step << " steps, " << total_newton << " Newton iterations, " << cuts
              << " step cuts (+" << travel_cuts << " for the travel limit), " << revisions
              << " steps solved again with revised contact pairs, wall time "
              << std::setprecision(4) << el << " s, " << n_written << " surfaces written to "
              << context.output_directory << std::endl;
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
  } // namespace contact
} // namespace valvefsi
