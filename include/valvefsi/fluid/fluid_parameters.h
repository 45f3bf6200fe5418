// Parameters of the incompressible Navier-Stokes solver (subsection `fluid`).
#ifndef valvefsi_fluid_fluid_parameters_h
#define valvefsi_fluid_fluid_parameters_h

#include <valvefsi/core/checks.h>

#include <valvefsi/fluid/hemodynamics_parameters.h>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace valvefsi
{
  namespace fluid
  {
    /// A vector- or scalar-valued muParser expression in x, y, (z), t with named constants.
    struct Expression
    {
      std::string expression; // components separated by ';'
      std::string constants;  // "a=1, b=2"
      std::string key;        // parameter path, for messages
      bool
      empty() const
      {
        return expression.empty();
      }
    };

    struct MeshParameters
    {
      std::string               type = "hyper rectangle";
      std::string               file; // gmsh / ucd / vtk file name (type = file)
      unsigned int              initial_refinement = 0;
      std::vector<double>       lower, upper;    // hyper rectangle, cavity
      std::vector<unsigned int> subdivisions;    // hyper rectangle, tank
      bool                      colorize = true; // hyper rectangle: ids 0..2dim-1
      // tank (thesis 4.2): uniform region of interest [roi_lower, roi_upper] stretched by tanh to
      // [lower, upper]
      std::vector<double> roi_lower, roi_upper;
      // tensor grid: the cell sizes per direction (from 'grid x/y/z'); lower/upper set from them
      std::vector<std::vector<double>> steps;
      // channel with obstacle, tank, tensor grid: the box of removed cells (faces on grid lines)
      std::vector<double> obstacle_lower, obstacle_upper;
      double              stretching = 2.0; // tanh stretching strength
      // pipe (3D): radius, length along x, cells along the axis
      double       radius = 1, length = 1;
      unsigned int axial_cells = 4;
      // pipe: a sinus (aortic root) over [sinus start, sinus start + sinus length] in x, the
      // wall at radius R (1 + bulge sin^2(pi xi) g(theta)), g = kappa + (1 - kappa)
      // cos^2(lobes (theta - theta0) / 2), theta from +y towards +z (sinus length 0: none)
      double       sinus_start = 0, sinus_length = 0, sinus_bulge = 0.3, sinus_commissure = 0.3;
      double       sinus_orientation = 0; // theta0 [deg]: the centre of the first lobe
      unsigned int sinus_lobes       = 3;
      // channel with cylinder
      double       shell_region_width = 0.03;
      unsigned int n_shells           = 2;
      double       skewness           = 2.0;
      double       cylinder_x         = 0.2; // centre; 0.5 with length 2.5 for DFG 3D
      // boundary faces whose centre lies in [lower, upper] (closed) get a new id, applied in
      // order after the mesh is made (any type): openings, split walls
      struct BoundaryBox
      {
        unsigned int        id;
        std::vector<double> lower, upper;
      };
      std::vector<BoundaryBox> boundary_boxes;
    };

    /// A function of (x, t) on boundary ids, optionally scaled by a CSV waveform of t.
    struct BoundaryFunction
    {
      std::vector<unsigned int> ids;
      Expression                function;      // u(x, t) (dim components) or p(x, t) (one)
      std::string               waveform_file; // CSV: time, factor (optional)
      unsigned int              waveform_column   = 1;
      bool                      waveform_periodic = true;
      bool backflow_stabilization = true; // pressure boundaries: beta |min(u.n, 0)| u there
    };
    using VelocityBoundary = BoundaryFunction;

    struct BoundaryParameters
    {
      std::vector<unsigned int> no_slip, slip, traction_free;
      // axisymmetric geometry: the symmetry axis r = 0 (u_r = 0, u_z free)
      std::vector<unsigned int> axis;
      double backflow_beta = 1; // beta |min(u.n,0)| u on traction-free and pressure faces
      // periodic pairs: (id of the lower face, id of the upper face, direction 0..dim-1)
      std::vector<std::array<unsigned int, 3>> periodic;
      std::vector<VelocityBoundary>            velocity;
      // open boundaries with a prescribed pressure p(x, t) [Pa]: traction (nu grad u - p/rho I) n
      // = -P/rho n in the momentum step, pressure increment set so that p = P there
      std::vector<BoundaryFunction> pressure;
    };

    struct TimeParameters
    {
      std::string  scheme              = "bdf2"; // bdf2 | bdf1
      double       time_step           = 1e-2;
      double       end_time            = 1;
      unsigned int max_steps           = 1000000000;
      double       steady_tolerance    = 0; // stop when max|u^{n+1}-u^n|/(dt max|u|) falls below
      unsigned int checkpoint_interval = 0; // steps; 0: no checkpoints
      std::string  restart_file;            // checkpoint prefix to continue from ("": none)
      // implicit: the extrapolated velocity convects the unknown one (Oseen matrix every step);
      // explicit: the convection of the extrapolated velocity goes to the right-hand side
      // (IMEX), the momentum operator a0/dt M + nu K stays constant
      std::string convection = "implicit";
      double      cfl_limit  = 0.5; // explicit convection: a step above it stops the run
    };

    struct SolverParameters
    {
      std::string momentum_preconditioner = "ilu"; // ilu | amg | jacobi
      double      momentum_tolerance      = 1e-10;
      double      pressure_tolerance      = 1e-10;
      // pressure Poisson: amg (ML on the assembled matrix) | multigrid (geometric, matrix-free
      // level operators, Chebyshev smoothing of this degree)
      std::string  pressure_preconditioner         = "amg";
      unsigned int pressure_smoother_degree        = 5;
      unsigned int max_iterations                  = 2000;
      unsigned int preconditioner_rebuild_interval = 10;
      // matrix-free: sum factorization for the explicit momentum and the projection
      // right-hand sides (Cartesian geometries); fe-values: FEValues cell loops for all
      std::string rhs_evaluation = "matrix-free";
    };

    struct AdaptationParameters
    {
      bool         enabled         = false;
      std::string  indicator       = "kelly"; // kelly | vorticity
      unsigned int interval        = 10;
      double       refine_fraction = 0.3, coarsen_fraction = 0.1;
      unsigned int min_level = 0, max_level = 4;
    };

    struct MonitorParameters
    {
      std::vector<unsigned int>        force_boundaries;
      std::vector<unsigned int>        flux_boundaries;
      double                           reference_velocity = 1;
      double                           reference_length   = 1; // length (2D) or area (3D)
      std::vector<std::vector<double>> pressure_points;        // p(a) - p(b): exactly two points
      std::vector<std::vector<double>> velocity_points;
      unsigned int                     interval      = 1;
      bool                             energy_budget = false; // postprocessor "energy budget"
      struct Line
      {
        std::string         name;
        std::vector<double> a, b;
        unsigned int        n_points = 101;
      };
      std::vector<Line> lines; // sampled into profile_<name>.csv at every field output
      using Region = fluid::Region;
      std::vector<Region> vorticity_regions; // postprocessor "vorticity regions"
      struct ProfileReference
      {
        std::string line, component; // ux, uy, uz or p
        std::string file, coordinate_column, value_column;
      };
      std::vector<ProfileReference> references; // column dev_<line>_<component>: max |u - ref|
    };

    struct OutputParameters
    {
      unsigned int interval      = 0; // steps; 0: initial and final state only
      double       time_interval = 0;
      unsigned int subdivisions  = 0; // patches per cell, 0: velocity degree
    };

    using Check = MonitorCheck;

    /// `subsection turbulence`: a subgrid-scale eddy viscosity.
    struct TurbulenceParameters
    {
      std::string model                = "none"; // none | smagorinsky
      double      smagorinsky_constant = 0.1;
    };

    /**
     * `subsection vortex rings`: cores of vortex rings on a meridional plane (postprocessor
     * 'vortex rings'). The plane is spanned by the axis direction e_a and the radial direction
     * e_r through the origin (the nozzle exit's centre); s is the axial, r the radial
     * coordinate on it. In the axisymmetric geometry e_a = x, e_r = y.
     */
    struct VortexRingParameters
    {
      bool                enabled = false;
      std::vector<double> origin, axis, radial;            // dim coordinates each
      double              s_min = 0, s_max = 1, r_max = 1; // the sampled window
      double              spacing           = 0.01;
      double              peak_fraction     = 0.1; // of the window's max |omega|
      double              minimum_vorticity = 0;   // absolute floor of a core's peak
      unsigned int        minimum_samples   = 9;   // of a core's region (|omega| >= peak/e)
      double              match_radius      = 0;   // 0: 10 spacings
      double              pinch_fraction    = 0.3678794412; // of the core's peak (1/e)
      std::string         signs             = "both";       // both | positive | negative
      bool                record_planes     = false; // append every sample to vortex_planes.bin
      bool                follow_formation  = false; // the forming ring attached to the nozzle
      unsigned int        gap_rows          = 0;     // rows a ring may be missing before it is lost
    };

    struct FluidParameters
    {
      unsigned int dimension       = 2;
      double       viscosity       = 1e-3; // kinematic
      double       density         = 1;
      unsigned int velocity_degree = 2;
      unsigned int mapping_degree  = 0; // 0: velocity degree
      double       grad_div = 0; // gamma [m^2/s] of gamma (div u, div v) in the momentum step
      // cartesian | axisymmetric (dim = 2: x the axial coordinate z, y the radius r >= 0; the
      // swirl-free equations in the r-weighted weak form; integrals are over the 3D body of
      // revolution, 2 pi r dr dz)
      std::string geometry = "cartesian";
      bool
      axisymmetric() const
      {
        return geometry == "axisymmetric";
      }
      MeshParameters       mesh;
      BoundaryParameters   boundaries;
      TimeParameters       time;
      SolverParameters     solver;
      AdaptationParameters adaptation;
      MonitorParameters    monitors;
      OutputParameters     output;
      TurbulenceParameters turbulence;
      Expression           initial_velocity, initial_pressure;
      Expression           exact_velocity, exact_pressure;
      // built-in exact solutions: "womersley" (pulsatile flow driven by -dp/dx = A cos(omega t):
      // pipe of radius R along x in 3D, channel |y| < R in 2D)
      std::string              exact_builtin    = "none";
      double                   womersley_radius = 1, womersley_amplitude = 1, womersley_omega = 1;
      Expression               body_force;
      VortexRingParameters     vortex_rings;
      HemodynamicsParameters   hemodynamics;
      std::vector<std::string> postprocessors = {"automatic"}; // names, or "automatic"
      std::vector<Check>       checks;
      double                   check_start_time = 0; // max/min/strouhal use rows with t >= this
    };

    void
    declare_fluid_parameters(dealii::ParameterHandler &prm);

    /// Reads and checks subsection `fluid`; @p dimension comes from the top level. Expressions
    /// are checked by the solver when it builds them (FunctionParser needs the dimension).
    FluidParameters
    parse_fluid_parameters(dealii::ParameterHandler &prm, unsigned int dimension);
  } // namespace fluid
} // namespace valvefsi

#endif
