// Incremental pressure correction in rotational form (Guermond, Minev & Shen, CMAME 195, 2006):
//   velocity:   (3u - 4u^n + u^{n-1})/(2dt) + (u*.grad)u + 1/2 (div u*) u - nu lap u + grad p# = f
//   projection: lap phi = 3/(2dt) div u,   d phi/dn = 0 on Dirichlet boundaries, phi = 0 at outflow
//   pressure:   p^{n+1} = p^n + phi - nu div u
// with u* = 2u^n - u^{n-1}. The stored velocity is the end-of-step u~ (not solenoidal); the
// solenoidal one is u~ - grad psi with psi = (2dt/3) phi, so that the BDF2 derivative of the
// solenoidal velocity gives the pressure predictor p# = p^n + (4 psi^n - psi^{n-1})/(2dt).
// The first step is BDF1 (p# = p^n + psi^n/dt, lap phi = div u/dt).
#include <valvefsi/core/exceptions.h>
#include <valvefsi/fluid/functions.h>
#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/solution_transfer.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_solver.h>

#include <deal.II/numerics/error_estimator.h>
#include <deal.II/numerics/vector_tools.h>

#include <dlfcn.h>
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    namespace
    {
      // Epetra's OpenMP loops and OpenBLAS' pthreads (dense kernels inside ML/Ifpack) only
      // compete with the MPI ranks and with each other in this solver; their spinning made a
      // 3.9 s run take 13.9 s when the other core was busy. One thread per rank unless
      // OMP_NUM_THREADS or OPENBLAS_NUM_THREADS say otherwise.
      void
      one_thread_per_rank()
      {
        if (std::getenv("OMP_NUM_THREADS") != nullptr)
          return;
        omp_set_num_threads(1);
        if (std::getenv("OPENBLAS_NUM_THREADS") == nullptr)
          if (auto *f = reinterpret_cast<void (*)(int)>(
                dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
            f(1);
      }
    } // namespace

    template <int dim>
    NavierStokes<dim>::NavierStokes(const FluidParameters &parameters, MPI_Comm communicator)
      : parameters(parameters)
      , communicator(communicator)
      , triangulation(communicator,
                      typename Triangulation<dim>::MeshSmoothing(
                        Triangulation<dim>::smoothing_on_refinement |
                        Triangulation<dim>::smoothing_on_coarsening))
      , mapping(parameters.mapping_degree)
      , fe_u(FE_Q<dim>(parameters.velocity_degree), dim)
      , fe_p(parameters.velocity_degree - 1)
      , pcout(std::cout, Utilities::MPI::this_mpi_process(communicator) == 0)
      , timer_output(pcout, TimerOutput::never, TimerOutput::wall_times)
    {
      one_thread_per_rank();
      body_force     = make_function<dim>(parameters.body_force, dim);
      exact_velocity = parameters.exact_velocity.empty() ?
                         nullptr :
                         make_function<dim>(parameters.exact_velocity, dim);
      exact_pressure = parameters.exact_pressure.empty() ?
                         nullptr :
                         make_function<dim>(parameters.exact_pressure, 1);
      if (parameters.exact_builtin == "womersley")
        {
          exact_velocity = make_womersley_solution<dim>(parameters.womersley_radius,
                                                        parameters.womersley_amplitude,
                                                        parameters.womersley_omega,
                                                        parameters.viscosity);
          exact_pressure = std::make_unique<Functions::ZeroFunction<dim>>(1);
        }
      for (const auto &b : parameters.boundaries.velocity)
        boundary_velocity.push_back(make_boundary_velocity<dim>(b));
      // the initial condition is checked here too
      make_function<dim>(parameters.initial_velocity, dim);
      make_function<dim>(parameters.initial_pressure, 1);
    }

    template <int dim>
    typename DoFHandler<dim>::active_cell_iterator
    NavierStokes<dim>::same_cell(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                 const DoFHandler<dim>                                &other) const
    {
      return typename DoFHandler<dim>::active_cell_iterator(&triangulation,
                                                            cell->level(),
                                                            cell->index(),
                                                            &other);
    }

    template <int dim>
    NavierStokes<dim>::~NavierStokes()
    {
      // matrices and preconditioners refer to the DoF handlers: release them first
      momentum_preconditioner.reset();
      dof_u.clear();
      dof_p.clear();
    }

    template <int dim>
    void
    NavierStokes<dim>::make_grid()
    {
      grid_description = make_fluid_grid<dim>(parameters.mesh, triangulation);

      // every boundary id of the mesh needs a condition, every condition a boundary
      const auto        &b = parameters.boundaries;
      std::set<unsigned> given;
      for (auto id : b.no_slip)
        given.insert(id);
      for (auto id : b.slip)
        given.insert(id);
      for (auto id : b.traction_free)
        given.insert(id);
      for (const auto &p : b.periodic)
        {
          given.insert(p[0]);
          given.insert(p[1]);
        }
      for (const auto &v : b.velocity)
        for (auto id : v.ids)
          given.insert(id);
      const auto mesh_ids = triangulation.get_boundary_ids();
      for (const auto id : mesh_ids)
        if (given.count(id) == 0)
          throw InputError("fluid/boundary conditions: the mesh (" + grid_description +
                           ") has boundary id " + std::to_string(id) +
                           " but no condition is given for it");
      for (const auto id : given)
        if (std::find(mesh_ids.begin(), mesh_ids.end(), id) == mesh_ids.end())
          throw InputError("fluid/boundary conditions: boundary id " + std::to_string(id) +
                           " does not exist on the mesh (" + grid_description + ")");
      for (const auto id : parameters.monitors.force_boundaries)
        if (std::find(mesh_ids.begin(), mesh_ids.end(), id) == mesh_ids.end())
          throw InputError("fluid/monitors/force boundaries: boundary id " + std::to_string(id) +
                           " does not exist on the mesh");

      if (!b.periodic.empty())
        {
          std::vector<GridTools::PeriodicFacePair<
            typename parallel::distributed::Triangulation<dim>::cell_iterator>>
            pairs;
          for (const auto &p : b.periodic)
            {
              const auto before = pairs.size();
              GridTools::collect_periodic_faces(triangulation, p[0], p[1], p[2], pairs);
              if (pairs.size() == before)
                throw InputError("fluid/boundary conditions/periodic: no matching faces for "
                                 "boundary ids " +
                                 std::to_string(p[0]) + " and " + std::to_string(p[1]));
            }
          triangulation.add_periodicity(pairs);
        }
      if (parameters.mesh.initial_refinement > 0)
        triangulation.refine_global(parameters.mesh.initial_refinement);
    }

    template <int dim>
    std::string
    NavierStokes<dim>::mesh_description() const
    {
      return grid_description;
    }

    template <int dim>
    void
    NavierStokes<dim>::make_velocity_constraints(const double t, AffineConstraints<double> &c) const
    {
      c.clear();
      c.reinit(relevant_u);
      DoFTools::make_hanging_node_constraints(dof_u, c);
      const auto &b = parameters.boundaries;
      for (const auto &p : b.periodic)
        {
          std::vector<GridTools::PeriodicFacePair<typename DoFHandler<dim>::cell_iterator>> pairs;
          GridTools::collect_periodic_faces(dof_u, p[0], p[1], p[2], pairs);
          DoFTools::make_periodicity_constraints<dim, dim>(pairs, c);
        }
      const Functions::ZeroFunction<dim> zero(dim);
      for (const auto id : b.no_slip)
        VectorTools::interpolate_boundary_values(mapping, dof_u, id, zero, c);
      for (unsigned int i = 0; i < b.velocity.size(); ++i)
        {
          boundary_velocity[i]->set_time(t);
          for (const auto id : b.velocity[i].ids)
            VectorTools::interpolate_boundary_values(mapping, dof_u, id, *boundary_velocity[i], c);
        }
      if (!b.slip.empty())
        {
          const std::set<types::boundary_id> slip(b.slip.begin(), b.slip.end());
          VectorTools::compute_no_normal_flux_constraints(dof_u, 0, slip, c, mapping);
          // the normals at DoFs on partition boundaries are averaged over the cells each rank
          // sees; make the constraints agree between ranks
          c.make_consistent_in_parallel(owned_u, relevant_u, communicator);
        }
      c.close();
    }

    template <int dim>
    void
    NavierStokes<dim>::setup_dofs()
    {
      TimerOutput::Scope scope(timer_output, "setup");
      mapping.initialize(MappingQ<dim>(parameters.mapping_degree), triangulation);
      dof_u.reinit(triangulation);
      dof_u.distribute_dofs(fe_u);
      dof_p.reinit(triangulation);
      dof_p.distribute_dofs(fe_p);
      owned_u = dof_u.locally_owned_dofs();
      owned_p = dof_p.locally_owned_dofs();
      DoFTools::extract_locally_relevant_dofs(dof_u, relevant_u);
      DoFTools::extract_locally_relevant_dofs(dof_p, relevant_p);

      make_velocity_constraints(current_time, constraints_u);

      const auto &b = parameters.boundaries;
      constraints_p.clear();
      constraints_p.reinit(relevant_p);
      DoFTools::make_hanging_node_constraints(dof_p, constraints_p);
      for (const auto &p : b.periodic)
        {
          std::vector<GridTools::PeriodicFacePair<typename DoFHandler<dim>::cell_iterator>> pairs;
          GridTools::collect_periodic_faces(dof_p, p[0], p[1], p[2], pairs);
          DoFTools::make_periodicity_constraints<dim, dim>(pairs, constraints_p);
        }
      constraints_phi.clear();
      constraints_phi.reinit(relevant_p);
      constraints_phi.merge(constraints_p);
      const Functions::ZeroFunction<dim> zero(1);
      for (const auto id : b.traction_free)
        VectorTools::interpolate_boundary_values(mapping, dof_p, id, zero, constraints_phi);
      pure_neumann_pressure = b.traction_free.empty();
      if (pure_neumann_pressure)
        {
          // the pressure increment is defined up to a constant: pin the first unconstrained DoF
          // the pressure increment is defined up to a constant: pin the lowest unconstrained DoF
          // of all ranks
          types::global_dof_index pin = numbers::invalid_dof_index;
          for (const auto i : owned_p)
            if (!constraints_phi.is_constrained(i))
              {
                pin = i;
                break;
              }
          pin = Utilities::MPI::min(pin, communicator);
          AssertThrow(pin != numbers::invalid_dof_index,
                      ExcMessage("no unconstrained pressure DoF to fix the pressure constant"));
          if (relevant_p.is_element(pin))
            constraints_phi.add_line(pin);
        }
      constraints_p.close();
      constraints_phi.close();

      const auto make_matrix = [&](const DoFHandler<dim>           &dof,
                                   const AffineConstraints<double> &c,
                                   const IndexSet                  &owned,
                                   const IndexSet                  &relevant,
                                   TrilinosWrappers::SparseMatrix  &matrix) {
        DynamicSparsityPattern dsp(relevant);
        DoFTools::make_sparsity_pattern(dof, dsp, c, false);
        SparsityTools::distribute_sparsity_pattern(dsp, owned, communicator, relevant);
        matrix.reinit(owned, owned, dsp, communicator);
      };
      make_matrix(dof_u, constraints_u, owned_u, relevant_u, momentum_matrix);
      make_matrix(dof_p, constraints_phi, owned_p, relevant_p, phi_laplace);
      make_matrix(dof_p, constraints_p, owned_p, relevant_p, p_mass);
      momentum_preconditioner.reset();
      steps_since_amg = 0;

      for (auto *v : {&u_n, &u_nm1, &u_nm2})
        v->reinit(owned_u, relevant_u, communicator);
      for (auto *v : {&p_n, &phi_n, &phi_nm1})
        v->reinit(owned_p, relevant_p, communicator);

      // force test functions: e_d at the DoFs of the force boundaries, zero elsewhere
      force_indicator.clear();
      if (!parameters.monitors.force_boundaries.empty())
        for (unsigned int d = 0; d < dim; ++d)
          {
            Tensor<1, dim> e;
            e[d] = 1;
            std::map<types::global_dof_index, double> values;
            for (const auto id : parameters.monitors.force_boundaries)
              VectorTools::interpolate_boundary_values(
                mapping, dof_u, id, Functions::ConstantFunction<dim>(e.begin_raw(), dim), values);
            TrilinosWrappers::MPI::Vector v(owned_u, communicator);
            for (const auto &[i, value] : values)
              if (owned_u.is_element(i))
                v[i] = value;
            v.compress(VectorOperation::insert);
            force_indicator.emplace_back(owned_u, relevant_u, communicator);
            force_indicator.back() = v;
          }

      assemble_pressure_matrices();
    }

    template <int dim>
    void
    NavierStokes<dim>::assemble_pressure_matrices()
    {
      phi_laplace = 0;
      p_mass      = 0;
      const QGauss<dim> quadrature(parameters.velocity_degree + 1);
      FEValues<dim>     fe(mapping, fe_p, quadrature, update_values | update_gradients | update_JxW_values);
      const unsigned int                   n = fe_p.n_dofs_per_cell();
      FullMatrix<double>                   laplace(n, n), mass(n, n);
      std::vector<types::global_dof_index> dofs(n);
      for (const auto &cell : dof_p.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe.reinit(cell);
            laplace = 0;
            mass    = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              for (unsigned int i = 0; i < n; ++i)
                for (unsigned int j = 0; j < n; ++j)
                  {
                    laplace(i, j) += fe.shape_grad(i, q) * fe.shape_grad(j, q) * fe.JxW(q);
                    mass(i, j) += fe.shape_value(i, q) * fe.shape_value(j, q) * fe.JxW(q);
                  }
            cell->get_dof_indices(dofs);
            constraints_phi.distribute_local_to_global(laplace, dofs, phi_laplace);
            constraints_p.distribute_local_to_global(mass, dofs, p_mass);
          }
      phi_laplace.compress(VectorOperation::add);
      p_mass.compress(VectorOperation::add);

      TrilinosWrappers::PreconditionAMG::AdditionalData amg;
      amg.elliptic              = true;
      amg.higher_order_elements = parameters.velocity_degree > 2;
      amg.smoother_sweeps       = 2;
      amg.aggregation_threshold = 0.02;
      phi_amg.initialize(phi_laplace, amg);
      mass_jacobi.initialize(p_mass);
    }

    template <int dim>
    void
    NavierStokes<dim>::setup_and_initialize()
    {
      setup_dofs();
      current_time = 0;
      step         = 0;
      auto u0      = make_function<dim>(parameters.initial_velocity, dim);
      auto p0      = make_function<dim>(parameters.initial_pressure, 1);
      u0->set_time(0);
      p0->set_time(0);
      TrilinosWrappers::MPI::Vector u(owned_u, communicator), p(owned_p, communicator);
      // a built-in exact solution is also the initial state unless one is given
      const bool builtin_start = parameters.initial_velocity.empty() && exact_velocity;
      if (builtin_start)
        exact_velocity->set_time(0);
      VectorTools::interpolate(mapping, dof_u, builtin_start ? *exact_velocity : *u0, u);
      VectorTools::interpolate(mapping, dof_p, *p0, p);
      // the Dirichlet data at t = 0 win over the initial field on the boundary
      constraints_u.distribute(u);
      constraints_p.distribute(p);
      u_n   = u;
      u_nm1 = u;
      u_nm2 = u;
      p_n   = p;
      phi_n   = 0;
      phi_nm1 = 0;
      psi_factor_n = psi_factor_nm1 = 0;
      check_finite();
    }

    template <int dim>
    void
    NavierStokes<dim>::assemble_and_solve_momentum(StepStatistics &stats,
                                                   const double    dt,
                                                   const bool      bdf2)
    {
      const double t_new = current_time + dt;
      {
        TimerOutput::Scope scope(timer_output, "velocity constraints");
        make_velocity_constraints(t_new, constraints_u);
      }
      TimerOutput::Scope assembly_scope(timer_output, "momentum assembly");
      body_force->set_time(t_new);

      momentum_matrix = 0;
      TrilinosWrappers::MPI::Vector rhs(owned_u, communicator);

      const QGauss<dim>  quadrature(parameters.velocity_degree + 1);
      FEValues<dim>      fe(mapping, fe_u, quadrature,
                       update_values | update_gradients | update_JxW_values |
                         update_quadrature_points);
      FEValues<dim>      fe_pressure(mapping, fe_p, quadrature, update_values);
      const unsigned int n  = fe_u.n_dofs_per_cell();
      const unsigned int nq = quadrature.size();
      const double       nu = parameters.viscosity;
      const FEValuesExtractors::Vector velocity(0);

      // BDF coefficients: du/dt ~ (a0 u + a1 u^n + a2 u^{n-1}) / dt
      const double a0 = bdf2 ? 1.5 : 1.0, a1 = bdf2 ? -2.0 : -1.0, a2 = bdf2 ? 0.5 : 0.0;
      // pressure predictor p# = p^n + (b1 phi^n + b2 phi^{n-1})
      const double b1 = bdf2 ? 2.0 * psi_factor_n / dt : psi_factor_n / dt;
      const double b2 = bdf2 ? -0.5 * psi_factor_nm1 / dt : 0.0;

      FullMatrix<double>                   cell_matrix(n, n);
      Vector<double>                       cell_rhs(n);
      std::vector<types::global_dof_index> dofs(n);
      std::vector<Tensor<1, dim>>          un(nq), unm1(nq);
      std::vector<double>                  div_n(nq), div_nm1(nq), pn(nq), phin(nq), phinm1(nq);
      std::vector<Vector<double>>          force(nq, Vector<double>(dim));
      std::vector<double>                  value_c(n);
      std::vector<Tensor<1, dim>>          grad_c(n);
      std::vector<double>                  conv_c(n);
      std::vector<unsigned int>            component(n);
      std::vector<std::vector<unsigned int>> same_component(dim);
      for (unsigned int k = 0; k < n; ++k)
        {
          component[k] = fe_u.system_to_component_index(k).first;
          same_component[component[k]].push_back(k);
        }

      for (const auto &cell : dof_u.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe.reinit(cell);
            const auto pcell = same_cell(cell, dof_p);
            fe_pressure.reinit(pcell);
            fe[velocity].get_function_values(u_n, un);
            fe[velocity].get_function_values(u_nm1, unm1);
            fe[velocity].get_function_divergences(u_n, div_n);
            fe[velocity].get_function_divergences(u_nm1, div_nm1);
            fe_pressure.get_function_values(p_n, pn);
            fe_pressure.get_function_values(phi_n, phin);
            fe_pressure.get_function_values(phi_nm1, phinm1);
            body_force->vector_value_list(fe.get_quadrature_points(), force);

            cell_matrix = 0;
            cell_rhs    = 0;
            for (unsigned int q = 0; q < nq; ++q)
              {
                const Tensor<1, dim> u_star   = bdf2 ? 2.0 * un[q] - unm1[q] : un[q];
                const double         div_star = bdf2 ? 2.0 * div_n[q] - div_nm1[q] : div_n[q];
                const double         p_sharp  = pn[q] + b1 * phin[q] + b2 * phinm1[q];
                Tensor<1, dim>       f;
                for (unsigned int d = 0; d < dim; ++d)
                  f[d] = force[q][d];
                const Tensor<1, dim> history = (-a1 * un[q] - a2 * unm1[q]) / dt;
                const double         JxW     = fe.JxW(q);
                // FE_Q^dim is primitive: shape function k lives in component[k] only
                for (unsigned int k = 0; k < n; ++k)
                  {
                    value_c[k] = fe.shape_value(k, q);
                    grad_c[k]  = fe.shape_grad(k, q);
                    conv_c[k]  = u_star * grad_c[k];
                  }
                for (unsigned int i = 0; i < n; ++i)
                  {
                    // component-wise coupling only (vector Laplacian, convection)
                    for (const unsigned int j : same_component[component[i]])
                        cell_matrix(i, j) +=
                          (value_c[i] * ((a0 / dt + 0.5 * div_star) * value_c[j] + conv_c[j]) +
                           nu * (grad_c[i] * grad_c[j])) *
                          JxW;
                    cell_rhs(i) += ((f[component[i]] + history[component[i]]) * value_c[i] +
                                    p_sharp * grad_c[i][component[i]]) *
                                   JxW;
                  }
              }
            cell->get_dof_indices(dofs);
            constraints_u.distribute_local_to_global(cell_matrix, cell_rhs, dofs, momentum_matrix, rhs);
          }
      momentum_matrix.compress(VectorOperation::add);
      rhs.compress(VectorOperation::add);

      assembly_scope.stop();
      TimerOutput::Scope preconditioner_scope(timer_output, "momentum preconditioner");
      // preconditioner: ILU/Jacobi every step (cheap); AMG rebuilt every few steps
      const std::string &kind = parameters.solver.momentum_preconditioner;
      if (kind == "jacobi")
        {
          auto jacobi = std::make_unique<TrilinosWrappers::PreconditionJacobi>();
          jacobi->initialize(momentum_matrix);
          momentum_preconditioner = std::move(jacobi);
        }
      else if (!momentum_preconditioner ||
               steps_since_amg >= parameters.solver.preconditioner_rebuild_interval)
        {
          // ILU and AMG are built from the matrix of this step and reused for the next few
          // steps, whose matrices differ only by the change of the convecting velocity
          if (kind == "amg")
            {
              auto amg = std::make_unique<TrilinosWrappers::PreconditionAMG>();
              TrilinosWrappers::PreconditionAMG::AdditionalData data;
              data.elliptic              = false;
              data.higher_order_elements = true;
              data.smoother_type         = "Chebyshev";
              data.smoother_sweeps       = 2;
              data.aggregation_threshold = 0.02;
              std::vector<std::vector<bool>> modes;
              DoFTools::extract_constant_modes(dof_u, ComponentMask(), modes);
              data.constant_modes = modes;
              amg->initialize(momentum_matrix, data);
              momentum_preconditioner = std::move(amg);
            }
          else
            {
              auto ilu = std::make_unique<TrilinosWrappers::PreconditionILU>();
              ilu->initialize(momentum_matrix);
              momentum_preconditioner = std::move(ilu);
            }
          steps_since_amg   = 0;
          stats.amg_rebuilt = true;
        }
      ++steps_since_amg;
      preconditioner_scope.stop();
      TimerOutput::Scope solve_scope(timer_output, "momentum solve");
      // initial guess: the extrapolated velocity
      TrilinosWrappers::MPI::Vector u(owned_u, communicator);
      if (bdf2)
        {
          u = u_n;
          u *= 2.0;
          TrilinosWrappers::MPI::Vector old(owned_u, communicator);
          old = u_nm1;
          u -= old;
        }
      else
        u = u_n;
      constraints_u.set_zero(u);
      const double  rhs_norm = rhs.l2_norm();
      if (rhs_norm == 0)
        {
          // only the zero velocity solves a system with a zero right-hand side
          u = 0;
          constraints_u.distribute(u);
          u_nm2 = u_nm1;
          u_nm1 = u_n;
          u_n   = u;
          last_relative_change = 0;
          return;
        }
      SolverControl control(parameters.solver.max_iterations,
                            std::max(parameters.solver.momentum_tolerance * rhs_norm, 1e-300),
                            false,
                            false);
      try
        {
          TrilinosWrappers::SolverGMRES::AdditionalData gmres_data(false, 50);
          TrilinosWrappers::SolverGMRES                 gmres(control, gmres_data);
          gmres.solve(momentum_matrix, u, rhs, *momentum_preconditioner);
        }
      catch (const std::exception &e)
        {
          throw SolverError("momentum step " + std::to_string(step + 1) + " (t = " +
                            std::to_string(t_new) + "): GMRES did not converge in " +
                            std::to_string(control.last_step()) +
                            " iterations (residual " + std::to_string(control.last_value()) +
                            "); reduce the time step or try another preconditioner");
        }
      stats.momentum_iterations = control.last_step();
      stats.momentum_residual   = control.last_value();
      constraints_u.distribute(u);

      // change for steady-state detection
      {
        TrilinosWrappers::MPI::Vector change(owned_u, communicator);
        change = u_n;
        change -= u;
        const double umax = u.linfty_norm();
        last_relative_change = umax > 0 ? change.linfty_norm() / (dt * umax) : 0;
      }
      u_nm2 = u_nm1;
      u_nm1 = u_n;
      u_n   = u;
    }

    template <int dim>
    void
    NavierStokes<dim>::project_and_update_pressure(StepStatistics &stats,
                                                   const double    dt,
                                                   const bool      bdf2)
    {
      TimerOutput::Scope assembly_scope(timer_output, "projection assembly");
      // rhs_phi = -(c div u, q), rhs_div = (div u, q)
      TrilinosWrappers::MPI::Vector rhs_phi(owned_p, communicator), rhs_div(owned_p, communicator);
      const QGauss<dim>  quadrature(parameters.velocity_degree + 1);
      FEValues<dim>      fe(mapping, fe_p, quadrature, update_values | update_JxW_values);
      FEValues<dim>      fe_velocity(mapping, fe_u, quadrature, update_gradients);
      const unsigned int n  = fe_p.n_dofs_per_cell();
      const unsigned int nq = quadrature.size();
      const double       c  = bdf2 ? 1.5 / dt : 1.0 / dt;
      const FEValuesExtractors::Vector     velocity(0);
      std::vector<double>                  div(nq);
      Vector<double>                       local_phi(n), local_div(n);
      std::vector<types::global_dof_index> dofs(n);
      for (const auto &cell : dof_p.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe.reinit(cell);
            const auto ucell = same_cell(cell, dof_u);
            fe_velocity.reinit(ucell);
            fe_velocity[velocity].get_function_divergences(u_n, div);
            local_phi = 0;
            local_div = 0;
            for (unsigned int q = 0; q < nq; ++q)
              for (unsigned int i = 0; i < n; ++i)
                {
                  const double v = div[q] * fe.shape_value(i, q) * fe.JxW(q);
                  local_phi(i) -= c * v;
                  local_div(i) += v;
                }
            cell->get_dof_indices(dofs);
            constraints_phi.distribute_local_to_global(local_phi, dofs, rhs_phi);
            constraints_p.distribute_local_to_global(local_div, dofs, rhs_div);
          }
      rhs_phi.compress(VectorOperation::add);
      rhs_div.compress(VectorOperation::add);

      assembly_scope.stop();
      TimerOutput::Scope solve_scope(timer_output, "projection solves");
      TrilinosWrappers::MPI::Vector phi(owned_p, communicator), div_u(owned_p, communicator);
      phi = phi_n;
      constraints_phi.set_zero(phi);
      if (rhs_phi.l2_norm() == 0)
        phi = 0;
      else
      {
        SolverControl control(parameters.solver.max_iterations,
                              std::max(parameters.solver.pressure_tolerance * rhs_phi.l2_norm(),
                                       1e-300),
                              false,
                              false);
        try
          {
            TrilinosWrappers::SolverCG cg(control);
            cg.solve(phi_laplace, phi, rhs_phi, phi_amg);
          }
        catch (const std::exception &)
          {
            throw SolverError("pressure Poisson at step " + std::to_string(step + 1) +
                              ": CG did not converge in " + std::to_string(control.last_step()) +
                              " iterations");
          }
        stats.pressure_iterations = control.last_step();
        stats.pressure_residual   = control.last_value();
      }
      constraints_phi.distribute(phi);
      if (rhs_div.l2_norm() == 0)
        div_u = 0;
      else
      {
        SolverControl control(parameters.solver.max_iterations,
                              std::max(1e-12 * rhs_div.l2_norm(), 1e-300),
                              false,
                              false);
        try
          {
            TrilinosWrappers::SolverCG cg(control);
            cg.solve(p_mass, div_u, rhs_div, mass_jacobi);
          }
        catch (const std::exception &)
          {
            throw SolverError("divergence projection at step " + std::to_string(step + 1) +
                              ": CG did not converge");
          }
        stats.projection_iterations = control.last_step();
      }
      constraints_p.distribute(div_u);

      // p^{n+1} = p^n + phi - nu div u~
      TrilinosWrappers::MPI::Vector p(owned_p, communicator);
      p = p_n;
      p += phi;
      p.add(-parameters.viscosity, div_u);
      if (pure_neumann_pressure)
        {
          // fix the free constant: zero mean pressure
          const double mean = VectorTools::compute_mean_value(
            mapping, dof_p, QGauss<dim>(parameters.velocity_degree + 1),
            [&]() {
              TrilinosWrappers::MPI::Vector g(owned_p, relevant_p, communicator);
              g = p;
              return g;
            }(),
            0);
          p.add(-mean);
          constraints_p.distribute(p);
        }
      p_n     = p;
      phi_nm1 = phi_n;
      phi_n   = phi;
      psi_factor_nm1 = psi_factor_n;
      psi_factor_n   = 1.0 / c;
    }

    template <int dim>
    StepStatistics
    NavierStokes<dim>::advance()
    {
      StepStatistics stats;
      const double   dt   = parameters.time.time_step;
      const bool     bdf2 = parameters.time.scheme == "bdf2" && step > 0;
      assemble_and_solve_momentum(stats, dt, bdf2);
      project_and_update_pressure(stats, dt, bdf2);
      current_time += dt;
      ++step;
      check_finite();
      return stats;
    }

    template <int dim>
    void
    NavierStokes<dim>::check_finite() const
    {
      TrilinosWrappers::MPI::Vector u(owned_u, communicator), p(owned_p, communicator);
      u              = u_n;
      p              = p_n;
      const double a = u.l2_norm(), b = p.l2_norm();
      if (!std::isfinite(a) || !std::isfinite(b))
        throw SolverError("the solution is not finite (NaN or Inf) after step " +
                          std::to_string(step) + ", t = " + std::to_string(current_time) +
                          "; the flow blew up: reduce the time step (CFL) or refine the mesh");
    }

    template <int dim>
    void
    NavierStokes<dim>::adapt_mesh()
    {
      TimerOutput::Scope scope(timer_output, "mesh adaptation");
      const auto     &a = parameters.adaptation;
      Vector<float>   indicator(triangulation.n_active_cells());
      if (a.indicator == "kelly")
        {
          KellyErrorEstimator<dim>::estimate(mapping, dof_u,
                                             QGauss<dim - 1>(parameters.velocity_degree + 1), {},
                                             u_n, indicator);
        }
      else
        {
          const QGauss<dim> quadrature(parameters.velocity_degree);
          FEValues<dim>     fe(mapping, fe_u, quadrature, update_gradients | update_JxW_values);
          const FEValuesExtractors::Vector velocity(0);
          std::vector<Tensor<2, dim>>      grad(quadrature.size());
          for (const auto &cell : dof_u.active_cell_iterators())
            if (cell->is_locally_owned())
              {
                fe.reinit(cell);
                fe[velocity].get_function_gradients(u_n, grad);
                double w2 = 0;
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  {
                    const Tensor<2, dim> W = grad[q] - transpose(grad[q]);
                    w2 += 0.5 * scalar_product(W, W) * fe.JxW(q);
                  }
                indicator[cell->active_cell_index()] =
                  std::sqrt(w2) * std::pow(cell->diameter(), 1.0);
              }
        }
      parallel::distributed::GridRefinement::refine_and_coarsen_fixed_fraction(
        triangulation, indicator, a.refine_fraction, a.coarsen_fraction);
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            if (cell->level() >= static_cast<int>(a.max_level))
              cell->clear_refine_flag();
            if (cell->level() <= static_cast<int>(a.min_level))
              cell->clear_coarsen_flag();
          }

      parallel::distributed::SolutionTransfer<dim, TrilinosWrappers::MPI::Vector> transfer_u(dof_u),
        transfer_p(dof_p);
      std::vector<const TrilinosWrappers::MPI::Vector *> in_u = {&u_n, &u_nm1, &u_nm2};
      std::vector<const TrilinosWrappers::MPI::Vector *> in_p = {&p_n, &phi_n, &phi_nm1};
      triangulation.prepare_coarsening_and_refinement();
      transfer_u.prepare_for_coarsening_and_refinement(in_u);
      transfer_p.prepare_for_coarsening_and_refinement(in_p);
      triangulation.execute_coarsening_and_refinement();

      setup_dofs();
      // the constraints of setup_dofs are those of t^n: right for the transferred fields
      TrilinosWrappers::MPI::Vector u0(owned_u, communicator), u1(owned_u, communicator),
        u2(owned_u, communicator);
      TrilinosWrappers::MPI::Vector q0(owned_p, communicator), q1(owned_p, communicator),
        q2(owned_p, communicator);
      std::vector<TrilinosWrappers::MPI::Vector *> out_u = {&u0, &u1, &u2};
      std::vector<TrilinosWrappers::MPI::Vector *> out_p = {&q0, &q1, &q2};
      transfer_u.interpolate(out_u);
      transfer_p.interpolate(out_p);
      for (auto *v : out_u)
        constraints_u.distribute(*v);
      // phi with the hanging-node/periodic constraints only: the pinned DoF of a pure-Neumann
      // pressure moves with the mesh, and forcing the transferred increment to zero there
      // would put a spike into the next pressure predictors
      for (auto *q : {&q0, &q1, &q2})
        constraints_p.distribute(*q);
      u_n     = u0;
      u_nm1   = u1;
      u_nm2   = u2;
      p_n     = q0;
      phi_n   = q1;
      phi_nm1 = q2;
    }

    template <int dim>
    FlowQuantities<dim>
    NavierStokes<dim>::compute_quantities() const
    {
      TimerOutput::Scope scope(timer_output, "monitors");
      FlowQuantities<dim> r;
      const QGauss<dim>   quadrature(parameters.velocity_degree + 2);
      FEValues<dim>       fe(mapping, fe_u, quadrature,
                       update_values | update_gradients | update_JxW_values |
                         update_quadrature_points);
      FEValues<dim>       fe_pressure(mapping, fe_p, quadrature, update_values);
      const unsigned int  nq = quadrature.size();
      const FEValuesExtractors::Vector velocity(0);
      std::vector<Tensor<1, dim>>      u(nq), un1(nq), un2(nq);
      std::vector<Tensor<2, dim>>      grad(nq);
      std::vector<double>              p(nq);
      std::vector<Tensor<1, dim>>      v(nq);
      std::vector<Tensor<2, dim>>      grad_v(nq);
      std::vector<double>              div_v(nq);
      std::vector<Vector<double>>      f(nq, Vector<double>(dim));
      std::vector<Vector<double>>      exact_u(nq, Vector<double>(dim));
      std::vector<double>              exact_p(nq);
      const double                     dt = parameters.time.time_step;
      const double                     nu = parameters.viscosity;

      double local[8] = {0, 0, 0, 0, 0, 0, 0, 0}; // E, enstrophy, div^2, eu^2, ep^2, ep, vol, |u_ex|^2
      double umax = 0, cfl = 0, max_error = 0;
      Tensor<1, dim> force;
      if (exact_velocity)
        exact_velocity->set_time(current_time);
      if (exact_pressure)
        exact_pressure->set_time(current_time);
      body_force->set_time(current_time);
      const bool have_history = step > 0;
      const bool bdf2         = parameters.time.scheme == "bdf2";
      std::vector<types::global_dof_index> cell_dofs(fe_u.n_dofs_per_cell());

      for (const auto &cell : dof_u.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe.reinit(cell);
            const auto pcell = same_cell(cell, dof_p);
            fe_pressure.reinit(pcell);
            fe[velocity].get_function_values(u_n, u);
            fe[velocity].get_function_gradients(u_n, grad);
            fe_pressure.get_function_values(p_n, p);
            if (exact_velocity)
              exact_velocity->vector_value_list(fe.get_quadrature_points(), exact_u);
            if (exact_pressure)
              exact_pressure->value_list(fe.get_quadrature_points(), exact_p);
            double cell_umax = 0;
            for (unsigned int q = 0; q < nq; ++q)
              {
                const double JxW = fe.JxW(q);
                local[0] += 0.5 * u[q].norm_square() * JxW;
                const Tensor<2, dim> W = grad[q] - transpose(grad[q]);
                local[1] += 0.25 * scalar_product(W, W) * JxW; // 1/2 |w|^2
                local[2] += trace(grad[q]) * trace(grad[q]) * JxW;
                if (exact_velocity)
                  {
                    double e2 = 0, n2 = 0;
                    for (unsigned int d = 0; d < dim; ++d)
                      {
                        e2 += (u[q][d] - exact_u[q][d]) * (u[q][d] - exact_u[q][d]);
                        n2 += exact_u[q][d] * exact_u[q][d];
                      }
                    local[3] += e2 * JxW;
                    max_error = std::max(max_error, std::sqrt(e2));
                    local[7] += n2 * JxW;
                  }
                if (exact_pressure)
                  {
                    const double e = p[q] - exact_p[q];
                    local[4] += e * e * JxW;
                    local[5] += e * JxW;
                  }
                local[6] += JxW;
                cell_umax = std::max(cell_umax, u[q].norm());
              }
            umax = std::max(umax, cell_umax);
            cfl  = std::max(cfl, dt * cell_umax * parameters.velocity_degree / cell->diameter());

            // force on the body: -rho int (du/dt + u.grad u - f) . v + nu grad u : grad v
            //                    - p div v, with v the discrete extension of e_d
            if (!force_indicator.empty())
              {
                cell->get_dof_indices(cell_dofs);
                bool touches = false;
                for (const auto i : cell_dofs)
                  for (unsigned int d = 0; d < dim && !touches; ++d)
                    touches = force_indicator[d][i] != 0;
                if (!touches)
                  continue;
                fe[velocity].get_function_values(u_nm1, un1);
                fe[velocity].get_function_values(u_nm2, un2);
                body_force->vector_value_list(fe.get_quadrature_points(), f);
                for (unsigned int d = 0; d < dim; ++d)
                  {
                    fe[velocity].get_function_values(force_indicator[d], v);
                    fe[velocity].get_function_gradients(force_indicator[d], grad_v);
                    fe[velocity].get_function_divergences(force_indicator[d], div_v);
                    double F = 0;
                    for (unsigned int q = 0; q < nq; ++q)
                      {
                        // the time derivative of the scheme: BDF2 once two steps exist
                        const Tensor<1, dim> dudt =
                          step >= 2 && bdf2 ? (1.5 * u[q] - 2.0 * un1[q] + 0.5 * un2[q]) / dt :
                          have_history      ? (u[q] - un1[q]) / dt :
                                              Tensor<1, dim>();
                        Tensor<1, dim> fq;
                        for (unsigned int k = 0; k < dim; ++k)
                          fq[k] = f[q][k];
                        const Tensor<1, dim> conv = grad[q] * u[q];
                        F += ((dudt + conv - fq) * v[q] + nu * scalar_product(grad[q], grad_v[q]) -
                              p[q] * div_v[q]) *
                             fe.JxW(q);
                      }
                    force[d] -= parameters.density * F;
                  }
              }
          }
      Utilities::MPI::sum(ArrayView<const double>(local, 8), communicator,
                          ArrayView<double>(local, 8));
      for (unsigned int d = 0; d < dim; ++d)
        r.force[d] = Utilities::MPI::sum(force[d], communicator);
      r.kinetic_energy = parameters.density * local[0];
      r.enstrophy      = local[1];
      r.divergence_l2  = std::sqrt(local[2]);
      r.max_velocity   = Utilities::MPI::max(umax, communicator);
      r.max_cfl        = Utilities::MPI::max(cfl, communicator);
      if (exact_velocity)
        {
          r.velocity_error      = std::sqrt(local[3]);
          r.exact_velocity_norm = std::sqrt(local[7]);
          r.max_velocity_error  = Utilities::MPI::max(max_error, communicator);
        }
      if (exact_pressure)
        r.pressure_error = std::sqrt(std::max(local[4] - local[5] * local[5] / local[6], 0.0));
      return r;
    }

    template <int dim>
    std::vector<Vector<double>>
    NavierStokes<dim>::point_values(const std::vector<Point<dim>> &points) const
    {
      TimerOutput::Scope scope(timer_output, "monitors: points");
      std::vector<Vector<double>> result;
      for (const auto &x : points)
        {
          Vector<double> value(dim + 1);
          double         found = 0;
          try
            {
              // a point on a partition boundary may be found in a ghost cell first: take a
              // locally owned cell among all cells around it
              auto cells = GridTools::find_all_active_cells_around_point(mapping, dof_u, x);
              const auto owned = std::find_if(cells.begin(), cells.end(), [](const auto &c) {
                return c.first->is_locally_owned();
              });
              if (owned != cells.end())
                {
                  const auto &cp = *owned;
                  const Quadrature<dim> q(GeometryInfo<dim>::project_to_unit_cell(cp.second));
                  FEValues<dim>         fe(mapping, fe_u, q, update_values);
                  FEValues<dim>         fp(mapping, fe_p, q, update_values);
                  fe.reinit(cp.first);
                  const auto pcell = same_cell(cp.first, dof_p);
                  fp.reinit(pcell);
                  std::vector<Vector<double>> uq(1, Vector<double>(dim));
                  std::vector<double>         pq(1);
                  fe.get_function_values(u_n, uq);
                  fp.get_function_values(p_n, pq);
                  for (unsigned int d = 0; d < dim; ++d)
                    value[d] = uq[0][d];
                  value[dim] = parameters.density * pq[0];
                  found      = 1;
                }
            }
          catch (...)
            {
              // not in a locally known cell
            }
          Utilities::MPI::sum(ArrayView<const double>(value.begin(), value.size()),
                              communicator,
                              ArrayView<double>(value.begin(), value.size()));
          found = Utilities::MPI::sum(found, communicator);
          if (found == 0)
            value = std::numeric_limits<double>::quiet_NaN();
          else
            value /= found;
          result.push_back(value);
        }
      return result;
    }

    template class NavierStokes<2>;
    template class NavierStokes<3>;
  } // namespace fluid
} // namespace valvefsi
