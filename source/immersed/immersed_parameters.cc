// Declaration and parsing of subsection `immersed`.
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>
#include <valvefsi/core/problem.h>
#include <valvefsi/core/registry.h>

#include <valvefsi/immersed/forcing_scheme.h>
#include <valvefsi/immersed/immersed_parameters.h>
#include <valvefsi/shell/shell_scene.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace valvefsi
{
  namespace immersed
  {
    namespace
    {
      using namespace dealii::Patterns;

      std::vector<double>
      point_of(const std::string &text, const std::string &key, const unsigned int dim)
      {
        const auto v = parse_numbers(text, key);
        if (v.size() != dim)
          throw InputError(key + ": '" + text + "' needs " + std::to_string(dim) + " coordinates");
        return v;
      }
    } // namespace

    void
    declare_immersed_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("immersed");
      {
        Registry<ForcingScheme>::instance().declare(prm,
                                                    "scheme",
                                                    "augmented lagrangian",
                                                    "forcing scheme of the immersed surfaces");
        prm.declare_entry("point spacing",
                          "0.5",
                          Double(0),
                          "Spacing of the surface quadrature points as a fraction of the "
                          "smallest fluid cell (diameter / velocity degree) the surface "
                          "crosses when the run starts: elements longer than that are split.");
        prm.declare_entry(
          "preconditioner rebuild distance",
          "0",
          Double(0),
          "0: a surface that moves (prescribed or coupled motion) makes the fluid rebuild its "
          "momentum preconditioner (ILU or AMG) at every step. d > 0: only once one of its "
          "points has moved farther than d times the fluid cell size near the surfaces since "
          "the last rebuild (or after the fluid's 'preconditioner rebuild interval'); in "
          "between, the preconditioner of an earlier matrix is reused and GMRES still solves "
          "the current matrix to the tolerance. Worth it for slowly moving surfaces (Wall's "
          "flap at d = 0.25: 38 -> 23 s for its first 20 steps, 123 -> 131 momentum "
          "iterations); costly where the penalty dominates the matrix (a hinged leaflet: 30 -> "
          "300 iterations per step with a stale ILU). A checkpoint makes the next move rebuild "
          "(a restarted run must), so a restart repeats a run that wrote the same checkpoints "
          "bit for bit.");
        prm.declare_entry("inertia correction",
                          "true",
                          Bool(),
                          "For a closed surface in prescribed motion, add the inertia rho V a "
                          "of the enclosed fluid to its force (the forcing also accelerates "
                          "the fluid inside; Uhlmann 2005).");
        prm.enter_subsection("refinement");
        prm.declare_entry("level",
                          "0",
                          Integer(0, 20),
                          "Cells within the band around any surface are refined to this level "
                          "(0: no band refinement).");
        prm.declare_entry("band",
                          "2",
                          Double(0),
                          "Half width of the band in local cell diameters.");
        prm.declare_entry("interval",
                          "0",
                          Integer(0),
                          "Steps between re-marking the band of moving surfaces (cells that "
                          "left it are coarsened back); 0: only at the start.");
        prm.leave_subsection();
        for (unsigned int i = 1; i <= max_surfaces; ++i)
          {
            prm.enter_subsection("surface " + std::to_string(i));
            prm.declare_entry(
              "type",
              "none",
              Selection("none|circle|line|polyline|sphere|disk|cylinder|valve|leaflet|file|shell"),
              "2D: circle, line (open segment), polyline; 3D: sphere, disk "
              "(zero thickness), cylinder (open tube, zero thickness), valve "
              "(the shell module's three-leaflet generator, axis z), leaflet "
              "(a flat leaflet of a bileaflet mechanical valve), file "
              "(STL, OBJ, gmsh .msh or VTK triangles), shell (the limit surface "
              "of a shell body of the scene, moved by problem fsi).");
            prm.declare_entry("shell body",
                              "shell",
                              Selection("shell|shell 2|shell 3"),
                              "shell: the subsection of the shell body (its mesh).");
            prm.declare_entry("name",
                              "",
                              Anything(),
                              "Name in the monitor columns (default: surface<i>).");
            prm.declare_entry("centre",
                              "",
                              Anything(),
                              "Centre (circle, sphere, disk, cylinder: middle of the axis; "
                              "valve, file: translation).");
            prm.declare_entry("radius",
                              "0.05",
                              Double(0),
                              "circle, sphere, disk, cylinder, valve.");
            prm.declare_entry("length", "1", Double(0), "cylinder: length along the axis.");
            prm.declare_entry(
              "axis",
              "0, 0, 1",
              Anything(),
              "disk: normal; cylinder, valve: axis (3D; the valve's outflow side points along it).");
            prm.declare_entry("points",
                              "",
                              Anything(),
                              "line: start ; end; polyline: vertices 'x, y ; x, y ; ...'.");
            prm.declare_entry("closed", "false", Bool(), "polyline: join the last to the first.");
            prm.declare_entry("elements",
                              "0",
                              Integer(0),
                              "circle: segments; line: elements (0: from the point spacing).");
            prm.declare_entry("refinements",
                              "3",
                              Integer(0, 8),
                              "sphere, disk: refinements of the icosahedron / hexagon; valve "
                              "and file: uniform midpoint refinements of the net.");
            prm.declare_entry("file", "", Anything(), "file: the surface mesh.");
            prm.declare_entry("limit surface",
                              "false",
                              Bool(),
                              "3D: treat the triangles (of sphere, disk, cylinder, valve or "
                              "file) as a Loop subdivision control net, as the shells do, and "
                              "put the quadrature on its limit surface (a ghost layer completes "
                              "the patches of boundary vertices).");
            prm.declare_entry("pressure probes",
                              "",
                              Anything(),
                              "Two points 'x, y ; x, y': column dp_<name> is the difference of "
                              "the pressures on the normal side of the surface at the surface "
                              "points nearest to them, extrapolated from one and two cell "
                              "diameters off the surface (the pressure of the mesh is "
                              "continuous across the surface).");
            prm.declare_entry("scale", "1", Double(0), "file: coordinates are multiplied by it.");
            prm.declare_entry("valve height", "10.9e-3", Double(0), "valve: height H.");
            prm.declare_entry("free edge reach",
                              "0.6",
                              Double(0, 1),
                              "valve: fraction of the way from the chord to the axis.");
            prm.declare_entry("commissure gap",
                              "1.5",
                              Double(0, 60),
                              "valve: azimuthal gap between the leaflets (degrees).");
            prm.declare_entry("coaptation height",
                              "0",
                              Double(0, 1),
                              "valve: band below the free edge, / H (0: none).");
            prm.declare_entry("intervals across", "20", Integer(2), "valve: per leaflet.");
            prm.declare_entry("intervals along", "12", Integer(2), "valve: per leaflet.");
            prm.declare_entry("hinge direction",
                              "0, 0, 1",
                              Anything(),
                              "leaflet: direction e of the hinge line, normal to the axis; "
                              "n = e x axis points from the centre to the hinge side.");
            prm.declare_entry("hinge offset",
                              "0",
                              Double(),
                              "leaflet: signed distance of the hinge line from the centre "
                              "along n (its sign picks the half of the orifice).");
            prm.declare_entry("leaflet angle",
                              "59",
                              Double(-180, 180),
                              "leaflet: angle [deg] of the plate's outer arm (from the hinge "
                              "line towards the wall) against the axis, signed about e, of "
                              "the hinge offset's sign: 59 with offset > 0 is a leaflet closed "
                              "at 59 deg from the stream whose outer edge lies downstream of "
                              "the hinge. The outline is the orifice's part beyond the tip "
                              "gap projected along the axis onto this plane: give the closed "
                              "angle, and the same initial angle to the rigid body.");
            prm.declare_entry("tip gap",
                              "0",
                              Double(0),
                              "leaflet: distance of the inner (free) edge's projection from "
                              "the centre plane.");
            prm.enter_subsection("motion");
            prm.declare_entry("translation",
                              "",
                              Anything(),
                              "T(t), dim components separated by ';' (muParser in t).");
            prm.declare_entry("rotation angle",
                              "",
                              Anything(),
                              "theta(t) [rad] about the rotation axis through the centre.");
            prm.declare_entry("rotation axis", "0, 0, 1", Anything(), "3D: the rotation axis.");
            prm.declare_entry("rotation centre",
                              "",
                              Anything(),
                              "c of the rotation (default: the surface's centre).");
            prm.declare_entry("displacement",
                              "",
                              Anything(),
                              "d(X, t), dim components in x, y, (z) (reference position) and "
                              "t, applied before the rigid motion.");
            prm.declare_entry("constants", "", Anything(), "Constants 'a=1, b=2'.");
            prm.leave_subsection();
            prm.leave_subsection();
          }
      }
      prm.leave_subsection();
    }

    ImmersedParameters
    parse_immersed_parameters(dealii::ParameterHandler &prm, const unsigned int dim)
    {
      ImmersedParameters p;
      prm.enter_subsection("immersed");
      p.scheme                  = prm.get("scheme");
      p.point_spacing           = prm.get_double("point spacing");
      p.preconditioner_distance = prm.get_double("preconditioner rebuild distance");
      p.inertia_correction      = prm.get_bool("inertia correction");
      if (!(p.point_spacing > 0))
        throw InputError("immersed/point spacing must be > 0");
      prm.enter_subsection("refinement");
      p.refinement.level    = prm.get_integer("level");
      p.refinement.band     = prm.get_double("band");
      p.refinement.interval = prm.get_integer("interval");
      prm.leave_subsection();
      for (unsigned int i = 1; i <= max_surfaces; ++i)
        {
          const std::string key = "immersed/surface " + std::to_string(i) + "/";
          prm.enter_subsection("surface " + std::to_string(i));
          SurfaceParameters s;
          s.type = prm.get("type");
          if (s.type == "none")
            {
              prm.leave_subsection();
              continue;
            }
          const bool planar = s.type == "circle" || s.type == "line" || s.type == "polyline";
          if (planar && dim != 2)
            throw InputError(key + "type: '" + s.type + "' is a curve of a 2D scene");
          if (!planar && s.type != "file" && s.type != "shell" && dim != 3)
            throw InputError(key + "type: '" + s.type + "' is a surface of a 3D scene");
          if (s.type == "file" && dim != 3)
            throw InputError(key + "type: surface files are triangle meshes of a 3D scene");
          if (s.type == "shell" && dim != 3)
            throw InputError(key + "type: shells are surfaces of a 3D scene");
          s.name = prm.get("name");
          if (s.name.empty())
            s.name = "surface" + std::to_string(i);
          for (const char c : s.name)
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
              throw InputError(key + "name: '" + s.name +
                               "' (letters, digits and '_' only: it names monitor columns)");
          for (const auto &other : p.surfaces)
            if (other.name == s.name)
              throw InputError(key + "name: '" + s.name + "' is used twice");
          const std::string centre = prm.get("centre");
          s.centre =
            centre.empty() ? std::vector<double>(dim, 0.0) : point_of(centre, key + "centre", dim);
          s.radius = prm.get_double("radius");
          s.length = prm.get_double("length");
          if (dim == 3)
            {
              s.axis = point_of(prm.get("axis"), key + "axis", 3);
              const double n =
                std::sqrt(s.axis[0] * s.axis[0] + s.axis[1] * s.axis[1] + s.axis[2] * s.axis[2]);
              if (!(n > 0))
                throw InputError(key + "axis must not be zero");
              for (auto &a : s.axis)
                a /= n;
            }
          for (const auto &item : split(prm.get("points"), ';'))
            s.points.push_back(point_of(item, key + "points", dim));
          for (const auto &item : split(prm.get("pressure probes"), ';'))
            s.pressure_probes.push_back(point_of(item, key + "pressure probes", dim));
          if (!s.pressure_probes.empty() && s.pressure_probes.size() != 2)
            throw InputError(key + "pressure probes: give exactly two points");
          s.closed        = prm.get_bool("closed");
          s.limit_surface = prm.get_bool("limit surface");
          if (s.limit_surface && dim != 3)
            throw InputError(key + "limit surface: only for the triangle nets of 3D scenes");
          s.elements    = prm.get_integer("elements");
          s.refinements = prm.get_integer("refinements");
          s.scale       = prm.get_double("scale");
          if ((s.type == "circle" || s.type == "sphere" || s.type == "disk" ||
               s.type == "cylinder" || s.type == "valve" || s.type == "leaflet") &&
              !(s.radius > 0))
            throw InputError(key + "radius must be > 0");
          if (s.type == "line" && s.points.size() != 2)
            throw InputError(key + "points: a line needs 'start ; end' (two points)");
          if (s.type == "polyline" && s.points.size() < (s.closed ? 3u : 2u))
            throw InputError(key + "points: a polyline needs at least " +
                             std::string(s.closed ? "3 points (closed)" : "2 points"));
          if (s.type == "file")
            {
              s.file = prm.get("file");
              if (s.file.empty())
                throw InputError(key + "file is empty");
              s.file = scene_file(s.file);
              if (!std::filesystem::exists(s.file))
                throw InputError(key + "file: '" + s.file + "' does not exist");
            }
          s.valve_height      = prm.get_double("valve height");
          s.free_edge_reach   = prm.get_double("free edge reach");
          s.commissure_gap    = prm.get_double("commissure gap");
          s.coaptation_height = prm.get_double("coaptation height");
          s.n_across          = prm.get_integer("intervals across");
          s.n_along           = prm.get_integer("intervals along");
          if (s.type == "leaflet")
            {
              s.hinge_direction = point_of(prm.get("hinge direction"), key + "hinge direction", 3);
              s.hinge_offset    = prm.get_double("hinge offset");
              s.leaflet_angle   = prm.get_double("leaflet angle");
              s.tip_gap         = prm.get_double("tip gap");
              using dealii::Tensor;
              const auto num = [](const double x) {
                std::ostringstream o;
                o << x;
                return o.str();
              };
              const Tensor<1, 3> a({s.axis[0], s.axis[1], s.axis[2]});
              Tensor<1, 3> e({s.hinge_direction[0], s.hinge_direction[1], s.hinge_direction[2]});
              e -= (e * a) * a;
              if (!(e.norm() > 1e-8))
                throw InputError(key + "hinge direction must not be parallel to the axis");
              e /= e.norm();
              s.hinge_direction = {e[0], e[1], e[2]};
              if (!(std::abs(s.hinge_offset) < s.radius))
                throw InputError(key + "hinge offset: |" + num(s.hinge_offset) +
                                 "| must be below the radius " + num(s.radius));
              if (!(s.tip_gap < std::abs(s.hinge_offset)))
                throw InputError(key + "tip gap: " + num(s.tip_gap) +
                                 " must be below |hinge offset| (the free edge lies between "
                                 "the centre plane and the hinge)");
              const double sine = std::sin(s.leaflet_angle * M_PI / 180);
              if (!(s.hinge_offset * sine > 0) || std::abs(sine) < std::sin(10 * M_PI / 180))
                throw InputError(key + "leaflet angle: " + num(s.leaflet_angle) +
                                 " deg: the outer arm must point away from the axis (sign of "
                                 "the hinge offset, " +
                                 num(s.hinge_offset) +
                                 ") and make at least 10 deg with it (the outline is a "
                                 "projection along the axis)");
            }

          prm.enter_subsection("motion");
          const std::string constants = prm.get("constants");
          auto             &m         = s.motion;
          m.translation  = {prm.get("translation"), constants, key + "motion/translation"};
          m.angle        = {prm.get("rotation angle"), constants, key + "motion/rotation angle"};
          m.displacement = {prm.get("displacement"), constants, key + "motion/displacement"};
          if (dim == 3)
            {
              m.axis = point_of(prm.get("rotation axis"), key + "motion/rotation axis", 3);
              const double n =
                std::sqrt(m.axis[0] * m.axis[0] + m.axis[1] * m.axis[1] + m.axis[2] * m.axis[2]);
              if (!(n > 0))
                throw InputError(key + "motion/rotation axis must not be zero");
              for (auto &a : m.axis)
                a /= n;
            }
          const std::string c = prm.get("rotation centre");
          m.centre = c.empty() ? s.centre : point_of(c, key + "motion/rotation centre", dim);
          prm.leave_subsection();
          if (s.type == "shell")
            {
              s.shell_body    = prm.get("shell body");
              s.limit_surface = true;
              if (!m.empty())
                throw InputError(key + "motion: a shell surface moves with its shell (problem "
                                       "fsi), not by a prescribed motion");
            }
          prm.leave_subsection();
          p.surfaces.push_back(std::move(s));
        }
      prm.leave_subsection();
      // the control nets of shell surfaces, as the shell module builds them
      for (auto &s : p.surfaces)
        if (s.type == "shell")
          s.shell_net = std::make_shared<const shell::SurfaceMesh>(
            shell::parse_shell_body(prm, scene_directory(), s.shell_body).mesh);
      return p;
    }

    namespace
    {
      const bool registered = ModuleParameters::add("immersed", declare_immersed_parameters);
    }
  } // namespace immersed
} // namespace valvefsi
