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
#include <valvefsi/fluid/grids.h>
#include <valvefsi/fluid/navier_stokes.h>
#include <valvefsi/fluid/point_evaluation.h>

#include <deal.II/base/function.h>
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

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "layout_copy.h"
#include "matrix_free_terms.h"
#include "pressure_multigrid.h"
#include <dlfcn.h>
#include <omp.h>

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
          if (auto *f =
                reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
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
                        Triangulation<dim>::smoothing_on_coarsening),
                      parameters.solver.pressure_preconditioner == "multigrid"
                        ? parallel::distributed::Triangulation<dim>::construct_multigrid_hierarchy
                        : parallel::distributed::Triangulation<dim>::default_setting)
      , mapping(parameters.mapping_degree)
      , fe_u(FE_Q<dim>(parameters.velocity_degree), dim)
      , fe_p(parameters.velocity_degree - 1)
      , pcout(std::cout, Utilities::MPI::this_mpi_process(communicator) == 0)
      , timer_output(pcout, TimerOutput::never, TimerOutput::wall_times)
    {
      one_thread_per_rank();
      body_force     = make_function<dim>(parameters.body_force, dim);
      exact_velocity = parameters.exact_velocity.empty()
                         ? nullptr
                         : make_function<dim>(parameters.exact_velocity, dim);
      exact_pressure = parameters.exact_pressure.empty()
                         ? nullptr
                         : make_function<dim>(parameters.exact_pressure, 1);
      if (parameters.exact_builtin == "womersley")
        {
          exact_velocity = make_womersley_solution<dim>(parameters.womersley_radius,
                                                        parameters.womersley_amplitude,
                                                        parameters.womersley_omega,
                                                        parameters.viscosity,
                                                        parameters.axisymmetric());
          exact_pressure = std::make_unique<Functions::ZeroFunction<dim>>(1);
        }
      for (const auto &b : parameters.boundaries.velocity)
        boundary_velocity.push_back(make_boundary_function<dim>(b, dim));
      for (const auto &b : parameters.boundaries.pressure)
        boundary_pressure_functions.push_back(make_boundary_function<dim>(b, 1));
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
      matrix_free_terms.reset();
      pressure_multigrid.reset();
      point_searches.clear();
      cache.reset();
      dof_u.clear();
      dof_p.clear();
    }

    template <int dim>
    void
    NavierStokes<dim>::make_grid()
    {
      make_coarse_grid();
      if (parameters.mesh.initial_refinement > 0)
        triangulation.refine_global(parameters.mesh.initial_refinement);
    }

    template <int dim>
    void
    NavierStokes<dim>::make_coarse_grid()
    {
      grid_description = make_fluid_grid<dim>(parameters.mesh, triangulation);

      // every boundary id of the mesh needs a condition, every condition a boundary
      const auto        &b = parameters.boundaries;
      std::set<unsigned> given;
      for (auto id : b.no_slip)
        given.insert(id);
      for (auto id : b.slip)
        given.insert(id);
      for (auto id : b.axis)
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
      for (const auto &v : b.pressure)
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

      if (axisymmetric())
        check_axisymmetric_mesh();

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
    }

    /*
     * The meridional half plane of an axisymmetric geometry: no vertex at r = y < 0, the faces
     * named 'axis' on r = 0, and every boundary face on r = 0 either on the axis or with the
     * velocity given (a wall through the axis); a traction-free or slip face there would leave
     * u_r free where the hoop term nu u_r / r^2 is singular.
     */
    template <int dim>
    void
    NavierStokes<dim>::check_axisymmetric_mesh() const
    {
      const auto                  &b      = parameters.boundaries;
      const double                 extent = GridTools::diameter(triangulation);
      const double                 tol    = 1e-10 * extent;
      const std::set<unsigned int> axis(b.axis.begin(), b.axis.end());
      std::set<unsigned int>       dirichlet(b.no_slip.begin(), b.no_slip.end());
      for (const auto &v : b.velocity)
        dirichlet.insert(v.ids.begin(), v.ids.end());
      std::string message;
      for (const auto &cell : triangulation.active_cell_iterators())
        {
          if (!cell->is_locally_owned() || !message.empty())
            continue;
          for (const auto v : cell->vertex_indices())
            if (cell->vertex(v)[1] < -tol && message.empty())
              {
                std::ostringstream where;
                where << cell->vertex(v);
                message = "fluid/geometry = axisymmetric: the mesh (" + grid_description +
                          ") has the vertex (" + where.str() +
                          ") at r = y < 0; the meridional half plane needs y >= 0 with the "
                          "axis at y = 0";
              }
          for (const auto f : cell->face_indices())
            {
              if (!cell->face(f)->at_boundary() || !message.empty())
                continue;
              const unsigned int id      = cell->face(f)->boundary_id();
              bool               on_axis = true;
              for (const auto v : cell->face(f)->vertex_indices())
                on_axis = on_axis && std::abs(cell->face(f)->vertex(v)[1]) <= tol;
              if (axis.count(id) > 0 && !on_axis)
                message = "fluid/boundary conditions/axis: boundary id " + std::to_string(id) +
                          " has a face (centre y = " + std::to_string(cell->face(f)->center()[1]) +
                          ") off the axis y = 0";
              else if (on_axis && axis.count(id) == 0 && dirichlet.count(id) == 0)
                message = "fluid/geometry = axisymmetric: boundary id " + std::to_string(id) +
                          " lies on the axis y = 0 but is neither 'axis' nor a wall or "
                          "velocity boundary; set 'fluid/boundary conditions/axis = " +
                          std::to_string(id) + "'";
            }
        }
      // every rank throws the same message
      for (const auto &m : Utilities::MPI::all_gather(communicator, message))
        if (!m.empty())
          throw InputError(m);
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
      if (!b.axis.empty())
        {
          // u_r = 0 on the axis; u_z free
          ComponentMask radial(dim, false);
          radial.set(1, true);
          for (const auto id : b.axis)
            VectorTools::interpolate_boundary_values(mapping, dof_u, id, zero, c, radial);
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
      pressure_multigrid.reset(); // it refers to the DoFs of the old mesh
      mapping.initialize(MappingQ<dim>(parameters.mapping_degree), triangulation);
      dof_u.reinit(triangulation);
      dof_u.distribute_dofs(fe_u);
      dof_p.reinit(triangulation);
      dof_p.distribute_dofs(fe_p);
      const bool multigrid = parameters.solver.pressure_preconditioner == "multigrid";
      if (multigrid)
        dof_p.distribute_mg_dofs();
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
      // open boundaries: the pressure increment is given there (zero on traction-free ones;
      // on pressure boundaries its value enters by a lifting, pressure_boundary_lifting())
      for (const auto id : b.traction_free)
        VectorTools::interpolate_boundary_values(mapping, dof_p, id, zero, constraints_phi);
      for (const auto &v : b.pressure)
        for (const auto id : v.ids)
          VectorTools::interpolate_boundary_values(mapping, dof_p, id, zero, constraints_phi);
      pure_neumann_pressure = b.traction_free.empty() && b.pressure.empty();
      if (pure_neumann_pressure && !multigrid)
        {
          // the pressure increment is defined up to a constant: pin the lowest unconstrained DoF
          // of all ranks (the multigrid solves the singular problem instead)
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
        if (dof.get_fe().n_components() > 1 && !full_velocity_coupling &&
            !(parameters.grad_div > 0))
          {
            // the velocity components couple only with themselves (vector Laplacian,
            // convection, mass): a third of the entries in 3D
            Table<2, DoFTools::Coupling> coupling(dim, dim);
            for (unsigned int c1 = 0; c1 < dim; ++c1)
              for (unsigned int c2 = 0; c2 < dim; ++c2)
                coupling[c1][c2] = c1 == c2 ? DoFTools::always : DoFTools::none;
            DoFTools::make_sparsity_pattern(dof, coupling, dsp, c, false);
          }
        else
          DoFTools::make_sparsity_pattern(dof, dsp, c, false);
        SparsityTools::distribute_sparsity_pattern(dsp, owned, communicator, relevant);
        matrix.reinit(owned, owned, dsp, communicator);
      };
      make_matrix(dof_u, constraints_u, owned_u, relevant_u, momentum_matrix);
      make_matrix(dof_p, constraints_phi, owned_p, relevant_p, phi_laplace);
      make_matrix(dof_p, constraints_p, owned_p, relevant_p, p_mass);
      momentum_preconditioner.reset();
      steps_since_amg = 0;
      // explicit convection: the constant operator and the cached right-hand side are of the
      // old mesh; the operator's cost is measured anew
      momentum_operator.clear();
      operator_valid = system_matrix_valid = explicit_rhs_valid = false;
      operator_apply_seconds                                    = -1;
      matrix_free_terms.reset();
      lifting_matrices.clear();

      for (auto *v : {&u_n, &u_nm1, &u_nm2, &u_trial})
        v->reinit(owned_u, relevant_u, communicator);
      velocity_layout = std::make_unique<internal::LayoutCopy>();
      for (auto *v : {&p_n, &phi_n, &phi_nm1, &p_trial, &phi_trial})
        v->reinit(owned_p, relevant_p, communicator);
      step_prepared = step_solved = false;
      // the mesh changed: searches of earlier point sets are invalid
      point_searches.clear();
      if (!cache)
        cache = std::make_unique<GridTools::Cache<dim>>(triangulation, mapping);
      else
        cache->mark_for_update();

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
                mapping,
                dof_u,
                id,
                Functions::ConstantFunction<dim>(e.begin_raw(), dim),
                values);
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
    bool
    NavierStokes<dim>::is_pressure_boundary(const types::boundary_id id) const
    {
      for (const auto &v : parameters.boundaries.pressure)
        if (std::find(v.ids.begin(), v.ids.end(), id) != v.ids.end())
          return true;
      return false;
    }

    template <int dim>
    std::string
    NavierStokes<dim>::pressure_boundary_ids() const
    {
      std::set<unsigned int> ids;
      for (const auto &v : parameters.boundaries.pressure)
        ids.insert(v.ids.begin(), v.ids.end());
      std::string s;
      for (const auto id : ids)
        s += (s.empty() ? "" : ",") + std::to_string(id);
      return s.empty() ? "none" : s;
    }

    template <int dim>
    bool
    NavierStokes<dim>::has_backflow_stabilization(const types::boundary_id id) const
    {
      const auto &b = parameters.boundaries;
      if (std::find(b.traction_free.begin(), b.traction_free.end(), id) != b.traction_free.end())
        return true;
      for (const auto &v : b.pressure)
        if (std::find(v.ids.begin(), v.ids.end(), id) != v.ids.end())
          return v.backflow_stabilization;
      return false;
    }

    template <int dim>
    double
    NavierStokes<dim>::boundary_pressure(const types::boundary_id id,
                                         const Point<dim>        &x,
                                         const double             t) const
    {
      const auto &pressure = parameters.boundaries.pressure;
      for (unsigned int i = 0; i < pressure.size(); ++i)
        if (std::find(pressure[i].ids.begin(), pressure[i].ids.end(), id) != pressure[i].ids.end())
          {
            boundary_pressure_functions[i]->set_time(t);
            return boundary_pressure_functions[i]->value(x) / parameters.density;
          }
      throw std::logic_error("fluid: boundary id " + std::to_string(id) +
                             " is not a pressure boundary");
    }

    /*
     * The pressure increment phi = p^{n+1} - p^n is prescribed on the pressure boundaries as the
     * increment of the data, g = (P(t^{n+1}) - P(t^n))/rho (nodal values; on traction-free
     * boundaries g = 0), so that the boundary pressure follows P as the traction-free one
     * stays at zero, both up to the rotational correction nu div u~ of the steps. (Setting
     * g = P^{n+1}/rho - p^n instead, which also removes that correction, made the increment
     * depend on the last step's divergence; in a pressure-driven channel that feedback grew
     * by about 2.5x per 10 steps near the steady state.) The Poisson problem keeps homogeneous
     * constraints and its matrix: phi = phi_0 + phi_h with phi_0 = g on those DoFs and zero
     * elsewhere, and rhs -= (grad phi_0, grad q) over the cells that touch them (also through
     * an edge or vertex only). Without @p t_previous, g = P(t)/rho - p^n
     * (match_boundary_pressure()).
     */
    template <int dim>
    TrilinosWrappers::MPI::Vector
    NavierStokes<dim>::pressure_boundary_lifting(const double                   t,
                                                 const double                  *t_previous,
                                                 TrilinosWrappers::MPI::Vector &rhs) const
    {
      TrilinosWrappers::MPI::Vector lifting(owned_p, communicator);
      const auto                   &pressure = parameters.boundaries.pressure;
      if (pressure.empty())
        return lifting;
      for (unsigned int i = 0; i < pressure.size(); ++i)
        {
          const auto values_at = [&](const double time) {
            boundary_pressure_functions[i]->set_time(time);
            const ScalarFunctionFromFunctionObject<dim> kinematic([&](const Point<dim> &x) {
              return boundary_pressure_functions[i]->value(x) / parameters.density;
            });
            std::map<types::global_dof_index, double>   values;
            for (const auto id : pressure[i].ids)
              VectorTools::interpolate_boundary_values(mapping, dof_p, id, kinematic, values);
            return values;
          };
          const auto values = values_at(t);
          if (t_previous)
            {
              const auto previous = values_at(*t_previous);
              for (const auto &[dof, value] : values)
                if (owned_p.is_element(dof))
                  lifting[dof] = value - previous.at(dof);
            }
          else
            for (const auto &[dof, value] : values)
              if (owned_p.is_element(dof))
                lifting[dof] = value - p_n[dof];
        }
      lifting.compress(VectorOperation::insert);
      constraints_p.distribute(lifting); // hanging nodes on the boundary: conforming
      TrilinosWrappers::MPI::Vector ghosted(owned_p, relevant_p, communicator);
      ghosted = lifting;

      const QGauss<dim>                    quadrature(parameters.velocity_degree + 1);
      FEValues<dim>                        fe(mapping,
                       fe_p,
                       quadrature,
                       update_gradients | update_JxW_values | update_quadrature_points);
      const unsigned int                   n = fe_p.n_dofs_per_cell();
      Vector<double>                       local_lifting(n), local_rhs(n);
      std::vector<types::global_dof_index> dofs(n);
      for (const auto &cell : dof_p.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_values(ghosted, local_lifting);
            if (local_lifting.linfty_norm() == 0)
              continue;
            fe.reinit(cell);
            local_rhs = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                Tensor<1, dim> grad;
                for (unsigned int j = 0; j < n; ++j)
                  grad += local_lifting(j) * fe.shape_grad(j, q);
                for (unsigned int i = 0; i < n; ++i)
                  local_rhs(i) -= (fe.shape_grad(i, q) * grad) * fe.JxW(q) *
                                  volume_weight(fe.quadrature_point(q));
              }
            cell->get_dof_indices(dofs);
            constraints_phi.distribute_local_to_global(local_rhs, dofs, rhs);
          }
      rhs.compress(VectorOperation::add);
      return lifting;
    }

    /*
     * Makes p^n take the prescribed values on the pressure boundaries before a run starts or
     * continues: p^n += d with d harmonic (Laplace with d = P/rho - p^n on those boundaries and
     * zero normal derivative elsewhere). A fluid at rest has a harmonic pressure, so the
     * initial pressure becomes the one the boundary pressures set; a checkpoint written with
     * other boundary conditions (a velocity inlet turned into a pressure inlet) gets a
     * boundary pressure that matches without a jump in one step, which the increment phi would
     * carry into the velocity correction. load_checkpoint() calls it only when the checkpoint
     * was written with other pressure boundaries.
     */
    template <int dim>
    void
    NavierStokes<dim>::match_boundary_pressure()
    {
      if (parameters.boundaries.pressure.empty())
        return;
      TrilinosWrappers::MPI::Vector rhs(owned_p, communicator);
      TrilinosWrappers::MPI::Vector d = pressure_boundary_lifting(current_time, nullptr, rhs);
      TrilinosWrappers::MPI::Vector p(owned_p, communicator);
      p = p_n;
      TrilinosWrappers::MPI::Vector d_h(owned_p, communicator);
      SolverControl                 control(parameters.solver.max_iterations,
                            std::max(1e-12 * rhs.l2_norm(), 1e-300),
                            false,
                            false);
      if (rhs.l2_norm() > 0)
        solve_pressure_laplacian(d_h, rhs, control);
      constraints_phi.distribute(d_h);
      d += d_h;
      p += d;
      constraints_p.distribute(p);
      p_n = p;
    }

    template <int dim>
    void
    NavierStokes<dim>::assemble_pressure_matrices()
    {
      phi_laplace = 0;
      p_mass      = 0;
      const QGauss<dim>                    quadrature(parameters.velocity_degree + 1);
      FEValues<dim>                        fe(mapping,
                       fe_p,
                       quadrature,
                       update_values | update_gradients | update_JxW_values |
                         update_quadrature_points);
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
              {
                const double JxW = fe.JxW(q) * volume_weight(fe.quadrature_point(q));
                for (unsigned int i = 0; i < n; ++i)
                  for (unsigned int j = 0; j < n; ++j)
                    {
                      laplace(i, j) += fe.shape_grad(i, q) * fe.shape_grad(j, q) * JxW;
                      mass(i, j) += fe.shape_value(i, q) * fe.shape_value(j, q) * JxW;
                    }
              }
            cell->get_dof_indices(dofs);
            constraints_phi.distribute_local_to_global(laplace, dofs, phi_laplace);
            constraints_p.distribute_local_to_global(mass, dofs, p_mass);
          }
      phi_laplace.compress(VectorOperation::add);
      p_mass.compress(VectorOperation::add);

      mass_jacobi.initialize(p_mass);
      if (parameters.solver.pressure_preconditioner == "multigrid")
        {
          std::set<types::boundary_id> open(parameters.boundaries.traction_free.begin(),
                                            parameters.boundaries.traction_free.end());
          for (const auto &v : parameters.boundaries.pressure)
            open.insert(v.ids.begin(), v.ids.end());
          pressure_multigrid = std::make_unique<internal::PressureMultigrid<dim>>(
            mapping,
            dof_p,
            constraints_phi,
            open,
            phi_laplace,
            parameters.solver.pressure_smoother_degree);
          pcout << "  pressure multigrid: " << pressure_multigrid->n_levels() << " levels, "
                << pressure_multigrid->n_coarse_dofs() << " DoFs on the coarse level"
                << (pressure_multigrid->singular() ? " (singular: no open boundary)" : "")
                << std::endl;
          return;
        }
      TrilinosWrappers::PreconditionAMG::AdditionalData amg;
      amg.elliptic              = true;
      amg.higher_order_elements = parameters.velocity_degree > 2;
      amg.smoother_sweeps       = 2;
      amg.aggregation_threshold = 0.02;
      phi_amg.initialize(phi_laplace, amg);
    }

    template <int dim>
    void
    NavierStokes<dim>::solve_pressure_laplacian(TrilinosWrappers::MPI::Vector &x,
                                                TrilinosWrappers::MPI::Vector &rhs,
                                                SolverControl                 &control)
    {
      if (pressure_multigrid)
        {
          pressure_multigrid->make_consistent(rhs);
          SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
          cg.solve(phi_laplace, x, rhs, *pressure_multigrid);
        }
      else
        {
          TrilinosWrappers::SolverCG cg(control);
          cg.solve(phi_laplace, x, rhs, phi_amg);
        }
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
      u_n          = u;
      u_nm1        = u;
      u_nm2        = u;
      p_n          = p;
      phi_n        = 0;
      phi_nm1      = 0;
      psi_factor_n = psi_factor_nm1 = 0;
      match_boundary_pressure();
      check_finite(u_n, p_n, step, current_time);
    }

    template <int dim>
    void
    NavierStokes<dim>::add_forcing_term(ForcingTerm<dim> &term)
    {
      forcing_terms.push_back(&term);
    }

    template <int dim>
    void
    NavierStokes<dim>::clear_forcing_terms()
    {
      forcing_terms.clear();
    }

    template <int dim>
    typename NavierStokes<dim>::State
    NavierStokes<dim>::save_state() const
    {
      State s;
      s.u_n                        = u_n;
      s.u_nm1                      = u_nm1;
      s.u_nm2                      = u_nm2;
      s.p_n                        = p_n;
      s.phi_n                      = phi_n;
      s.phi_nm1                    = phi_nm1;
      s.time                       = current_time;
      s.step                       = step;
      s.psi_factor_n               = psi_factor_n;
      s.psi_factor_nm1             = psi_factor_nm1;
      s.relative_change            = last_relative_change;
      s.steps_since_preconditioner = steps_since_amg;
      return s;
    }

    template <int dim>
    void
    NavierStokes<dim>::restore_state(const State &s)
    {
      AssertThrow(s.u_n.locally_owned_elements() == owned_u &&
                    s.p_n.locally_owned_elements() == owned_p,
                  ExcMessage("NavierStokes::restore_state: the state belongs to another mesh"));
      u_n                  = s.u_n;
      u_nm1                = s.u_nm1;
      u_nm2                = s.u_nm2;
      p_n                  = s.p_n;
      phi_n                = s.phi_n;
      phi_nm1              = s.phi_nm1;
      current_time         = s.time;
      step                 = s.step;
      psi_factor_n         = s.psi_factor_n;
      psi_factor_nm1       = s.psi_factor_nm1;
      last_relative_change = s.relative_change;
      steps_since_amg      = s.steps_since_preconditioner;
      step_prepared = step_solved = false;
      explicit_rhs_valid          = false;
    }

    template class NavierStokes<2>;
    template class NavierStokes<3>;
  } // namespace fluid
} // namespace valvefsi
