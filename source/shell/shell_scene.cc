#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/expression.h>
#include <valvefsi/core/parameters.h>
#include <valvefsi/core/problem.h>

#include <valvefsi/shell/mesh_generators.h>
#include <valvefsi/shell/mesh_io.h>
#include <valvefsi/shell/shell_scene.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/parsed_function.h>

#include <filesystem>
#include <sstream>

namespace valvefsi
{
  namespace shell
  {
    using namespace dealii::Patterns;

    namespace
    {
      /// Entries of one body (mesh, material, supports, loads, mass, initial state, monitors).
      void
      declare_body_parameters(dealii::ParameterHandler &prm)
      {
        prm.declare_entry("thickness", "1", Double(0.), "Shell thickness h (m).");
        prm.declare_entry("free edge ghosts",
                          "free",
                          Selection("free|extrapolated"),
                          "Ghost vertices beyond free boundary edges (no support) and symmetry "
                          "edges: free unknowns, held only by the stiffness of the boundary "
                          "elements, or extrapolated from the boundary, u_g = u_a + u_b - u_r as "
                          "they were placed (Cirak & Ortiz 2001). Extrapolated removes "
                          "near-singular Newton directions at the edges of soft membranes (the "
                          "valve's free edges, the span edges of a membrane strip). 'shell "
                          "dynamics' and 'fsi' only.");
        prm.declare_entry("kinematics",
                          "nonlinear",
                          Selection("nonlinear|linear"),
                          "nonlinear: Green-Lagrange membrane strains and the exact change of "
                          "curvature (large displacements and rotations); linear: their "
                          "linearisations (small displacements, e.g. comparisons with linear beam "
                          "and plate theory).");
        prm.declare_entry(
          "density",
          "0",
          Double(0.),
          "Mass per unit reference volume rho (kg/m^3); lumped at the control "
          "vertices, rho h times a third of every adjacent triangle's area. Used by "
          "'shell dynamics'.");
        prm.declare_entry("damping",
                          "0",
                          Double(0.),
                          "Viscous damping per unit reference area c (kg/(m^2 s)), lumped like the "
                          "mass: force -c A_v v at every vertex.");
        prm.declare_entry("nodal damping",
                          "0",
                          Double(0.),
                          "Viscous damping per physical control vertex (kg/s), added to 'damping' "
                          "(the thesis gives C per node, 0.06 g/s for the valve of 3.3.5).");
        prm.declare_entry("initial velocity",
                          "0, 0, 0",
                          Anything(),
                          "Initial velocity (m/s): three numbers (uniform, all control vertices) "
                          "or three muParser expressions in x, y, z separated by ';' (a field, "
                          "L2-projected onto the control net like the initial displacement; e.g. "
                          "a bending mode to release a structure from a straight state).");
        prm.declare_entry("initial displacement",
                          "",
                          Anything(),
                          "Optional initial displacement of the control vertices: three muParser "
                          "expressions in x, y, z separated by ';' (e.g. the exact state of a "
                          "manufactured solution at t = 0).");
        prm.declare_entry("quadrature points",
                          "3",
                          Selection("1|3|6"),
                          "Quadrature points per triangle: 1 (the thesis' barycentre rule), 3 "
                          "(degree 2) or 6 (degree 4).");
        prm.declare_entry(
          "penalty factor",
          "1e6",
          Double(1.),
          "alpha of the boundary penalties: alpha E h / l for displacements, alpha E "
          "h^3/(12 l) for rotations, l the boundary edge length.");

        prm.enter_subsection("mesh");
        prm.declare_entry("generator",
                          "rectangle",
                          Selection("rectangle|cylinder|spherical zone|sphere|disk|valve|file"),
                          "Control net: a built-in generator or a file (OBJ, STL, gmsh .msh, VTK). "
                          "A ghost layer is added around every boundary (thesis 2.2.5).");
        prm.declare_entry("file name",
                          "",
                          Anything(),
                          "Mesh file for generator = file, relative to the parameter file.");
        prm.declare_entry("refinements",
                          "0",
                          Integer(0, 8),
                          "Uniform midpoint refinements of the generated or read net.");
        prm.declare_entry("axis",
                          "0, 0, 1",
                          Anything(),
                          "The net is turned about the origin (after refinement, before the "
                          "shift) so that its z axis points along this direction, e.g. 1, 0, 0 "
                          "for a valve in a pipe along x; fibre directions turn with it.");
        prm.declare_entry("translation",
                          "0, 0, 0",
                          Anything(),
                          "Shift of the generated or read net (m), applied after refinement.");
        prm.declare_entry("perturbation",
                          "",
                          Anything(),
                          "Geometric imperfection added to the net's vertices after the shift: "
                          "three muParser expressions in x, y, z separated by ';' (m); the "
                          "perturbed net is the stress-free reference (e.g. a buckling mode "
                          "that breaks a symmetry); empty: none.");
        prm.enter_subsection("rectangle");
        prm.declare_entry("length x", "1", Double(0.), "Side along x (m).");
        prm.declare_entry("length y", "1", Double(0.), "Side along y (m).");
        prm.declare_entry("subdivisions x", "8", Integer(1), "Intervals along x.");
        prm.declare_entry("subdivisions y", "8", Integer(1), "Intervals along y.");
        prm.declare_entry("pattern",
                          "regular",
                          Selection("regular|union jack"),
                          "regular: all diagonals alike, valence 6; union jack: alternating "
                          "diagonals, valence 4 and 8 (tests extraordinary vertices).");
        prm.leave_subsection();
        prm.enter_subsection("cylinder");
        prm.declare_entry("radius", "1", Double(0.), "Radius (m); axis along z.");
        prm.declare_entry("length", "1", Double(0.), "Length along z (m).");
        prm.declare_entry("start angle",
                          "0",
                          Double(-360, 360),
                          "Azimuth where the sector starts (degrees).");
        prm.declare_entry(
          "end angle",
          "360",
          Double(-360, 720),
          "Azimuth where the sector ends (degrees); start + 360 closes the cylinder.");
        prm.declare_entry("subdivisions around", "16", Integer(1), "Intervals in azimuth.");
        prm.declare_entry("subdivisions along", "8", Integer(1), "Intervals along the axis.");
        prm.leave_subsection();
        prm.enter_subsection("spherical zone");
        prm.declare_entry("radius", "1", Double(0.), "Radius (m), centre at the origin.");
        prm.declare_entry("start polar angle",
                          "18",
                          Double(0, 180),
                          "Polar angle from +z where the zone starts (degrees), > 0.");
        prm.declare_entry("end polar angle",
                          "90",
                          Double(0, 180),
                          "Polar angle where the zone ends (degrees), < 180; 90 is the equator.");
        prm.declare_entry("start azimuth", "0", Double(-360, 360), "Azimuth start (degrees).");
        prm.declare_entry("end azimuth", "360", Double(-360, 720), "Azimuth end (degrees).");
        prm.declare_entry("subdivisions azimuthal", "16", Integer(1), "Intervals in azimuth.");
        prm.declare_entry("subdivisions polar", "8", Integer(1), "Intervals in polar angle.");
        prm.leave_subsection();
        prm.enter_subsection("sphere");
        prm.declare_entry("radius", "1", Double(0.), "Radius (m).");
        prm.declare_entry("refinements", "2", Integer(0, 7), "Refinements of the icosahedron.");
        prm.leave_subsection();
        prm.enter_subsection("disk");
        prm.declare_entry("radius", "1", Double(0.), "Radius (m), in the plane z = 0.");
        prm.declare_entry("refinements", "3", Integer(0, 8), "Refinements of the hexagon.");
        prm.leave_subsection();
        prm.enter_subsection("valve");
        {
          const generators::ValveGeometry g;
          prm.declare_entry("radius", std::to_string(g.radius), Double(0.), "Stent radius R (m).");
          prm.declare_entry("height",
                            std::to_string(g.height),
                            Double(0.),
                            "Height H from the belly bottom to the commissure tops (m).");
          prm.declare_entry("commissure height",
                            "0.15",
                            Double(0., 1.),
                            "Vertical attachment at each commissure, as a fraction of H.");
          prm.declare_entry("commissure gap",
                            "1.5",
                            Double(0., 60.),
                            "Azimuthal gap between neighbouring leaflets at a commissure (deg).");
          prm.declare_entry("free edge reach",
                            "0.6",
                            Double(0., 1.),
                            "The middle of a free edge lies this fraction of the way from the "
                            "chord between its commissures to the axis.");
          prm.declare_entry("belly sag", "0.1", Double(0., 1.), "Downward sag of the belly / H.");
          prm.declare_entry("free edge rise",
                            "0",
                            Double(0., 1.),
                            "Rise of the middle of the free edge above the commissure tops, / H "
                            "(z = H (1 + rise (1 - s^2))): leaflet material beyond the closing "
                            "line that the closed leaflets press together (the coaptation band).");
          prm.declare_entry("coaptation height",
                            "0",
                            Double(0., 2.),
                            "0: the free edge bows towards the axis (free edge reach). > 0: it "
                            "runs in plan view along the lines where the neighbouring leaflets "
                            "meet (a gap of R sin(gap/2) to each) and a vertical band of this "
                            "height (/ H, times 1 - s^2 along the edge) hangs below it: the "
                            "coaptation surfaces of a closed valve.");
          prm.declare_entry("subdivisions across",
                            "20",
                            Integer(2),
                            "Intervals from commissure to commissure (20 x 12: 273 vertices per "
                            "leaflet, 40 x 24: 1025; thesis 277 and 1049).");
          prm.declare_entry("subdivisions along",
                            "12",
                            Integer(2),
                            "Intervals attachment to free edge.");
          prm.declare_entry("fibers",
                            "asymmetric",
                            Selection("asymmetric|symmetric|none"),
                            "Fiber field (thesis Fig. 3.14): z x a3 turned by the fiber angle "
                            "about a3 everywhere (asymmetric) or by +angle / -angle on the two "
                            "halves of a leaflet (symmetric).");
          prm.declare_entry("fiber angle", "45", Double(-90., 90.), "Fiber angle (degrees).");
        }
        prm.leave_subsection();
        prm.leave_subsection(); // mesh

        prm.enter_subsection("material");
        MaterialRegistry::instance().declare(prm, "model", "st venant-kirchhoff", "shell material");
        prm.declare_entry(
          "fiber direction",
          "1, 0, 0",
          Anything(),
          "Preferred fiber direction, projected on the tangent plane of each element "
          "(anisotropic materials).");
        prm.declare_entry("fiber angle",
                          "0",
                          Double(-360, 360),
                          "Rotation of the projected fiber direction about the normal (degrees).");
        prm.declare_entry("modulus scale",
                          "",
                          Anything(),
                          "Optional factor on the moduli as a muParser expression of the reference "
                          "position x, y, z (e.g. 1 + x^2 for thesis 3.2.5); empty: 1.");
        prm.leave_subsection();

        prm.enter_subsection("boundary conditions");
        prm.declare_entry(
          "clamped",
          "",
          Anything(),
          "Boundary ids (comma-separated) where displacement and normal rotation of "
          "the limit surface vanish.");
        prm.declare_entry("pinned",
                          "",
                          Anything(),
                          "Boundary ids where the displacement vanishes and rotation is free "
                          "(simple support).");
        prm.declare_entry("fixed components",
                          "",
                          Anything(),
                          "'id : x, z ; ...': only these displacement components vanish on that "
                          "boundary, rotation free (e.g. a rigid end diaphragm).");
        prm.declare_entry("symmetry",
                          "",
                          Anything(),
                          "Symmetry planes: 'id : nx, ny, nz ; ...' (plane normal); the normal "
                          "displacement and the normal rotation vanish there.");
        prm.declare_entry("prescribed",
                          "",
                          Anything(),
                          "Boundary ids whose displacement is the function of subsection "
                          "'prescribed displacement' times the load factor.");
        prm.declare_entry("point supports",
                          "",
                          Anything(),
                          "'x, y, z ; ...': the limit points of the vertices nearest to these "
                          "reference points keep their position (a penalty spring of 'penalty "
                          "factor' x E h in each direction; rotation free), e.g. a shell hung "
                          "from a point; 'x, y, z : z' holds only the listed components (e.g. "
                          "a rigid-body translation that symmetry planes leave free).");
        prm.enter_subsection("prescribed displacement");
        dealii::Functions::ParsedFunction<3>::declare_parameters(prm, 3);
        prm.leave_subsection();
        prm.leave_subsection();

        prm.enter_subsection("loads");
        prm.declare_entry(
          "pressure",
          "0",
          Double(),
          "Follower pressure at load factor 1: force per unit current area along the "
          "current normal (Pa; negative pushes against the normal).");
        prm.declare_entry(
          "body force",
          "0, 0, 0",
          Anything(),
          "Dead body force per unit reference volume at load factor 1 (N/m^3), e.g. "
          "density times gravity.");
        prm.declare_entry("surface load",
                          "",
                          Anything(),
                          "Dead load per unit reference area at load factor 1 (N/m^2): three "
                          "muParser expressions in x, y, z separated by ';'; empty: none.");
        prm.declare_entry("point loads",
                          "",
                          Anything(),
                          "'x, y, z : fx, fy, fz ; ...': forces (N) at the limit points of the "
                          "vertices nearest to the given reference points.");
        prm.declare_entry("edge forces",
                          "",
                          Anything(),
                          "'id : fx, fy, fz ; ...': dead forces per unit reference length (N/m) on "
                          "the boundary with that id.");
        prm.declare_entry("edge moments",
                          "",
                          Anything(),
                          "'id : m ; ...': bending moments per unit length (N m/m) about the "
                          "boundary tangent (positive turns the normal counter-clockwise about the "
                          "tangent, which runs with the boundary orientation).");
        prm.leave_subsection();

        prm.enter_subsection("monitor");
        prm.declare_entry("points",
                          "",
                          Anything(),
                          "'name : x, y, z ; ...': reference points (snapped to the nearest vertex "
                          "limit point) whose displacements go into monitor.csv.");
        prm.leave_subsection();
      }
    } // namespace

    void
    declare_shell_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("shell");
      declare_body_parameters(prm);
      prm.enter_subsection("checks");
      prm.declare_entry(
        "values",
        "",
        Anything(),
        "Checks of monitor.csv columns, 'column : expected : tolerance ; ...' (the "
        "syntax of fluid/checks/values and time integration/checks/values), e.g. "
        "'tip_uz : 6.366 : 0.005': the value after the last load step, or "
        "'max(column)' / 'min(column)' over all steps. Relative tolerance "
        "(absolute if expected = 0; an expected '>= b' or '<= b' is a bound with an "
        "absolute tolerance). A failed check exits with status 4. Used by "
        "benchmark scenes and tests.");
      prm.declare_entry("final values",
                        "",
                        Anything(),
                        "Retired ('point : component : expected : tolerance'); write the checks "
                        "in 'values' (point tip, component uz: column tip_uz). A scene that sets "
                        "it is refused with the entry to write instead.");
      prm.leave_subsection();

      prm.enter_subsection("static solver");
      prm.declare_entry("load steps", "10", Integer(1), "Equal load increments to load factor 1.");
      prm.declare_entry("load factors",
                        "",
                        Anything(),
                        "Explicit comma-separated load factors (overrides load steps).");
      prm.declare_entry("max iterations", "25", Integer(1), "Newton iterations per step.");
      prm.declare_entry("tolerance",
                        "1e-9",
                        Double(0.),
                        "Newton tolerance: |R| <= tol * max(|internal forces|, |applied loads|).");
      prm.declare_entry("arc length",
                        "false",
                        Bool(),
                        "Riks arc-length continuation instead of load control (snap-through).");
      prm.declare_entry("maximum load factor",
                        "1",
                        Double(0.),
                        "Arc length: stop when the load factor reaches this value.");
      prm.declare_entry("maximum steps", "200", Integer(1), "Arc length: at most this many steps.");
      prm.declare_entry("desired iterations",
                        "6",
                        Integer(1),
                        "Step control (arc length, and load control with 'adaptive load "
                        "steps'): after a converged step in k Newton iterations the next "
                        "increment is scaled by sqrt(desired / k), between 1/2 and 'maximum "
                        "step growth'.");
      prm.declare_entry("maximum step growth",
                        "2",
                        Double(1.),
                        "Step control: the largest factor by which an increment may grow from one "
                        "step to the next.");
      prm.declare_entry("adaptive load steps",
                        "false",
                        Bool(),
                        "Load control: start with the increment of 'load steps' (or the first of "
                        "'load factors') and adapt it to the Newton iteration count instead of "
                        "visiting every load step; explicit 'load factors' are still reached "
                        "exactly, equal 'load steps' only at load factor 1.");
      prm.declare_entry("verbose iterations",
                        "true",
                        Bool(),
                        "Print the residual norm of every Newton iteration.");
      prm.leave_subsection();

      prm.enter_subsection("output");
      prm.declare_entry("every",
                        "1",
                        Integer(0),
                        "Write the limit surface every n converged steps (0: only the last).");
      prm.declare_entry("subdivisions",
                        "1",
                        Integer(0, 4),
                        "Each element is drawn as 4^n triangles of exact limit-surface points.");
      prm.leave_subsection();
      prm.leave_subsection(); // shell
      for (const std::string name : {"shell 2", "shell 3"})
        {
          prm.enter_subsection(name);
          declare_body_parameters(prm);
          prm.leave_subsection();
        }
    }

    namespace
    {
      const bool shell_parameters_registered =
        ModuleParameters::add("shell", declare_shell_parameters);

      /// Three muParser expressions in x, y, z separated by ';' as a vector function.
      std::function<Eigen::Vector3d(const Eigen::Vector3d &)>
      vector_expression(const std::string &text, const std::string &key)
      {
        std::shared_ptr<dealii::FunctionParser<3>> f =
          parse_function<3>(text, 3, "x,y,z", false, key);
        return [f](const Eigen::Vector3d &X) {
          const dealii::Point<3> p(X[0], X[1], X[2]);
          return Eigen::Vector3d(f->value(p, 0), f->value(p, 1), f->value(p, 2));
        };
      }

      SurfaceMesh
      make_mesh(dealii::ParameterHandler &prm,
                const std::string        &base,
                const std::string        &sec,
                std::string              &description,
                generators::ValveFrame   &frame)
      {
        prm.enter_subsection("mesh");
        const std::string  generator = prm.get("generator");
        SurfaceMesh        mesh;
        std::ostringstream d;
        if (generator == "rectangle")
          {
            prm.enter_subsection("rectangle");
            mesh = generators::rectangle(prm.get_double("length x"),
                                         prm.get_double("length y"),
                                         prm.get_integer("subdivisions x"),
                                         prm.get_integer("subdivisions y"),
                                         prm.get("pattern"));
            d << "rectangle " << prm.get("length x") << " x " << prm.get("length y") << ", "
              << prm.get("subdivisions x") << " x " << prm.get("subdivisions y") << " ("
              << prm.get("pattern") << ")";
            prm.leave_subsection();
          }
        else if (generator == "cylinder")
          {
            prm.enter_subsection("cylinder");
            mesh = generators::cylinder(prm.get_double("radius"),
                                        prm.get_double("length"),
                                        prm.get_double("start angle"),
                                        prm.get_double("end angle"),
                                        prm.get_integer("subdivisions around"),
                                        prm.get_integer("subdivisions along"));
            d << "cylinder R = " << prm.get("radius") << ", L = " << prm.get("length");
            prm.leave_subsection();
          }
        else if (generator == "spherical zone")
          {
            prm.enter_subsection("spherical zone");
            mesh = generators::spherical_zone(prm.get_double("radius"),
                                              prm.get_double("start polar angle"),
                                              prm.get_double("end polar angle"),
                                              prm.get_double("start azimuth"),
                                              prm.get_double("end azimuth"),
                                              prm.get_integer("subdivisions azimuthal"),
                                              prm.get_integer("subdivisions polar"));
            d << "spherical zone R = " << prm.get("radius");
            prm.leave_subsection();
          }
        else if (generator == "sphere")
          {
            prm.enter_subsection("sphere");
            mesh = generators::sphere(prm.get_double("radius"), prm.get_integer("refinements"));
            d << "sphere R = " << prm.get("radius");
            prm.leave_subsection();
          }
        else if (generator == "disk")
          {
            prm.enter_subsection("disk");
            mesh = generators::disk(prm.get_double("radius"), prm.get_integer("refinements"));
            d << "disk R = " << prm.get("radius");
            prm.leave_subsection();
          }
        else if (generator == "valve")
          {
            prm.enter_subsection("valve");
            generators::ValveGeometry g;
            g.radius            = prm.get_double("radius");
            g.height            = prm.get_double("height");
            g.commissure_height = prm.get_double("commissure height");
            g.commissure_gap    = prm.get_double("commissure gap");
            g.free_edge_reach   = prm.get_double("free edge reach");
            g.belly_sag         = prm.get_double("belly sag");
            g.free_edge_rise    = prm.get_double("free edge rise");
            g.coaptation_height = prm.get_double("coaptation height");
            g.n_across          = prm.get_integer("subdivisions across");
            g.n_along           = prm.get_integer("subdivisions along");
            g.fibers            = prm.get("fibers");
            g.fiber_angle       = prm.get_double("fiber angle");
            mesh                = generators::bioprosthetic_valve(g);
            frame.valid         = true;
            frame.radius        = g.radius;
            d << "valve R = " << g.radius << ", H = " << g.height << ", 3 leaflets of "
              << g.n_across << " x " << g.n_along << ", " << g.fibers << " fibers";
            prm.leave_subsection();
          }
        else
          {
            if (prm.get("file name").empty())
              throw InputError((sec + "/mesh: generator = file needs a 'file name'"));
            const std::string file = relative_to(base, prm.get("file name"));
            mesh                   = read_surface_mesh(file);
            d << "file " << std::filesystem::path(file).filename().string();
          }
        for (int k = 0; k < prm.get_integer("refinements"); ++k)
          {
            // keep boundary ids: they follow the parent edge's id via the midpoint's side
            const auto old_edges = mesh.boundary_edges;
            const auto old_mesh  = mesh;
            mesh                 = generators::refine_uniformly(mesh);
            std::map<std::pair<int, int>, int> id_of;
            for (const auto &e : old_edges)
              id_of[{std::min(e.a, e.b), std::max(e.a, e.b)}] = e.boundary_id;
            // refine_uniformly keeps old vertex numbers; new boundary edges have one old end
            for (auto &e : mesh.boundary_edges)
              {
                const int old_end = e.a < static_cast<int>(old_mesh.n_vertices()) ? e.a : e.b;
                const int mid     = old_end == e.a ? e.b : e.a;
                for (const auto &oe : old_edges)
                  if ((oe.a == old_end || oe.b == old_end) &&
                      (0.5 * (old_mesh.vertices[oe.a] + old_mesh.vertices[oe.b]) -
                       mesh.vertices[mid])
                          .norm() < 1e-12 * (1. + mesh.vertices[mid].norm()))
                    e.boundary_id = oe.boundary_id;
              }
          }
        if (prm.get_integer("refinements") > 0)
          d << ", refined " << prm.get("refinements") << " times";
        {
          Eigen::Vector3d a = parse_vector(prm.get("axis"), sec + "/mesh/axis");
          if (!(a.norm() > 0.))
            throw InputError(sec + "/mesh/axis must not be zero");
          a.normalize();
          const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
          if ((a - z).norm() > 1e-14)
            {
              // the rotation taking z to a (Rodrigues; a half turn about x for a = -z)
              const Eigen::Matrix3d R =
                (a + z).norm() < 1e-14
                  ? Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                  : Eigen::Matrix3d(Eigen::Quaterniond::FromTwoVectors(z, a));
              for (auto &x : mesh.vertices)
                x = R * x;
              for (auto &f : mesh.fiber_direction)
                f = R * f;
              frame.axis = R * frame.axis;
              d << ", axis (" << a[0] << ", " << a[1] << ", " << a[2] << ")";
            }
        }
        const Eigen::Vector3d shift =
          parse_vector(prm.get("translation"), sec + "/mesh/translation");
        if (shift.norm() > 0.)
          {
            for (auto &x : mesh.vertices)
              x += shift;
            frame.origin += shift;
            d << ", shifted by (" << shift[0] << ", " << shift[1] << ", " << shift[2] << ")";
          }
        if (!prm.get("perturbation").empty())
          {
            const auto f = vector_expression(prm.get("perturbation"), sec + "/mesh/perturbation");
            for (auto &x : mesh.vertices)
              x += f(x);
            d << ", perturbed";
          }
        prm.leave_subsection();
        mesh.validate((sec + "/mesh (") + generator + ")");
        mesh.add_ghost_layer();
        description = d.str();
        return mesh;
      }

      /// The message for a scene that still sets the retired 'final values': the entry of
      /// 'values' that means the same ('point : ux : expected : tol' is 'point_ux : expected :
      /// tol').
      std::string
      retired_final_values(const std::string &text, const std::string &sec)
      {
        std::string converted;
        for (const auto &item : split(text, ';'))
          {
            const auto parts = split(item, ':');
            if (parts.size() != 4 || (parts[1] != "ux" && parts[1] != "uy" && parts[1] != "uz"))
              return "parameter '" + sec + "/checks/final values' is retired, and its entry '" +
                     item + "' has no monitor column (only ux, uy, uz are columns: " +
                     "<point>_ux ...); write the checks in '" + sec +
                     "/checks/values' as 'column : expected : tolerance'";
            converted += (converted.empty() ? "" : " ; ") + parts[0] + "_" + parts[1] + " : " +
                         parts[2] + " : " + parts[3];
          }
        return "parameter '" + sec + "/checks/final values' is retired: the checks are '" + sec +
               "/checks/values' on the monitor.csv columns ('column : expected : tolerance'); "
               "write 'set values = " +
               converted + "'";
      }
    } // namespace

    ShellScene
    parse_shell_scene(dealii::ParameterHandler &prm, const std::string &base)
    {
      return parse_shell_body(prm, base, "shell");
    }

    void
    lumped_mass_and_damping(const ShellScene &sc,
                            const ShellModel &model,
                            Eigen::VectorXd  &m,
                            Eigen::VectorXd  &c)
    {
      const Eigen::VectorXd area = model.lumped_vertex_areas();
      const auto           &mesh = model.get_mesh();
      m                          = sc.density * sc.settings.thickness * area;
      c                          = sc.damping * area;
      for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
        if (mesh.ghost_vertex.empty() || !mesh.ghost_vertex[v])
          c[v] += sc.nodal_damping;
    }

    ShellScene
    parse_shell_body(dealii::ParameterHandler &prm, const std::string &base, const std::string &sec)
    {
      (void)shell_parameters_registered;
      ShellScene scene;
      scene.name = sec;
      prm.enter_subsection(sec);
      ShellSettings &s          = scene.settings;
      s.thickness               = prm.get_double("thickness");
      s.quadrature_points       = prm.get_integer("quadrature points");
      s.penalty_factor          = prm.get_double("penalty factor");
      s.linear_kinematics       = prm.get("kinematics") == "linear";
      s.extrapolate_free_ghosts = prm.get("free edge ghosts") == "extrapolated";
      scene.density             = prm.get_double("density");
      scene.damping             = prm.get_double("damping");
      scene.nodal_damping       = prm.get_double("nodal damping");
      if (prm.get("initial velocity").find(';') != std::string::npos)
        scene.initial_velocity_field =
          vector_expression(prm.get("initial velocity"), sec + "/initial velocity");
      else
        scene.initial_velocity =
          parse_vector(prm.get("initial velocity"), sec + "/initial velocity");
      if (!prm.get("initial displacement").empty())
        scene.initial_displacement =
          vector_expression(prm.get("initial displacement"), sec + "/initial displacement");

      scene.mesh = make_mesh(prm, base, sec, scene.mesh_description, scene.valve);

      prm.enter_subsection("material");
      scene.material_name = prm.get("model");
      scene.material      = MaterialRegistry::instance().create(prm, "model");
      s.fiber_direction =
        parse_vector(prm.get("fiber direction"), (sec + "/material/fiber direction"));
      s.fiber_angle = prm.get_double("fiber angle");
      if (!prm.get("modulus scale").empty())
        {
          std::shared_ptr<dealii::FunctionParser<3>> f =
            parse_function<3>(prm.get("modulus scale"),
                              1,
                              "x,y,z",
                              false,
                              sec + "/material/modulus scale");
          s.modulus_scale = [f](const Eigen::Vector3d &X) {
            return f->value(dealii::Point<3>(X[0], X[1], X[2]));
          };
        }
      prm.leave_subsection();

      prm.enter_subsection("boundary conditions");
      using Support = ShellSettings::Support;
      for (const int id : parse_ids(prm.get("clamped"), (sec + "/boundary conditions/clamped")))
        s.supports.push_back({id, Support::clamped});
      for (const int id : parse_ids(prm.get("pinned"), (sec + "/boundary conditions/pinned")))
        s.supports.push_back({id, Support::pinned});
      for (const auto &[id, comps] : parse_pairs(prm.get("fixed components"),
                                                 (sec + "/boundary conditions/fixed components")))
        {
          Support sup{parse_ids(id, (sec + "/boundary conditions/fixed components")).at(0),
                      Support::pinned};
          sup.components = {{false, false, false}};
          for (const auto &c : split(comps, ','))
            {
              if (c != "x" && c != "y" && c != "z")
                throw InputError((sec + "/boundary conditions/fixed components: component '") + c +
                                 "' is not x, y or z");
              sup.components[c[0] - 'x'] = true;
            }
          s.supports.push_back(sup);
        }
      for (const auto &[id, normal] :
           parse_pairs(prm.get("symmetry"), (sec + "/boundary conditions/symmetry")))
        {
          Support sup{parse_ids(id, (sec + "/boundary conditions/symmetry")).at(0),
                      Support::symmetry};
          sup.plane_normal = parse_vector(normal, (sec + "/boundary conditions/symmetry"));
          if (sup.plane_normal.norm() == 0.)
            throw InputError((sec + "/boundary conditions/symmetry: zero plane normal"));
          sup.plane_normal.normalize();
          s.supports.push_back(sup);
        }
      for (const auto &entry : split(prm.get("point supports"), ';'))
        {
          // 'x, y, z' holds all components; 'x, y, z : z' only those listed
          const std::string key   = sec + "/boundary conditions/point supports";
          const auto        colon = entry.find(':');
          s.point_supports.push_back(parse_vector(entry.substr(0, colon), key));
          std::array<bool, 3> held = {{true, true, true}};
          if (colon != std::string::npos)
            {
              held = {{false, false, false}};
              for (const auto &c : split(entry.substr(colon + 1), ','))
                {
                  if (c != "x" && c != "y" && c != "z")
                    throw InputError(key + ": component '" + c + "' is not x, y or z");
                  held[c[0] - 'x'] = true;
                }
            }
          s.point_support_components.push_back(held);
        }
      const auto prescribed =
        parse_ids(prm.get("prescribed"), (sec + "/boundary conditions/prescribed"));
      if (!prescribed.empty())
        {
          prm.enter_subsection("prescribed displacement");
          auto f = std::make_shared<dealii::Functions::ParsedFunction<3>>(3);
          f->parse_parameters(prm);
          prm.leave_subsection();
          for (const int id : prescribed)
            {
              Support sup{id, Support::prescribed};
              sup.displacement = [f](const Eigen::Vector3d &X) {
                const dealii::Point<3> p(X[0], X[1], X[2]);
                return Eigen::Vector3d(f->value(p, 0), f->value(p, 1), f->value(p, 2));
              };
              s.supports.push_back(sup);
            }
        }
      prm.leave_subsection();

      prm.enter_subsection("loads");
      s.pressure   = prm.get_double("pressure");
      s.body_force = parse_vector(prm.get("body force"), (sec + "/loads/body force"));
      if (!prm.get("surface load").empty())
        s.surface_load = vector_expression(prm.get("surface load"), sec + "/loads/surface load");
      for (const auto &[x, f] : parse_pairs(prm.get("point loads"), (sec + "/loads/point loads")))
        s.point_loads.push_back({parse_vector(x, (sec + "/loads/point loads")),
                                 parse_vector(f, (sec + "/loads/point loads"))});
      for (const auto &[id, f] : parse_pairs(prm.get("edge forces"), (sec + "/loads/edge forces")))
        {
          ShellSettings::EdgeLoad load;
          load.boundary_id      = parse_ids(id, (sec + "/loads/edge forces")).at(0);
          load.force_per_length = parse_vector(f, (sec + "/loads/edge forces"));
          s.edge_loads.push_back(load);
        }
      for (const auto &[id, m] :
           parse_pairs(prm.get("edge moments"), (sec + "/loads/edge moments")))
        {
          const int    bid = parse_ids(id, (sec + "/loads/edge moments")).at(0);
          const double mv  = parse_double(m, (sec + "/loads/edge moments"));
          auto it = std::find_if(s.edge_loads.begin(), s.edge_loads.end(), [&](const auto &l) {
            return l.boundary_id == bid;
          });
          if (it == s.edge_loads.end())
            {
              ShellSettings::EdgeLoad load;
              load.boundary_id = bid;
              s.edge_loads.push_back(load);
              it = s.edge_loads.end() - 1;
            }
          it->moment_per_length = mv;
        }
      prm.leave_subsection();

      prm.enter_subsection("monitor");
      for (const auto &[name, x] : parse_pairs(prm.get("points"), (sec + "/monitor/points")))
        scene.monitors.push_back({name, parse_vector(x, (sec + "/monitor/points"))});
      prm.leave_subsection();

      if (sec != "shell")
        {
          prm.leave_subsection();
          return scene;
        }
      prm.enter_subsection("checks");
      if (!prm.get("final values").empty())
        throw InputError(retired_final_values(prm.get("final values"), sec));
      scene.checks = parse_monitor_checks(prm.get("values"), sec + "/checks/values");
      for (const auto &c : scene.checks)
        if (c.reduction == "strouhal")
          throw InputError("parameter '" + sec + "/checks/values': " + c.name() +
                           " needs a time-dependent problem (the static rows are load steps)");
      prm.leave_subsection();

      prm.enter_subsection("static solver");
      scene.solver.n_steps        = prm.get_integer("load steps");
      scene.solver.max_iterations = prm.get_integer("max iterations");
      scene.solver.tolerance      = prm.get_double("tolerance");
      for (const auto &f : split(prm.get("load factors"), ','))
        scene.solver.load_factors.push_back(parse_double(f, (sec + "/static solver/load factors")));
      for (unsigned int k = 1; k < scene.solver.load_factors.size(); ++k)
        if (!(scene.solver.load_factors[k] > scene.solver.load_factors[k - 1]))
          throw InputError((sec + "/static solver/load factors: must increase"));
      scene.solver.arc_length           = prm.get_bool("arc length");
      scene.solver.lambda_max           = prm.get_double("maximum load factor");
      scene.solver.max_arc_length_steps = prm.get_integer("maximum steps");
      scene.solver.desired_iterations   = prm.get_integer("desired iterations");
      scene.solver.max_growth           = prm.get_double("maximum step growth");
      scene.solver.adaptive_load_steps  = prm.get_bool("adaptive load steps");
      scene.verbose_iterations          = prm.get_bool("verbose iterations");
      prm.leave_subsection();

      prm.enter_subsection("output");
      scene.output_every        = prm.get_integer("every");
      scene.output_subdivisions = prm.get_integer("subdivisions");
      prm.leave_subsection();
      prm.leave_subsection(); // shell
      return scene;
    }
  } // namespace shell
} // namespace valvefsi
