#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>
#include <valvefsi/core/problem.h>

#include <valvefsi/fluid/fluid_parameters.h>
#include <valvefsi/fluid/postprocessor.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "fluid_parameters_internal.h"

namespace valvefsi
{
  namespace fluid
  {
    namespace
    {
      using namespace dealii::Patterns;

      void
      declare_expression(dealii::ParameterHandler &prm,
                         const std::string        &name,
                         const std::string        &default_value,
                         const std::string        &doc)
      {
        prm.declare_entry(name, default_value, Anything(), doc);
      }

      void
      declare(dealii::ParameterHandler &prm)
      {
        prm.enter_subsection("fluid");
        {
          prm.declare_entry("kinematic viscosity",
                            "1e-3",
                            Double(0),
                            "Kinematic viscosity nu [m^2/s] (> 0).");
          prm.declare_entry("density",
                            "1",
                            Double(0),
                            "Density rho [kg/m^3]; scales forces and pressure to physical units "
                            "(the solver works with the kinematic pressure p/rho).");
          prm.enter_subsection("turbulence");
          prm.declare_entry("model",
                            "none",
                            Selection("none|smagorinsky|dynamic smagorinsky"),
                            "Subgrid-scale model. smagorinsky: the eddy viscosity nu_t = (C_s "
                            "Delta)^2 sqrt(2 S:S) of the extrapolated velocity u* (S its "
                            "symmetric gradient, Delta the cell's volume^(1/dim) divided by the "
                            "velocity degree) is added to nu in the momentum equation's "
                            "(Laplacian-form) viscous term (doc/theory/fluid.md). dynamic "
                            "smagorinsky: C_s^2 per cell from the Germano-Lilly identity with the "
                            "cell mean as the test filter (width ratio = velocity degree), "
                            "clipped to [0, smagorinsky constant^2]; it vanishes in laminar shear "
                            "and at walls, so no wall damping is needed.");
          prm.declare_entry("smagorinsky constant",
                            "0.1",
                            Double(0),
                            "C_s (0.17 for isotropic turbulence after Lilly; 0.1 is usual "
                            "for wall-bounded and transitional flows; no wall damping). For "
                            "the dynamic model: the upper bound of the computed C_s.");
          prm.leave_subsection();
          prm.declare_entry("velocity degree",
                            "2",
                            Integer(2, 4),
                            "Polynomial degree k+1 of the Taylor-Hood pair Q(k+1)/Qk.");
          prm.declare_entry(
            "geometry",
            "cartesian",
            Selection("cartesian|axisymmetric"),
            "cartesian: the plane (2D) or spatial (3D) equations. axisymmetric (dimension 2 "
            "only): swirl-free flow in a body of revolution, solved on the meridional half "
            "plane with x the axial coordinate z and y the radius r >= 0; the weak form is "
            "weighted by 2 pi r and carries the hoop terms nu u_r/r^2 and u_r/r in the "
            "divergence (doc/theory/fluid.md). The axis r = 0 needs the boundary condition "
            "'axis'. Forces, fluxes, energies and norms are those of the 3D body.");
          prm.declare_entry(
            "grad-div stabilization",
            "0",
            Double(0),
            "gamma [m^2/s] of the term gamma (div u, div v) added to the momentum equation "
            "(Olshanskii & Reusken 2004): it penalizes the pointwise divergence that the "
            "Taylor-Hood pair leaves in the velocity, which grows in convection-dominated flows "
            "on coarse meshes. Couples the velocity components (the momentum matrix gets all "
            "component couplings). A common choice is gamma ~ |u| h; 0 switches it off.");
          prm.declare_entry("mapping degree",
                            "0",
                            Integer(0, 4),
                            "Degree of the MappingQ on curved cells; 0 uses the velocity degree.");

          prm.enter_subsection("mesh");
          prm.declare_entry(
            "type",
            "hyper rectangle",
            Selection("hyper rectangle|cavity|channel with cylinder|channel with obstacle|tank|"
                      "tensor grid|pipe|file"),
            "hyper rectangle: box lower..upper with 'subdivisions' cells, boundary "
            "ids 0..2dim-1 (x-, x+, y-, y+, z-, z+). cavity: unit square/cube, ids "
            "as hyper rectangle (lid = id 3). channel with cylinder: the DFG "
            "benchmark geometry (GridGenerator::channel_with_cylinder; ids 0 "
            "inflow, 1 outflow, 2 cylinder, 3 walls). channel with obstacle: the box "
            "lower..upper with 'subdivisions' cells less the cells inside the box "
            "'obstacle lower'..'obstacle upper' (e.g. the square cylinder of Wall's "
            "flap; in 3D a slab whose z range the obstacle spans), box faces ids "
            "as hyper rectangle, obstacle faces id 2 dim. tank: box with a uniform "
            "region of interest, stretched by tanh towards the walls (thesis 4.2), "
            "ids as hyper rectangle; with an obstacle box (e.g. the wall of a "
            "pulsed jet's nozzle) its cells are removed and its faces get id 2 dim. "
            "tensor grid: the box of the grid lines 'grid x/y/z' (graded segments), ids as "
            "hyper rectangle, less an optional obstacle box as in the tank. pipe: 3D cylinder along x of 'radius' and "
            "'length' starting at x=0 (ids 0 wall, 1 inlet, 2 outlet). file: read "
            "'file' (gmsh .msh, .ucd/.inp or .vtk), ids from the file.");
          prm.declare_entry("file",
                            "",
                            Anything(),
                            "Mesh file for type = file (relative to the "
                            "scene file).");
          prm.declare_entry("initial refinement", "0", Integer(0, 12), "Global refinements.");
          prm.declare_entry("boundary id boxes",
                            "",
                            Anything(),
                            "Re-number boundary faces of any mesh type: entries 'id : x0, y0[, z0] "
                            ": x1, y1[, z1]' separated by ';'. Every boundary face whose centre "
                            "lies in the closed box gets the id; entries are applied in order "
                            "(a later box overrides an earlier one). E.g. the open top of a "
                            "side wall: '6 : 1, 0.875, 0 : 1, 1, 1'. A box that catches no face "
                            "is an error.");
          prm.declare_entry("lower corner",
                            "0, 0, 0",
                            Anything(),
                            "hyper rectangle / tank: "
                            "lower corner (dim numbers "
                            "are used).");
          prm.declare_entry("upper corner",
                            "1, 1, 1",
                            Anything(),
                            "hyper rectangle / tank: upper "
                            "corner.");
          prm.declare_entry("subdivisions",
                            "1, 1, 1",
                            Anything(),
                            "hyper rectangle / tank: "
                            "cells per direction before "
                            "refinement.");
          for (const char *axis : {"x", "y", "z"})
            prm.declare_entry(std::string("grid ") + axis,
                              "",
                              Anything(),
                              "tensor grid: the grid lines along this axis as segments 'from : "
                              "to : cells [: ratio] ; ...' (contiguous; ratio = size of the "
                              "last cell / size of the first, geometric grading; default 1).");
          prm.declare_entry("obstacle lower",
                            "0, 0, 0",
                            Anything(),
                            "channel with obstacle, tank: lower corner of the removed box; its "
                            "faces must lie on grid lines of the mesh (tank: of the stretched "
                            "mesh, e.g. on the region of interest's uniform lines). A tank "
                            "without a box (the default, lower = upper) has no obstacle.");
          prm.declare_entry("obstacle upper",
                            "0, 0, 0",
                            Anything(),
                            "channel with obstacle, tank: upper corner of the removed box.");
          prm.declare_entry("region of interest lower",
                            "0, 0, 0",
                            Anything(),
                            "tank: lower corner of the uniformly resolved region.");
          prm.declare_entry("region of interest upper",
                            "0, 0, 0",
                            Anything(),
                            "tank: upper corner of the uniformly resolved region.");
          prm.declare_entry("stretching",
                            "2",
                            Double(0.01, 20),
                            "tank: tanh stretching strength outside the region of interest.");
          prm.declare_entry("radius", "1", Double(0), "pipe: radius.");
          prm.declare_entry("length", "1", Double(0), "pipe: length along x.");
          prm.declare_entry("axial cells", "4", Integer(1), "pipe: cells along the axis.");
          prm.declare_entry("sinus start",
                            "0",
                            Double(),
                            "pipe: x where the sinus (a lobed bulge of the wall, the aortic "
                            "root) begins.");
          prm.declare_entry("sinus length",
                            "0",
                            Double(0),
                            "pipe: axial length of the sinus (0: a straight pipe). The wall "
                            "radius is R (1 + bulge sin^2(pi (x - start) / length) g(theta)) "
                            "with g = c + (1 - c) cos^2(lobes (theta - orientation) / 2).");
          prm.declare_entry("sinus bulge",
                            "0.3",
                            Double(0, 2),
                            "pipe: largest relative growth of the radius (at a lobe's centre).");
          prm.declare_entry("sinus commissure fraction",
                            "0.3",
                            Double(0, 1),
                            "pipe: c, the bulge at the commissures (between lobes) as a "
                            "fraction of that at the lobes' centres.");
          prm.declare_entry("sinus lobes", "3", Integer(1, 12), "pipe: number of lobes.");
          prm.declare_entry("sinus orientation",
                            "0",
                            Double(),
                            "pipe: angle [deg] of the first lobe's centre about x, from +y "
                            "towards +z.");
          prm.declare_entry("shell region width",
                            "0.03",
                            Double(0, 0.05),
                            "channel with cylinder: width of the layer of shells around the "
                            "cylinder.");
          prm.declare_entry("number of shells",
                            "2",
                            Integer(1),
                            "channel with cylinder: shells "
                            "around the cylinder.");
          prm.declare_entry("skewness",
                            "2",
                            Double(0),
                            "channel with cylinder: concentration of "
                            "the shells at the cylinder.");
          prm.declare_entry("cylinder position",
                            "0.2",
                            Double(0.15, 1.5),
                            "channel with cylinder: x of the cylinder centre. deal.II builds the "
                            "2D benchmark geometry (centre 0.2, length 2.2); a larger value "
                            "stretches the inflow part and lengthens the channel by the same "
                            "amount (0.5 gives the 3D benchmark channel of length 2.5).");
          prm.leave_subsection();

          prm.enter_subsection("time stepping");
          prm.declare_entry("scheme",
                            "bdf2",
                            Selection("bdf2|bdf1"),
                            "Incremental pressure correction in rotational form (Guermond, Minev "
                            "& Shen 2006) with BDF2 (second order; the first step is BDF1) or "
                            "BDF1.");
          prm.declare_entry("time step", "1e-2", Double(0), "dt [s].");
          prm.declare_entry("end time", "1", Double(0), "Final time [s].");
          prm.declare_entry("maximum steps",
                            "1000000000",
                            Integer(1),
                            "Stop after this many "
                            "steps.");
          prm.declare_entry("steady state tolerance",
                            "0",
                            Double(0),
                            "If > 0, stop when max|u^{n+1}-u^n| / (dt max|u^{n+1}|) drops below "
                            "it (steady problems such as DFG 2D-1).");
          prm.declare_entry("checkpoint interval",
                            "0",
                            Integer(0),
                            "Write a checkpoint every N steps (0: none): the distributed mesh "
                            "with all time levels of velocity and pressure, in the output "
                            "directory as checkpoint, checkpoint_fixed.data, checkpoint.info and "
                            "checkpoint.state (each replaced by the next; the previous set is "
                            "kept as checkpoint-previous*). Also written when a step fails.");
          prm.declare_entry("restart file",
                            "",
                            Anything(),
                            "Continue from this checkpoint (the path of the file 'checkpoint' "
                            "written by a run of the same scene, relative to the scene file): "
                            "time levels, time and step are taken from it; monitor.csv, "
                            "solver_log.csv and fluid.pvd of the output directory are continued "
                            "(rows and frames up to the restart time kept). The momentum "
                            "preconditioner is rebuilt at the first step: the continued run is "
                            "bitwise that of the run without a stop when the checkpoint falls "
                            "on a rebuild step, otherwise it agrees to the solver tolerances.");
          prm.declare_entry(
            "convection",
            "implicit",
            Selection("implicit|explicit"),
            "Time discretization of the convection term. implicit: the extrapolated velocity "
            "u* = 2u^n - u^(n-1) convects the unknown (linearized Oseen form, skew-symmetric): "
            "the momentum matrix is assembled every step and its preconditioner rebuilt every "
            "few steps; runs at CFL 1-2. explicit: the convection (u*.grad)u* goes to the "
            "right-hand side (IMEX BDF2), so that the momentum operator a0/dt M + nu K (plus "
            "grad-div and the immersed penalty) is constant: assembled once per mesh and time "
            "step, preconditioner built once, solved by CG; each step assembles a right-hand "
            "side only (3.8-7x faster per step in 3D, doc/fluid-benchmarks.md). Its stable CFL "
            "number falls with the cell Reynolds number |u|h/nu: 1.4 at 0.3, 0.1-0.2 at 50 "
            "(doc/theory/fluid.md). The eddy viscosity of a turbulence model and the outflow "
            "stabilization are explicit too.");
          prm.declare_entry("explicit convection CFL limit",
                            "0.5",
                            Double(0),
                            "With 'convection = explicit': a step whose extrapolated velocity "
                            "gives max dt |u*| degree / diameter above this value over a cell "
                            "(or an explicit eddy-viscosity diffusion number dt nu_t (degree / "
                            "diameter)^2 above 0.5) stops the run with exit 3.");
          prm.leave_subsection();

          prm.enter_subsection("initial condition");
          declare_expression(prm,
                             "velocity",
                             "",
                             "u(x, 0): dim components separated by ';' "
                             "(muParser, variables x, y, z, t); empty = 0.");
          declare_expression(prm,
                             "pressure",
                             "",
                             "Kinematic pressure p/rho at t = 0 (empty = 0). "
                             "With an exact solution, both default to it.");
          prm.declare_entry("constants",
                            "",
                            Anything(),
                            "Constants 'a=1, b=2' of the expressions "
                            "in this subsection.");
          prm.leave_subsection();

          prm.enter_subsection("exact solution");
          declare_expression(prm,
                             "velocity",
                             "",
                             "Exact velocity (for error norms); empty = none.");
          declare_expression(prm,
                             "pressure",
                             "",
                             "Exact kinematic pressure (compared after "
                             "removing the mean).");
          prm.declare_entry("constants", "", Anything(), "Constants of these expressions.");
          prm.declare_entry("built-in",
                            "none",
                            Selection("none|womersley"),
                            "A built-in exact solution instead of the expressions. womersley: "
                            "flow driven by the pressure gradient -dp/dx = A cos(omega t), in a "
                            "pipe of radius R around the x axis (3D, u = Re{A/(i omega) (1 - "
                            "J0(i^1.5 alpha r/R)/J0(i^1.5 alpha)) e^(i omega t)}, alpha = R "
                            "sqrt(omega/nu)) or between plates at y = -R, R (2D, cosh instead of "
                            "J0). The gradient enters as the body force (set automatically if "
                            "the body force is empty); the kinematic pressure is zero.");
          prm.declare_entry("radius", "1", Double(0), "womersley: R.");
          prm.declare_entry("amplitude", "1", Double(), "womersley: A [m/s^2].");
          prm.declare_entry("angular frequency", "1", Double(0), "womersley: omega [1/s].");
          prm.leave_subsection();

          prm.enter_subsection("body force");
          declare_expression(prm,
                             "function",
                             "",
                             "Body force per unit mass f(x, t), dim "
                             "components; empty = 0.");
          prm.declare_entry("constants", "", Anything(), "Constants of the expression.");
          prm.leave_subsection();

          declare_boundary_parameters(prm);
          declare_vortex_ring_parameters(prm);
          declare_hemodynamics_parameters(prm);

          prm.enter_subsection("linear solvers");
          prm.declare_entry("momentum preconditioner",
                            "ilu",
                            Selection("ilu|amg|jacobi"),
                            "Preconditioner of GMRES for the momentum step (Trilinos).");
          prm.declare_entry("momentum tolerance", "1e-10", Double(0), "Relative residual.");
          prm.declare_entry("pressure tolerance",
                            "1e-10",
                            Double(0),
                            "Relative residual of the pressure Poisson (CG).");
          prm.declare_entry(
            "pressure preconditioner",
            "amg",
            Selection("amg|multigrid"),
            "Preconditioner of the pressure Poisson CG: amg (Trilinos ML on the assembled "
            "matrix) or multigrid (geometric multigrid over the levels of the mesh: "
            "matrix-free Laplace operators on every level, Chebyshev smoothing, CG on the "
            "coarse mesh; linear pressure, i.e. velocity degree 2, Cartesian geometries). "
            "Without an open boundary the multigrid solves the singular problem instead of "
            "pinning one pressure DoF.");
          prm.declare_entry("pressure smoother degree",
                            "5",
                            Integer(1, 20),
                            "Multigrid: degree of the Chebyshev smoother on each level "
                            "(matrix-vector products per smoothing step).");
          prm.declare_entry("maximum iterations", "2000", Integer(1), "Per linear solve.");
          prm.declare_entry("preconditioner rebuild interval",
                            "10",
                            Integer(1),
                            "Momentum ILU or AMG: rebuilt every this many steps and after mesh "
                            "changes, reused in between (GMRES still solves each step's matrix to "
                            "the tolerance).");
          prm.declare_entry(
            "right-hand side evaluation",
            "matrix-free",
            Selection("matrix-free|fe-values"),
            "How the cell integrals of the per-step right-hand sides are evaluated: "
            "matrix-free (sum factorization with FEEvaluation: the volume terms of the "
            "explicit-convection momentum right-hand side and the divergence of the "
            "projection; in the axisymmetric geometry and with the dynamic Smagorinsky model "
            "the FEValues loops are used) or fe-values (FEValues loops throughout). Both "
            "give the same vectors to rounding.");
          prm.leave_subsection();

          prm.enter_subsection("mesh adaptation");
          prm.declare_entry("enable", "false", Bool(), "Adapt the mesh during the run.");
          prm.declare_entry(
            "indicator",
            "kelly",
            Selection("kelly|vorticity"),
            "kelly: Kelly estimator of the velocity; vorticity: ||curl u||_L2(K) h_K"
            " per cell.");
          prm.declare_entry("interval", "10", Integer(1), "Adapt every this many steps.");
          prm.declare_entry("refine fraction",
                            "0.3",
                            Double(0, 1),
                            "Fixed fraction of the "
                            "indicator to refine.");
          prm.declare_entry("coarsen fraction", "0.1", Double(0, 1), "Fixed fraction to coarsen.");
          prm.declare_entry("minimum level", "0", Integer(0), "Coarsest refinement level.");
          prm.declare_entry("maximum level", "4", Integer(0), "Finest refinement level.");
          prm.leave_subsection();

          declare_monitor_parameters(prm);

          prm.enter_subsection("output");
          prm.declare_entry("interval",
                            "0",
                            Integer(0),
                            "Write fields every N steps (0: initial "
                            "and final state only).");
          prm.declare_entry("time interval",
                            "0",
                            Double(0),
                            "Write fields every this much "
                            "simulated time (0: off).");
          prm.declare_entry("subdivisions",
                            "0",
                            Integer(0, 8),
                            "Patch subdivisions per cell (0: velocity degree).");
          prm.leave_subsection();

          prm.enter_subsection("postprocessors");
          prm.declare_entry("list",
                            "automatic",
                            Anything(),
                            "Postprocessors, separated by commas, in the order of their "
                            "columns; 'automatic': every postprocessor whose monitor settings "
                            "are given (forces, point values, line samples, flow statistics, "
                            "errors, vortex fields in this order). Available:" +
                              PostprocessorRegistry<2>::instance().documentation());
          prm.leave_subsection();

          prm.enter_subsection("checks");
          prm.declare_entry("values",
                            "",
                            Anything(),
                            "'column : expected : tolerance ; ...' with column a monitor column "
                            "name, optionally 'max(column)' or 'min(column)' over the rows from "
                            "'start time' on, or 'strouhal(column)': the frequency of the "
                            "column's oscillation (mean crossings from 'start time' on) times "
                            "reference length / reference velocity of subsection monitors; the "
                            "final value otherwise. Relative tolerance (absolute if expected = 0). "
                            "An expected value '>= b' or '<= b' is a bound, with an absolute "
                            "tolerance. A failed check exits with status 4.");
          prm.declare_entry("start time",
                            "0",
                            Double(0),
                            "Start of the window of max, min and "
                            "strouhal checks.");
          prm.leave_subsection();
        }
        prm.leave_subsection();
      }

      const bool registered = ModuleParameters::add("fluid", declare);

    } // namespace

    void
    declare_fluid_parameters(dealii::ParameterHandler &prm)
    {
      (void)registered;
      declare(prm);
    }

    FluidParameters
    parse_fluid_parameters(dealii::ParameterHandler &prm, const unsigned int dim)
    {
      FluidParameters f;
      f.dimension = dim;
      prm.enter_subsection("fluid");
      f.viscosity = prm.get_double("kinematic viscosity");
      if (!(f.viscosity > 0))
        throw InputError("parameter 'fluid/kinematic viscosity': must be > 0 (got " +
                         prm.get("kinematic viscosity") + ")");
      f.density = prm.get_double("density");
      if (!(f.density > 0))
        throw InputError("parameter 'fluid/density': must be > 0");
      prm.enter_subsection("turbulence");
      f.turbulence.model                = prm.get("model");
      f.turbulence.smagorinsky_constant = prm.get_double("smagorinsky constant");
      prm.leave_subsection();
      f.velocity_degree = prm.get_integer("velocity degree");
      f.grad_div        = prm.get_double("grad-div stabilization");
      f.mapping_degree  = prm.get_integer("mapping degree");
      f.geometry        = prm.get("geometry");
      if (f.axisymmetric() && dim != 2)
        throw InputError("parameter 'fluid/geometry': axisymmetric needs 'set dimension = 2' "
                         "(the meridional half plane), got dimension " +
                         std::to_string(dim));
      if (f.mapping_degree == 0)
        f.mapping_degree = f.velocity_degree;

      auto &m = f.mesh;
      prm.enter_subsection("mesh");
      m.type               = prm.get("type");
      m.file               = prm.get("file");
      m.initial_refinement = prm.get_integer("initial refinement");
      const auto corner    = [&](const std::string &key) {
        auto v = parse_numbers(prm.get(key), "fluid/mesh/" + key);
        if (v.size() < dim)
          throw InputError("parameter 'fluid/mesh/" + key + "': needs " + std::to_string(dim) +
                           " numbers");
        v.resize(dim);
        return v;
      };
      m.lower          = corner("lower corner");
      m.upper          = corner("upper corner");
      m.roi_lower      = corner("region of interest lower");
      m.roi_upper      = corner("region of interest upper");
      m.obstacle_lower = corner("obstacle lower");
      m.obstacle_upper = corner("obstacle upper");
      for (const auto &entry : split(prm.get("boundary id boxes"), ';'))
        {
          const std::string key   = "fluid/mesh/boundary id boxes";
          const auto        parts = split(entry, ':');
          if (parts.size() != 3)
            throw InputError(
              "parameter '" + key + "': entry '" + entry +
              "' is not 'id : lower corner : upper corner' (entries are separated by ';', "
              "coordinates by ',')");
          MeshParameters::BoundaryBox box;
          const auto                  id = parse_numbers(parts[0], key);
          if (id.size() != 1 || id[0] < 0 || id[0] != std::floor(id[0]) || id[0] > 254)
            throw InputError("parameter '" + key + "': entry '" + entry +
                             "': the id must be one integer in 0..254");
          box.id    = static_cast<unsigned int>(id[0]);
          box.lower = parse_numbers(parts[1], key);
          box.upper = parse_numbers(parts[2], key);
          if (box.lower.size() != dim || box.upper.size() != dim)
            throw InputError("parameter '" + key + "': entry '" + entry + "': corners need " +
                             std::to_string(dim) + " coordinates");
          for (unsigned int d = 0; d < dim; ++d)
            if (box.upper[d] < box.lower[d])
              throw InputError("parameter '" + key + "': entry '" + entry +
                               "': the upper corner must not be below the lower one");
          m.boundary_boxes.push_back(box);
        }
      for (const double s : corner("subdivisions"))
        {
          if (s < 1 || s != std::floor(s))
            throw InputError("parameter 'fluid/mesh/subdivisions': positive integers expected");
          m.subdivisions.push_back(static_cast<unsigned int>(s));
        }
      for (unsigned int d = 0; d < dim; ++d)
        if (!(m.upper[d] > m.lower[d]))
          throw InputError("parameters 'fluid/mesh/lower corner', 'upper corner': upper must "
                           "exceed lower in every direction");
      if (m.type == "tensor grid")
        for (unsigned int d = 0; d < dim; ++d)
          {
            const std::string   key = std::string("fluid/mesh/grid ") + "xyz"[d];
            std::vector<double> steps;
            for (const auto &segment : split(prm.get(std::string("grid ") + "xyz"[d]), ';'))
              {
                std::vector<double> v;
                for (const auto &number : split(segment, ':'))
                  v.push_back(parse_double(number, key));
                if (v.size() < 3 || v.size() > 4 || !(v[1] > v[0]) || v[2] < 1 ||
                    v[2] != std::floor(v[2]) || (v.size() == 4 && !(v[3] > 0)))
                  throw InputError("parameter '" + key + "': segment '" + segment +
                                   "' must read 'from : to : cells [: ratio]' with from < to, "
                                   "an integer number of cells >= 1 and a ratio > 0");
                if (!steps.empty() && std::abs(v[0] - m.upper[d]) > 1e-12 * std::abs(v[1]))
                  throw InputError("parameter '" + key + "': segment '" + segment +
                                   "' does not start where the previous one ends");
                if (steps.empty())
                  m.lower[d] = v[0];
                m.upper[d] = v[1];
                // geometric grading: sizes h q^k, k = 0..n-1, q = ratio^(1/(n-1))
                const unsigned int n   = static_cast<unsigned int>(v[2]);
                const double       q   = n > 1 && v.size() == 4 ? std::pow(v[3], 1. / (n - 1)) : 1.;
                double             sum = 0;
                for (unsigned int k = 0; k < n; ++k)
                  sum += std::pow(q, k);
                for (unsigned int k = 0; k < n; ++k)
                  steps.push_back((v[1] - v[0]) * std::pow(q, k) / sum);
              }
            if (steps.empty())
              throw InputError("parameter '" + key + "': a tensor grid needs its grid lines");
            m.steps.push_back(steps);
          }
      if (m.type == "tank")
        for (unsigned int d = 0; d < dim; ++d)
          if (!(m.lower[d] <= m.roi_lower[d] && m.roi_lower[d] < m.roi_upper[d] &&
                m.roi_upper[d] <= m.upper[d]))
            throw InputError("fluid/mesh: the tank's region of interest must lie inside "
                             "lower corner .. upper corner in every direction (it may touch the "
                             "walls: no stretching on that side)");
      if (m.type == "channel with obstacle")
        for (unsigned int d = 0; d < dim; ++d)
          {
            const double h = (m.upper[d] - m.lower[d]) / m.subdivisions[d];
            for (const double c : {m.obstacle_lower[d], m.obstacle_upper[d]})
              {
                const double k = (c - m.lower[d]) / h;
                if (c < m.lower[d] || c > m.upper[d] || std::abs(k - std::round(k)) > 1e-8)
                  throw InputError("fluid/mesh (channel with obstacle): obstacle coordinate " +
                                   std::to_string(c) + " in direction " + std::to_string(d) +
                                   " is not a grid line of the subdivisions (spacing " +
                                   std::to_string(h) + " from " + std::to_string(m.lower[d]) + ")");
              }
            if (!(m.obstacle_upper[d] > m.obstacle_lower[d]))
              throw InputError("fluid/mesh (channel with obstacle): 'obstacle upper' must exceed "
                               "'obstacle lower' in every direction");
          }
      m.stretching        = prm.get_double("stretching");
      m.radius            = prm.get_double("radius");
      m.length            = prm.get_double("length");
      m.axial_cells       = prm.get_integer("axial cells");
      m.sinus_start       = prm.get_double("sinus start");
      m.sinus_length      = prm.get_double("sinus length");
      m.sinus_bulge       = prm.get_double("sinus bulge");
      m.sinus_commissure  = prm.get_double("sinus commissure fraction");
      m.sinus_lobes       = prm.get_integer("sinus lobes");
      m.sinus_orientation = prm.get_double("sinus orientation");
      if (m.type == "pipe" && m.sinus_length > 0 &&
          (m.sinus_start < 0 || m.sinus_start + m.sinus_length > m.length))
        {
          std::ostringstream o;
          o << "fluid/mesh (pipe): the sinus [" << m.sinus_start << ", "
            << m.sinus_start + m.sinus_length << "] must lie inside the pipe [0, " << m.length
            << "]";
          throw InputError(o.str());
        }
      m.shell_region_width = prm.get_double("shell region width");
      m.n_shells           = prm.get_integer("number of shells");
      m.skewness           = prm.get_double("skewness");
      m.cylinder_x         = prm.get_double("cylinder position");
      if (m.type == "pipe" && dim != 3)
        throw InputError("fluid/mesh/type = pipe needs dimension = 3");
      if (m.type == "file")
        {
          if (m.file.empty())
            throw InputError("parameter 'fluid/mesh/file': type = file needs a file name");
          m.file = scene_file(m.file);
          if (!std::filesystem::exists(m.file))
            throw InputError("parameter 'fluid/mesh/file': " + m.file + ": no such file");
        }
      prm.leave_subsection();

      auto &t = f.time;
      prm.enter_subsection("time stepping");
      t.scheme              = prm.get("scheme");
      t.time_step           = prm.get_double("time step");
      t.end_time            = prm.get_double("end time");
      t.max_steps           = prm.get_integer("maximum steps");
      t.steady_tolerance    = prm.get_double("steady state tolerance");
      t.checkpoint_interval = prm.get_integer("checkpoint interval");
      t.restart_file        = prm.get("restart file");
      if (!t.restart_file.empty())
        {
          t.restart_file = scene_file(t.restart_file);
          if (!std::filesystem::exists(t.restart_file + ".state"))
            throw InputError("parameter 'fluid/time stepping/restart file': " + t.restart_file +
                             ".state: no such file (give the path of the file 'checkpoint' of "
                             "the run to continue)");
        }
      if (!(t.time_step > 0))
        throw InputError("parameter 'fluid/time stepping/time step': must be > 0");
      t.convection = prm.get("convection");
      t.cfl_limit  = prm.get_double("explicit convection CFL limit");
      if (t.convection == "explicit" && !(t.cfl_limit > 0))
        throw InputError(
          "parameter 'fluid/time stepping/explicit convection CFL limit': must be > 0");
      prm.leave_subsection();

      prm.enter_subsection("initial condition");
      f.initial_velocity = expression(prm, "velocity", "constants", "fluid/initial condition");
      f.initial_pressure = expression(prm, "pressure", "constants", "fluid/initial condition");
      prm.leave_subsection();
      prm.enter_subsection("exact solution");
      f.exact_velocity      = expression(prm, "velocity", "constants", "fluid/exact solution");
      f.exact_pressure      = expression(prm, "pressure", "constants", "fluid/exact solution");
      f.exact_builtin       = prm.get("built-in");
      f.womersley_radius    = prm.get_double("radius");
      f.womersley_amplitude = prm.get_double("amplitude");
      f.womersley_omega     = prm.get_double("angular frequency");
      if (f.exact_builtin != "none" && !(f.exact_velocity.empty() && f.exact_pressure.empty()))
        throw InputError("fluid/exact solution: give either 'built-in' or the expressions, not "
                         "both");
      prm.leave_subsection();
      if (f.initial_velocity.empty() && !f.exact_velocity.empty())
        f.initial_velocity = f.exact_velocity;
      if (f.initial_pressure.empty() && !f.exact_pressure.empty())
        f.initial_pressure = f.exact_pressure;
      prm.enter_subsection("body force");
      f.body_force = expression(prm, "function", "constants", "fluid/body force");
      prm.leave_subsection();
      if (f.exact_builtin == "womersley" && f.body_force.empty())
        {
          f.body_force.expression = "A*cos(omega*t)";
          for (unsigned int d = 1; d < dim; ++d)
            f.body_force.expression += "; 0";
          std::ostringstream constants;
          constants << std::setprecision(17) << "A = " << f.womersley_amplitude
                    << ", omega = " << f.womersley_omega;
          f.body_force.constants = constants.str();
          f.body_force.key       = "fluid/body force/function";
        }

      f.boundaries   = parse_boundary_parameters(prm, dim);
      f.vortex_rings = parse_vortex_ring_parameters(prm, dim);
      f.hemodynamics = parse_hemodynamics_parameters(prm, dim, f.boundaries);
      if (!f.boundaries.axis.empty() && !f.axisymmetric())
        throw InputError("parameter 'fluid/boundary conditions/axis': an axis boundary needs "
                         "'set geometry = axisymmetric' in subsection fluid");

      auto &s = f.solver;
      prm.enter_subsection("linear solvers");
      s.momentum_preconditioner  = prm.get("momentum preconditioner");
      s.momentum_tolerance       = prm.get_double("momentum tolerance");
      s.pressure_tolerance       = prm.get_double("pressure tolerance");
      s.pressure_preconditioner  = prm.get("pressure preconditioner");
      s.pressure_smoother_degree = prm.get_integer("pressure smoother degree");
      if (s.pressure_preconditioner == "multigrid" && f.axisymmetric())
        throw InputError("parameter 'fluid/linear solvers/pressure preconditioner = multigrid': "
                         "not available with 'geometry = axisymmetric' (the radial weight); use "
                         "amg");
      if (s.pressure_preconditioner == "multigrid" && f.velocity_degree != 2)
        throw InputError("parameter 'fluid/linear solvers/pressure preconditioner = multigrid': "
                         "implemented for linear pressure elements, i.e. velocity degree 2 (here " +
                         std::to_string(f.velocity_degree) + "); use amg");
      s.rhs_evaluation                  = prm.get("right-hand side evaluation");
      s.max_iterations                  = prm.get_integer("maximum iterations");
      s.preconditioner_rebuild_interval = prm.get_integer("preconditioner rebuild interval");
      prm.leave_subsection();

      auto &a = f.adaptation;
      prm.enter_subsection("mesh adaptation");
      a.enabled          = prm.get_bool("enable");
      a.indicator        = prm.get("indicator");
      a.interval         = prm.get_integer("interval");
      a.refine_fraction  = prm.get_double("refine fraction");
      a.coarsen_fraction = prm.get_double("coarsen fraction");
      a.min_level        = prm.get_integer("minimum level");
      a.max_level        = prm.get_integer("maximum level");
      if (a.enabled && a.min_level > a.max_level)
        throw InputError("fluid/mesh adaptation: minimum level exceeds maximum level");
      if (a.refine_fraction + a.coarsen_fraction > 1)
        throw InputError("fluid/mesh adaptation: refine + coarsen fractions exceed 1");
      prm.leave_subsection();

      f.monitors = parse_monitor_parameters(prm, dim);

      prm.enter_subsection("output");
      f.output.interval      = prm.get_integer("interval");
      f.output.time_interval = prm.get_double("time interval");
      f.output.subdivisions  = prm.get_integer("subdivisions");
      prm.leave_subsection();

      prm.enter_subsection("postprocessors");
      f.postprocessors.clear();
      for (const auto &name : split(prm.get("list"), ','))
        f.postprocessors.push_back(name);
      // names, 'automatic' alone, no repeats (the same rules as the shell postprocessor list)
      PostprocessorRegistry<2>::instance().check_names(f.postprocessors,
                                                       "fluid/postprocessors/list");
      prm.leave_subsection();

      prm.enter_subsection("checks");
      f.checks           = parse_monitor_checks(prm.get("values"), "fluid/checks/values");
      f.check_start_time = prm.get_double("start time");
      prm.leave_subsection();
      prm.leave_subsection();
      if (f.hemodynamics.activation_enabled())
        {
          const std::string why =
            " the activation fields are not yet transferred between meshes nor saved in "
            "checkpoints";
          if (f.adaptation.enabled)
            throw InputError("parameters 'fluid/hemodynamics/platelet activation/models' and "
                             "'fluid/mesh adaptation/enable = true' do not go together:" +
                             why);
          if (f.time.checkpoint_interval > 0 || !f.time.restart_file.empty())
            throw InputError("parameters 'fluid/hemodynamics/platelet activation/models' and "
                             "'fluid/time stepping/checkpoint interval' or 'restart file' do "
                             "not go together:" +
                             why);
        }
      return f;
    }
  } // namespace fluid
} // namespace valvefsi
