// Incompressible Navier-Stokes on a distributed deal.II mesh: Taylor-Hood Q(k+1)/Qk, incremental
// pressure correction in rotational form with BDF2 (Guermond, Minev & Shen 2006), Trilinos solvers.
#ifndef valvefsi_fluid_navier_stokes_h
#define valvefsi_fluid_navier_stokes_h

#include <valvefsi/fluid/fluid_parameters.h>
#include <valvefsi/fluid/forcing.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace valvefsi
{
  namespace fluid
  {
    /// Linear-solver work of one time step (for the log and the benchmarks).
    struct StepStatistics
    {
      unsigned int momentum_iterations = 0, pressure_iterations = 0, projection_iterations = 0;
      double       momentum_residual = 0, pressure_residual = 0; // final, absolute l2
      bool         amg_rebuilt      = false; // momentum preconditioner rebuilt this step
      bool         matrix_assembled = true;  // explicit convection: false when the matrix was kept
      double       convective_cfl   = -1;    // explicit convection: max dt |u*| degree / diameter
    };

    /// Integral quantities of the current state (monitors).
    template <int dim>
    struct FlowQuantities
    {
      dealii::Tensor<1, dim> force; // on the force boundaries, physical units (rho included)
      double                 kinetic_energy = 0; // 1/2 rho int |u|^2
      double                 enstrophy      = 0; // 1/2 int |curl u|^2
      double                 divergence_l2  = 0; // || div u ||_L2
      double                 max_velocity   = 0; // at quadrature points
      double max_cfl        = 0; // max over cells of dt |u| / h, h = cell diameter / degree
      double velocity_error = -1, pressure_error = -1; // L2 errors against the exact solution
      double exact_velocity_norm = -1;
      double max_velocity_error  = -1; // max over quadrature points of |u - u_exact|
    };

    template <int dim>
    class PointEvaluation;
    namespace internal
    {
      template <int dim>
      class MatrixFreeTerms;
      template <int dim>
      class PressureMultigrid;
      class LayoutCopy;
    } // namespace internal

    /// A field of the output on the fluid's mesh with a DoF handler of its own.
    template <int dim>
    struct DofField
    {
      const dealii::DoFHandler<dim>               *dof_handler;
      const dealii::TrilinosWrappers::MPI::Vector *vector; // ghosted
      std::string                                  name;
    };

    /**
     * The incompressible Navier-Stokes solver. A time step is opened for coupling in the style
     * of ExaDG's partitioned solvers:
     *
     *     prepare_step();                 // Dirichlet data and forcing time of t^{n+1}
     *     solve_step();  solve_step(); .. // momentum + projection; repeatable, commits nothing
     *     accept_step();                  // shifts the time levels, t^n <- t^{n+1}
     *
     * advance() is the three in a row. Forcing terms (immersed boundaries, extra volume forces)
     * are attached by add_forcing_term() and add to the momentum system of every solve_step().
     */
    template <int dim>
    class NavierStokes
    {
    public:
      /// The time levels and scalars that define the state between steps (for a coupling
      /// iteration that must roll a step back, or for comparisons); valid on the same mesh only.
      struct State
      {
        dealii::TrilinosWrappers::MPI::Vector u_n, u_nm1, u_nm2, p_n, phi_n, phi_nm1;
        double       time = 0, psi_factor_n = 0, psi_factor_nm1 = 0, relative_change = 0;
        unsigned int step = 0, steps_since_preconditioner = 0;
      };

      NavierStokes(const FluidParameters &parameters, MPI_Comm communicator);
      ~NavierStokes();

      /// Builds the mesh (checks boundary ids, files), the functions and the finite elements.
      void
      make_grid();
      /// Distributes DoFs, builds constraints and matrices; sets the initial state at t = 0.
      void
      setup_and_initialize();
      /// One time step t^n -> t^{n+1}: prepare_step(), solve_step(), accept_step().
      /// Throws SolverError on a failed solve or NaN.
      StepStatistics
      advance();

      /// Opens the step t^n -> t^{n+1}: the Dirichlet constraints and the body force at t^{n+1}.
      void
      prepare_step();
      /// Assembles the momentum system with the forcing terms, solves it and the projection into
      /// the trial level (velocity(), pressure() stay those of t^n). May be called again, e.g.
      /// with forcing terms that changed; from the same state and forcing it gives the same
      /// trial level bit for bit. Throws SolverError on a failed solve or a non-finite result.
      StepStatistics
      solve_step();
      /// Commits the trial level of the last solve_step(): shifts the time levels, t += dt.
      void
      accept_step();
      /// The trial velocity (end-of-step u~^{n+1}) and pressure of the last solve_step().
      const dealii::TrilinosWrappers::MPI::Vector &
      trial_velocity() const
      {
        return u_trial;
      }
      const dealii::TrilinosWrappers::MPI::Vector &
      trial_pressure() const
      {
        return p_trial;
      }

      /// Whether the momentum matrix has entries between different velocity components (a
      /// grad-div term, e.g. the immersed layer's); without them (the default) its sparsity
      /// holds the couplings of each component with itself only. Call before
      /// setup_and_initialize() or load_checkpoint().
      void
      set_velocity_component_coupling(const bool full)
      {
        full_velocity_coupling = full;
      }

      /// Attaches a forcing term (not owned; it must outlive the solver's use of it).
      void
      add_forcing_term(ForcingTerm<dim> &term);
      void
      clear_forcing_terms();

      /// Copies of the time levels (same mesh only) and their restoration.
      State
      save_state() const;
      void
      restore_state(const State &state);

      /// Writes a checkpoint: the distributed mesh (p4est) with all velocity and pressure time
      /// levels (files @p prefix, @p prefix_fixed.data, @p prefix.info) and the scalars of the
      /// state (@p prefix.state). Collective.
      void
      save_checkpoint(const std::string &prefix) const;
      /// Continues from a checkpoint of the same scene (same coarse mesh, boundary conditions
      /// and elements): call instead of make_grid() + setup_and_initialize(). The momentum
      /// preconditioner is rebuilt at the first step, so the continued run is bitwise that of the
      /// run without a stop when the checkpoint falls on a step that rebuilds it (jacobi always;
      /// ilu/amg every 'preconditioner rebuild interval' steps), and within the solver tolerances
      /// otherwise. Throws InputError for a missing or mismatched checkpoint.
      void
      load_checkpoint(const std::string &prefix);

      /// Adapts the mesh, transferring every time level: refinement and coarsening flags from
      /// the chosen indicator (if 'mesh adaptation/enabled'), then from @p mark (e.g. a band
      /// around an immersed surface), which may set or clear any flags of locally owned cells.
      /// Before setup_and_initialize() only @p mark's flags are executed (nothing to transfer).
      void
      adapt_mesh(
        const std::function<void(dealii::parallel::distributed::Triangulation<dim> &)> &mark = {});

      FlowQuantities<dim>
      compute_quantities() const;
      /// Values at points (NaN where a point is outside the mesh); pressure in physical units.
      /// The point search (Utilities::MPI::RemotePointEvaluation) is kept per point set and
      /// redone only after the mesh changed.
      std::vector<dealii::Vector<double>>
      point_values(const std::vector<dealii::Point<dim>> &points) const;
      /// The same through a caller-held search structure (set up by PointEvaluation::reinit).
      std::vector<dealii::Vector<double>>
      point_values(const PointEvaluation<dim> &points) const;
      /// The velocity gradient (grad u)_ij = du_i/dx_j at @p points (NaN outside the mesh), on
      /// every rank; the point search is cached like that of point_values(). Collective.
      std::vector<dealii::Tensor<2, dim>>
      velocity_gradients(const std::vector<dealii::Point<dim>> &points) const;
      /// Writes the fields (velocity, those computed by @p velocity_fields from the velocity,
      /// pressure, subdomain) as .pvtu with one .vtu per rank; returns the name of the .pvtu
      /// file (relative to @p directory).
      /// @p dof_fields are further fields on the same mesh (their own DoF handlers, ghosted
      /// vectors), e.g. the transported activation of 'platelet activation'.
      std::string
      write_output(const std::string                                         &directory,
                   const std::string                                         &base,
                   unsigned int                                               index,
                   const std::vector<const dealii::DataPostprocessor<dim> *> &velocity_fields = {},
                   const std::vector<DofField<dim>> &dof_fields = {}) const;

      // read-only access for postprocessors and coupling objects
      const dealii::DoFHandler<dim> &
      velocity_dof_handler() const
      {
        return dof_u;
      }
      const dealii::DoFHandler<dim> &
      pressure_dof_handler() const
      {
        return dof_p;
      }
      const dealii::Mapping<dim> &
      get_mapping() const
      {
        return mapping;
      }
      const dealii::parallel::distributed::Triangulation<dim> &
      get_triangulation() const
      {
        return triangulation;
      }
      /// Vertex-to-cell maps, bounding boxes and trees of the mesh; updated on mesh changes.
      const dealii::GridTools::Cache<dim> &
      grid_cache() const
      {
        return *cache;
      }
      /// u~^n (ghosted; the stored end-of-step velocity) and p^n (kinematic, ghosted).
      const dealii::TrilinosWrappers::MPI::Vector &
      velocity() const
      {
        return u_n;
      }
      const dealii::TrilinosWrappers::MPI::Vector &
      pressure() const
      {
        return p_n;
      }
      const dealii::AffineConstraints<double> &
      velocity_constraints() const
      {
        return constraints_u;
      }
      /**
       * The prescribed kinematic pressure P/rho at @p x and time @p t on boundary @p id (a
       * 'fluid/boundary conditions/pressure i' boundary; std::logic_error for any other id).
       */
      double
      boundary_pressure(dealii::types::boundary_id id, const dealii::Point<dim> &x, double t) const;
      /// True if @p id is an open boundary with a prescribed pressure.
      bool
      is_pressure_boundary(dealii::types::boundary_id id) const;
      /// True if the backflow stabilization acts on @p id (traction-free boundaries, and
      /// pressure boundaries unless switched off there).
      bool
      has_backflow_stabilization(dealii::types::boundary_id id) const;
      const FluidParameters &
      get_parameters() const
      {
        return parameters;
      }
      /// Axisymmetric geometry (dim = 2; x axial, y = r): the weak forms carry 2 pi r.
      bool
      axisymmetric() const
      {
        return dim == 2 && parameters.axisymmetric();
      }
      /**
       * The measure of the physical body per unit of the mesh's: 2 pi r (r = x[1]) in the
       * axisymmetric geometry, 1 otherwise. Every volume and surface integral of the flow
       * (weak forms, forces, fluxes, energies, norms) multiplies JxW by it.
       */
      double
      volume_weight(const dealii::Point<dim> &x) const
      {
        return axisymmetric() ? 2. * M_PI * std::max(x[1], 0.) : 1.;
      }
      MPI_Comm
      get_communicator() const
      {
        return communicator;
      }

      double
      time() const
      {
        return current_time;
      }
      unsigned int
      step_number() const
      {
        return step;
      }
      double
      time_step() const
      {
        return parameters.time.time_step;
      }
      /// max|u^{n+1}-u^n|_inf / (dt max|u^{n+1}|_inf) of the last step
      double
      relative_change() const
      {
        return last_relative_change;
      }
      dealii::types::global_dof_index
      n_velocity_dofs() const
      {
        return dof_u.n_dofs();
      }
      dealii::types::global_dof_index
      n_pressure_dofs() const
      {
        return dof_p.n_dofs();
      }
      dealii::types::global_cell_index
      n_cells() const
      {
        return triangulation.n_global_active_cells();
      }
      std::string
      mesh_description() const;
      /// Wall time per phase (setup, assembly, solves, output, ...).
      dealii::TimerOutput &
      timer() const
      {
        return timer_output;
      }

      /// Largest Smagorinsky eddy viscosity nu_t (m^2/s) of the last momentum assembly and
      /// over the run (0 without a turbulence model).
      double
      eddy_viscosity() const
      {
        return last_eddy_viscosity;
      }
      double
      max_eddy_viscosity() const
      {
        return largest_eddy_viscosity;
      }

      /// Wall time [s] of one product with the momentum matrix (measured once per mesh on the
      /// first assembled matrix; -1 before): the unit in which the cost of a step is counted.
      double
      velocity_operator_time() const
      {
        return operator_apply_seconds;
      }
      /// Explicit convection: assemblies of the constant momentum operator so far (once per
      /// mesh and BDF coefficient).
      unsigned int
      n_operator_assemblies() const
      {
        return operator_assemblies;
      }

    private:
      double last_eddy_viscosity = 0., largest_eddy_viscosity = 0.;
      double operator_apply_seconds = -1;
      bool   full_velocity_coupling = false;
      /// Times one product with @p matrix (average of a few) into operator_apply_seconds.
      void
      time_operator_application(const dealii::TrilinosWrappers::SparseMatrix &matrix);

      // explicit convection (IMEX): the constant momentum operator a0/dt M + nu K (in
      // momentum_matrix itself when no forcing term is attached), its BDF
      // coefficient and time step, the right-hand side of the open step (the same for all
      // solves of a step: it depends on u^n, u^{n-1} only) and whether momentum_matrix holds
      // operator + forcing terms of the last solve
      dealii::TrilinosWrappers::SparseMatrix momentum_operator;
      double                                 operator_a0 = 0, operator_dt = 0;
      bool                                   operator_valid = false, system_matrix_valid = false;
      bool operator_separate = false; // operator in momentum_operator (forcing terms attached)
      unsigned int                          operator_assemblies = 0;
      dealii::TrilinosWrappers::MPI::Vector explicit_rhs;
      bool                                  explicit_rhs_valid = false;
      double                                explicit_rhs_cfl   = 0;
      // local operator matrices of the cells with inhomogeneous Dirichlet values (they lift
      // those values into the explicit right-hand side), by active cell index; valid as long
      // as the constant operator
      std::unordered_map<unsigned int, dealii::FullMatrix<double>> lifting_matrices;
      // matrix-free right-hand sides (made on first use, dropped when the mesh changes)
      std::unique_ptr<internal::MatrixFreeTerms<dim>> matrix_free_terms;
      /// The matrix-free evaluator for this step's right-hand sides, or nullptr where the
      /// FEValues loops are used ('right-hand side evaluation = fe-values', axisymmetric).
      internal::MatrixFreeTerms<dim> *
      matrix_free_evaluator();
      void
      assemble_constant_momentum_operator(double a0, double dt);
      /// The explicit right-hand side; returns the largest CFL number dt |u*| degree / diameter
      /// and diffusion number dt nu_t (degree / diameter)^2 of the cells.
      std::pair<double, double>
      assemble_explicit_momentum_rhs(dealii::TrilinosWrappers::MPI::Vector &rhs);
      /// Explicit convection: the momentum system from the constant operator, the cached
      /// right-hand side and the forcing terms; solved by CG.
      void
      solve_explicit_momentum(StepStatistics &stats);
      /// Preconditioner (rebuilt if @p rebuild) and Krylov solve of @p matrix u = @p rhs into
      /// u_trial (GMRES or, for a symmetric matrix, CG).
      void
      solve_momentum_system(const dealii::TrilinosWrappers::SparseMatrix &matrix,
                            dealii::TrilinosWrappers::MPI::Vector        &rhs,
                            bool                                          rebuild,
                            bool                                          symmetric,
                            StepStatistics                               &stats);
      /// The coarse mesh with manifolds, checked boundary ids and periodicity (no refinement).
      void
      make_coarse_grid();
      void
      check_axisymmetric_mesh() const;
      /// The cached search of a point set (made on first use, dropped when the mesh changes).
      const PointEvaluation<dim> &
      search_for(const std::vector<dealii::Point<dim>> &points) const;
      void
      setup_dofs();
      /// Refinement and coarsening flags of the adaptation indicator (within the level limits).
      void
      mark_by_indicator();
      /// Sets u^n, u^{n-1}, u^{n-2} and p^n, phi^n, phi^{n-1} from distributed vectors that
      /// @p fill writes (mesh transfer, checkpoint).
      void
      set_time_levels(
        const std::function<void(std::vector<dealii::TrilinosWrappers::MPI::Vector *> &,
                                 std::vector<dealii::TrilinosWrappers::MPI::Vector *> &)> &fill);
      void
      make_velocity_constraints(double t, dealii::AffineConstraints<double> &c) const;
      void
      assemble_pressure_matrices();
      /// CG for the pressure-increment Laplacian (phi_laplace) with AMG or the geometric
      /// multigrid ('pressure preconditioner'); @p rhs is made consistent when the problem is
      /// singular (multigrid without open boundaries).
      void
      solve_pressure_laplacian(dealii::TrilinosWrappers::MPI::Vector &x,
                               dealii::TrilinosWrappers::MPI::Vector &rhs,
                               dealii::SolverControl                 &control);
      void
      assemble_and_solve_momentum(StepStatistics &stats);
      void
      project_and_update_pressure(StepStatistics &stats);
      void
      check_finite(const dealii::TrilinosWrappers::MPI::Vector &u,
                   const dealii::TrilinosWrappers::MPI::Vector &p,
                   unsigned int                                 at_step,
                   double                                       at_time) const;
      /// The cell of @p other (velocity or pressure DoFs) on the same mesh cell as @p cell.
      typename dealii::DoFHandler<dim>::active_cell_iterator
      same_cell(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                const dealii::DoFHandler<dim>                                &other) const;

      const FluidParameters &parameters;
      MPI_Comm               communicator;

      dealii::parallel::distributed::Triangulation<dim> triangulation;
      dealii::MappingQCache<dim> mapping; // support points of MappingQ(degree), cached per cell
      dealii::FESystem<dim>      fe_u;
      dealii::FE_Q<dim>          fe_p;
      dealii::DoFHandler<dim>    dof_u, dof_p;

      dealii::IndexSet                  owned_u, relevant_u, owned_p, relevant_p;
      dealii::AffineConstraints<double> constraints_u;   // hanging, periodic, Dirichlet at t^{n+1}
      dealii::AffineConstraints<double> constraints_phi; // hanging, periodic, phi = 0 on outflow
      dealii::AffineConstraints<double> constraints_p;   // hanging, periodic

      dealii::TrilinosWrappers::SparseMatrix momentum_matrix, phi_laplace, p_mass;
      std::unique_ptr<dealii::TrilinosWrappers::PreconditionBase> momentum_preconditioner;
      dealii::TrilinosWrappers::PreconditionAMG                   phi_amg;
      std::unique_ptr<internal::PressureMultigrid<dim>>           pressure_multigrid;
      // owned <-> ghosted copies of velocity vectors with a cached importer (made per mesh)
      std::unique_ptr<internal::LayoutCopy>        velocity_layout;
      dealii::TrilinosWrappers::PreconditionJacobi mass_jacobi;
      unsigned int                                 steps_since_amg = 0;

      // time levels (ghosted): u~^n, u~^{n-1}, u~^{n-2} (force monitor), p^n, phi^n, phi^{n-1};
      // psi = c phi is the
      // velocity correction u^n = u~^n - grad psi^n with c = dt (BDF1) or 2dt/3 (BDF2)
      dealii::TrilinosWrappers::MPI::Vector u_n, u_nm1, u_nm2, p_n, phi_n, phi_nm1;
      double                                psi_factor_n = 0, psi_factor_nm1 = 0;
      // force test functions: 1 in component d at the DoFs of the force boundaries
      std::vector<dealii::TrilinosWrappers::MPI::Vector> force_indicator;

      std::unique_ptr<dealii::Function<dim>> body_force, exact_velocity, exact_pressure;
      std::vector<std::unique_ptr<dealii::Function<dim>>> boundary_velocity;
      // P(x, t) [Pa] per 'pressure i' subsection (set_time is called on them: mutable)
      mutable std::vector<std::unique_ptr<dealii::Function<dim>>> boundary_pressure_functions;
      // the prescribed values of a pressure increment on the pressure boundaries (owned vector,
      // zero elsewhere), its Laplacian subtracted from @p rhs (compressed here)
      dealii::TrilinosWrappers::MPI::Vector
      pressure_boundary_lifting(double                                 t,
                                const double                          *t_previous,
                                dealii::TrilinosWrappers::MPI::Vector &rhs) const;
      // "1,4" (sorted ids of the pressure boundaries) or "none": kept in the checkpoint
      std::string
      pressure_boundary_ids() const;
      // p^n += harmonic correction so that it takes the prescribed boundary pressures
      void
      match_boundary_pressure();

      // the open step (prepare_step .. accept_step): trial level of t^{n+1}
      StepContext                                    step_context;
      bool                                           step_prepared = false, step_solved = false;
      dealii::TrilinosWrappers::MPI::Vector          u_trial, p_trial, phi_trial;
      double                                         trial_relative_change = 0;
      std::vector<ForcingTerm<dim> *>                forcing_terms;
      std::unique_ptr<dealii::GridTools::Cache<dim>> cache;
      // point searches of point_values(points), per point set; cleared when the mesh changes
      mutable std::vector<std::unique_ptr<PointEvaluation<dim>>> point_searches;

      double                      current_time          = 0;
      unsigned int                step                  = 0;
      bool                        pure_neumann_pressure = false;
      double                      last_relative_change  = 0;
      std::string                 grid_description;
      dealii::ConditionalOStream  pcout;
      mutable dealii::TimerOutput timer_output;
    };
  } // namespace fluid
} // namespace valvefsi

#endif
