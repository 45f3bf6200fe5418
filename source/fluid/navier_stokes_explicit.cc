// Explicit (IMEX) convection for the pressure-correction scheme ('fluid/time stepping/convection
// = explicit'). The momentum step of navier_stokes.cc's header becomes
//
//   (a0/dt) u + nu K u = f + history - (u*.grad) u* + grad p#,
//
// with u* = 2u^n - u^{n-1} (u^n in the first step): the operator a0/dt M + nu K (with the hoop
// term nu u_r/r^2 in the axisymmetric geometry) does not change between steps. It is assembled
// once per mesh and BDF coefficient, its preconditioner is built once, and the symmetric system
// is solved by CG. A step assembles a right-hand side only; cells with inhomogeneous Dirichlet
// values also evaluate their (cheap) local operator matrix to lift those values. The
// Smagorinsky eddy viscosity and the outflow (backflow) stabilization are evaluated with u* on
// the right-hand side as well. Stability needs a small CFL number dt |u*| degree / diameter,
// the smaller the larger the cell Reynolds number (doc/theory/fluid.md: 1.4 at cell Reynolds
// number 0.3, 0.1-0.2 at 50); every step checks it against 'explicit convection CFL limit'.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "matrix_free_terms.h"
#include "momentum_terms.h"

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    namespace
    {
      /// The local matrix of a0/dt M + nu K (component-wise; the axisymmetric hoop term on the
      /// radial component; grad-div stabilization) on the cell @p fe was reinitialized for.
      template <int dim>
      void
      local_operator(const FEValues<dim>                          &fe,
                     const std::vector<unsigned int>              &component,
                     const std::vector<std::vector<unsigned int>> &same_component,
                     const double                                  mass_factor,
                     const FluidParameters                        &parameters,
                     FullMatrix<double>                           &cell_matrix)
      {
        const double nu           = parameters.viscosity;
        const double grad_div     = parameters.grad_div;
        const bool   axisymmetric = dim == 2 && parameters.axisymmetric();
        cell_matrix               = 0;
        const unsigned int  n     = fe.get_fe().n_dofs_per_cell();
        std::vector<double> divergence(grad_div > 0 ? n : 0);
        for (unsigned int q = 0; q < fe.n_quadrature_points; ++q)
          {
            const Point<dim> &x = fe.quadrature_point(q);
            const double JxW    = fe.JxW(q) * (axisymmetric ? 2. * M_PI * std::max(x[1], 0.) : 1.);
            for (unsigned int i = 0; i < n; ++i)
              {
                const double          vi = fe.shape_value(i, q) * JxW;
                const Tensor<1, dim> &gi = fe.shape_grad(i, q);
                for (const unsigned int j : same_component[component[i]])
                  cell_matrix(i, j) +=
                    mass_factor * vi * fe.shape_value(j, q) + nu * (gi * fe.shape_grad(j, q)) * JxW;
              }
            if (grad_div > 0)
              internal::add_grad_div(fe,
                                     q,
                                     component,
                                     axisymmetric,
                                     grad_div * JxW,
                                     divergence,
                                     cell_matrix);
            if (axisymmetric)
              {
                const double inv_r2 = 1. / (x[1] * x[1]);
                for (const unsigned int i : same_component[1])
                  for (const unsigned int j : same_component[1])
                    cell_matrix(i, j) +=
                      nu * fe.shape_value(i, q) * fe.shape_value(j, q) * inv_r2 * JxW;
              }
          }
      }

    } // namespace

    template <int dim>
    void
    NavierStokes<dim>::time_operator_application(const TrilinosWrappers::SparseMatrix &matrix)
    {
      TrilinosWrappers::MPI::Vector x(owned_u, communicator), y(owned_u, communicator);
      x                         = 1.;
      const unsigned int repeat = 5;
      matrix.vmult(y, x); // warm-up
      MPI_Barrier(communicator);
      const auto start = std::chrono::steady_clock::now();
      for (unsigned int k = 0; k < repeat; ++k)
        matrix.vmult(y, x);
      MPI_Barrier(communicator);
      operator_apply_seconds = Utilities::MPI::max(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / repeat,
        communicator);
    }

    template <int dim>
    void
    NavierStokes<dim>::assemble_constant_momentum_operator(const double a0, const double dt)
    {
      TimerOutput::Scope scope(timer_output, "momentum operator");
      // without forcing terms the operator is the system matrix: no second matrix
      operator_separate                  = !forcing_terms.empty();
      TrilinosWrappers::SparseMatrix &op = operator_separate ? momentum_operator : momentum_matrix;
      if (operator_separate && momentum_operator.m() != momentum_matrix.m())
        momentum_operator.reinit(momentum_matrix);
      op = 0;
      const QGauss<dim>                      quadrature(parameters.velocity_degree + 1);
      FEValues<dim>                          fe(mapping,
                       fe_u,
                       quadrature,
                       update_values | update_gradients | update_JxW_values |
                         update_quadrature_points);
      const unsigned int                     n = fe_u.n_dofs_per_cell();
      std::vector<unsigned int>              component;
      std::vector<std::vector<unsigned int>> same_component;
      internal::component_tables(fe_u, component, same_component);
      FullMatrix<double>                   cell_matrix(n, n);
      std::vector<types::global_dof_index> dofs(n);
      for (const auto &cell : dof_u.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe.reinit(cell);
            local_operator(fe, component, same_component, a0 / dt, parameters, cell_matrix);
            cell->get_dof_indices(dofs);
            constraints_u.distribute_local_to_global(cell_matrix, dofs, op);
          }
      op.compress(VectorOperation::add);
      operator_a0 = a0;
      operator_dt = dt;
      lifting_matrices.clear();
      operator_valid = true;
      ++operator_assemblies;
      scope.stop();
      if (operator_apply_seconds < 0)
        time_operator_application(op);
    }

    template <int dim>
    internal::MatrixFreeTerms<dim> *
    NavierStokes<dim>::matrix_free_evaluator()
    {
      if (parameters.solver.rhs_evaluation != "matrix-free" || axisymmetric())
        return nullptr;
      if (!matrix_free_terms ||
          !matrix_free_terms->matches(constraints_u, constraints_p, constraints_phi))
        {
          TimerOutput::Scope scope(timer_output, "matrix-free setup");
          matrix_free_terms =
            std::make_unique<internal::MatrixFreeTerms<dim>>(mapping,
                                                             dof_u,
                                                             dof_p,
                                                             constraints_u,
                                                             constraints_p,
                                                             constraints_phi,
                                                             parameters.velocity_degree);
        }
      return matrix_free_terms.get();
    }

    template <int dim>
    std::pair<double, double>
    NavierStokes<dim>::assemble_explicit_momentum_rhs(TrilinosWrappers::MPI::Vector &rhs)
    {
      const double dt    = step_context.time_step;
      const bool   bdf2  = step_context.bdf2;
      const double t_new = step_context.time;
      const double a0    = step_context.bdf_coefficient;
      const double a1 = bdf2 ? -2.0 : -1.0, a2 = bdf2 ? 0.5 : 0.0;
      // pressure predictor p# = p^n + (b1 phi^n + b2 phi^{n-1}), as in the implicit form
      const double b1 = bdf2 ? 2.0 * psi_factor_n / dt : psi_factor_n / dt;
      const double b2 = bdf2 ? -0.5 * psi_factor_nm1 / dt : 0.0;
      // extrapolation of the convected velocity u* = e0 u^n + e1 u^{n-1}: second
      // order (u^n in the first step). Third order (3, -3, 1), which unlike EXT2 is stable on
      // the imaginary axis (|lambda dt| < 0.63 with BDF2), blew up earlier on the ABC flow
      // (doc/fluid-benchmarks.md): the growing modes there are not those of pure transport.
      const double e0 = step == 0 ? 1. : 2.;
      const double e1 = step == 0 ? 0. : -1.;
      body_force->set_time(t_new);
      rhs = 0;

      const QGauss<dim>                      quadrature(parameters.velocity_degree + 1);
      FEValues<dim>                          fe(mapping,
                       fe_u,
                       quadrature,
                       update_values | update_gradients | update_JxW_values |
                         update_quadrature_points);
      FEValues<dim>                          fe_pressure(mapping, fe_p, quadrature, update_values);
      const unsigned int                     n  = fe_u.n_dofs_per_cell();
      const unsigned int                     nq = quadrature.size();
      const FEValuesExtractors::Vector       velocity(0);
      std::vector<unsigned int>              component;
      std::vector<std::vector<unsigned int>> same_component;
      internal::component_tables(fe_u, component, same_component);
      const bool         dynamic      = parameters.turbulence.model == "dynamic smagorinsky";
      const bool         smagorinsky  = parameters.turbulence.model == "smagorinsky" || dynamic;
      const bool         axisymmetric = this->axisymmetric();
      const unsigned int degree       = parameters.velocity_degree;

      FullMatrix<double>                   cell_matrix(n, n);
      Vector<double>                       cell_rhs(n);
      std::vector<types::global_dof_index> dofs(n);
      std::vector<Tensor<1, dim>>          un(nq), unm1(nq);
      std::vector<Tensor<2, dim>>          grad_n(nq), grad_nm1(nq);
      std::vector<double>                  pn(nq), phin(nq), phinm1(nq);
      std::vector<Vector<double>>          force(nq, Vector<double>(dim));
      double                               max_cfl = 0, max_diffusion = 0, max_eddy = 0;

      const double                beta = parameters.boundaries.backflow_beta;
      const auto                  open = internal::open_boundary_ids(parameters);
      const QGauss<dim - 1>       face_quadrature(degree + 1);
      FEFaceValues<dim>           fe_face(mapping,
                                fe_u,
                                face_quadrature,
                                update_values | update_normal_vectors | update_JxW_values |
                                  update_quadrature_points);
      std::vector<Tensor<1, dim>> un_face(face_quadrature.size()),
        unm1_face(face_quadrature.size());

      // matrix-free: the volume terms by sum factorization (after this loop); the loop visits
      // only the cells with open faces or inhomogeneous Dirichlet values
      internal::MatrixFreeTerms<dim> *matrix_free = dynamic ? nullptr : matrix_free_evaluator();
      for (const auto &cell : dof_u.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(dofs);
            const bool inhomogeneous =
              std::any_of(dofs.begin(), dofs.end(), [&](const types::global_dof_index i) {
                return constraints_u.is_inhomogeneously_constrained(i);
              });
            bool open_face = false;
            if (cell->at_boundary())
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary())
                  {
                    const types::boundary_id id = cell->face(f)->boundary_id();
                    open_face =
                      open_face ||
                      (open.count(id) > 0 &&
                       (is_pressure_boundary(id) || (beta > 0 && has_backflow_stabilization(id))));
                  }
            if (matrix_free != nullptr && !inhomogeneous && !open_face)
              continue;
            cell_rhs = 0;
            if (matrix_free == nullptr)
              {
                fe.reinit(cell);
                fe_pressure.reinit(same_cell(cell, dof_p));
                fe[velocity].get_function_values(u_n, un);
                fe[velocity].get_function_values(u_nm1, unm1);
                fe[velocity].get_function_gradients(u_n, grad_n);
                fe[velocity].get_function_gradients(u_nm1, grad_nm1);
                fe_pressure.get_function_values(p_n, pn);
                fe_pressure.get_function_values(phi_n, phin);
                fe_pressure.get_function_values(phi_nm1, phinm1);
                body_force->vector_value_list(fe.get_quadrature_points(), force);
                const double inv_h = degree / cell->diameter();
                // (C_s Delta)^2
                const double c_delta2 = smagorinsky
                                          ? internal::subgrid_length_squared(parameters,
                                                                             fe,
                                                                             cell->measure(),
                                                                             un,
                                                                             unm1,
                                                                             grad_n,
                                                                             grad_nm1,
                                                                             e0,
                                                                             e1)
                                          : 0.;

                double cell_nu_t = 0;
                for (unsigned int q = 0; q < nq; ++q)
                  {
                    const Point<dim>    &x      = fe.quadrature_point(q);
                    const Tensor<1, dim> u_star = e0 * un[q] + e1 * unm1[q];
                    const Tensor<2, dim> g_star = e0 * grad_n[q] + e1 * grad_nm1[q];
                    const double         inv_r  = axisymmetric ? 1. / x[1] : 0.;
                    const double         hoop   = u_star[axisymmetric ? 1 : 0] * inv_r; // u*_r / r
                    // convective form (u*.grad) u*: explicit, the skew-symmetric form's
                    // (div u*) u* / 2 conserves no energy either, and it feeds the pointwise
                    // divergence of the Taylor-Hood velocity back into the momentum (the ABC
                    // flow blew up after 27 instead of 77 steps with it)
                    const Tensor<1, dim> convection = g_star * u_star;
                    const double         p_sharp    = pn[q] + b1 * phin[q] + b2 * phinm1[q];
                    Tensor<1, dim>       f;
                    for (unsigned int d = 0; d < dim; ++d)
                      f[d] = force[q][d];
                    const Tensor<1, dim> load = f + (-a1 * un[q] - a2 * unm1[q]) / dt - convection;
                    const double         JxW  = fe.JxW(q) * volume_weight(x);
                    max_cfl                   = std::max(max_cfl, dt * u_star.norm() * inv_h);
                    double nu_t               = 0;
                    if (smagorinsky)
                      {
                        const auto S = symmetrize(g_star);
                        nu_t         = c_delta2 * std::sqrt(2. * (S * S + hoop * hoop));
                        cell_nu_t    = std::max(cell_nu_t, nu_t);
                      }
                    for (unsigned int i = 0; i < n; ++i)
                      {
                        const unsigned int    c  = component[i];
                        const double          vi = fe.shape_value(i, q);
                        const Tensor<1, dim> &gi = fe.shape_grad(i, q);
                        double                r  = load[c] * vi + p_sharp * gi[c];
                        if (nu_t > 0)
                          r -= nu_t * (g_star[c] * gi);
                        cell_rhs(i) += r * JxW;
                      }
                    if (axisymmetric)
                      // the radial component: p# v_r / r and the explicit eddy hoop term
                      for (const unsigned int i : same_component[1])
                        cell_rhs(i) +=
                          (p_sharp - nu_t * u_star[1] * inv_r) * fe.shape_value(i, q) * inv_r * JxW;
                  }
                max_eddy      = std::max(max_eddy, cell_nu_t);
                max_diffusion = std::max(max_diffusion, dt * cell_nu_t * inv_h * inv_h);
              }
            if (open_face)
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary() && open.count(cell->face(f)->boundary_id()) > 0)
                  {
                    const types::boundary_id id             = cell->face(f)->boundary_id();
                    const bool               given_pressure = is_pressure_boundary(id);
                    const bool stabilized = beta > 0 && has_backflow_stabilization(id);
                    if (!stabilized && !given_pressure)
                      continue;
                    fe_face.reinit(cell, f);
                    if (stabilized)
                      {
                        fe_face[velocity].get_function_values(u_n, un_face);
                        fe_face[velocity].get_function_values(u_nm1, unm1_face);
                      }
                    for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                      {
                        const Point<dim>     &x      = fe_face.quadrature_point(q);
                        const Tensor<1, dim> &normal = fe_face.normal_vector(q);
                        const double          JxW    = fe_face.JxW(q) * volume_weight(x);
                        // (nu grad u - p I) n = -P n on pressure faces; backflow
                        // -beta min(u*.n, 0) u* . v taken out of the right-hand side
                        Tensor<1, dim> traction;
                        if (given_pressure)
                          traction -= boundary_pressure(id, x, t_new) * normal;
                        if (stabilized)
                          {
                            const Tensor<1, dim> u_star = e0 * un_face[q] + e1 * unm1_face[q];
                            const double         normal_velocity = u_star * normal;
                            if (normal_velocity < 0)
                              traction += beta * normal_velocity * u_star;
                          }
                        for (unsigned int i = 0; i < n; ++i)
                          cell_rhs(i) += traction[component[i]] * fe_face.shape_value(i, q) * JxW;
                      }
                  }
            if (inhomogeneous)
              {
                auto cached = lifting_matrices.find(cell->active_cell_index());
                if (cached == lifting_matrices.end())
                  {
                    fe.reinit(cell);
                    local_operator(fe, component, same_component, a0 / dt, parameters, cell_matrix);
                    cached = lifting_matrices.emplace(cell->active_cell_index(), cell_matrix).first;
                  }
                constraints_u.distribute_local_to_global(cell_rhs, dofs, rhs, cached->second);
              }
            else
              constraints_u.distribute_local_to_global(cell_rhs, dofs, rhs);
          }
      rhs.compress(VectorOperation::add);
      if (matrix_free != nullptr)
        {
          internal::ExplicitMomentumCoefficients<dim> k;
          k.dt                   = dt;
          k.a1                   = a1;
          k.a2                   = a2;
          k.b1                   = b1;
          k.b2                   = b2;
          k.e0                   = e0;
          k.e1                   = e1;
          k.smagorinsky_constant = smagorinsky ? parameters.turbulence.smagorinsky_constant : 0.;
          k.body_force =
            dynamic_cast<const Functions::ZeroFunction<dim> *>(body_force.get()) != nullptr
              ? nullptr
              : body_force.get();
          const internal::ExplicitMomentumBounds bounds =
            matrix_free->add_explicit_momentum_rhs(u_n, u_nm1, p_n, phi_n, phi_nm1, k, rhs);
          max_cfl       = bounds.cfl;
          max_diffusion = bounds.diffusion;
          max_eddy      = bounds.eddy_viscosity;
        }
      if (smagorinsky)
        {
          last_eddy_viscosity    = Utilities::MPI::max(max_eddy, communicator);
          largest_eddy_viscosity = std::max(largest_eddy_viscosity, last_eddy_viscosity);
        }
      return {Utilities::MPI::max(max_cfl, communicator),
              Utilities::MPI::max(max_diffusion, communicator)};
    }

    template <int dim>
    void
    NavierStokes<dim>::solve_explicit_momentum(StepStatistics &stats)
    {
      const double dt               = step_context.time_step;
      const double a0               = step_context.bdf_coefficient;
      bool         operator_rebuilt = false;
      if (!operator_valid || operator_a0 != a0 || operator_dt != dt ||
          operator_separate != !forcing_terms.empty())
        {
          assemble_constant_momentum_operator(a0, dt);
          operator_rebuilt    = true;
          system_matrix_valid = false;
        }
      TimerOutput::Scope assembly_scope(timer_output, "momentum assembly");
      if (!explicit_rhs_valid)
        {
          explicit_rhs.reinit(owned_u, communicator);
          const auto [cfl, diffusion] = assemble_explicit_momentum_rhs(explicit_rhs);
          explicit_rhs_cfl            = cfl;
          explicit_rhs_valid          = true;
          const double limit          = parameters.time.cfl_limit;
          if (cfl > limit || diffusion > 0.5)
            {
              std::ostringstream what;
              what << "explicit convection at step " << step + 1 << " (t = " << step_context.time
                   << "): ";
              if (cfl > limit)
                what << "CFL number " << std::setprecision(3) << cfl << " (dt |u*| degree / "
                     << "cell diameter) above 'fluid/time stepping/explicit convection CFL "
                        "limit' = "
                     << limit << "; the explicit convection is unstable there. Use a time step "
                     << "of at most " << std::setprecision(3) << dt * limit / cfl
                     << " or 'convection = implicit'";
              else
                what << "eddy-viscosity diffusion number " << std::setprecision(3) << diffusion
                     << " (dt nu_t (degree / diameter)^2) above 0.5: the explicit subgrid "
                        "viscosity is unstable; reduce the time step or use 'convection = "
                        "implicit'";
              throw SolverError(what.str());
            }
        }
      stats.convective_cfl = explicit_rhs_cfl;
      TrilinosWrappers::MPI::Vector rhs(explicit_rhs);

      const TrilinosWrappers::SparseMatrix *matrix         = &momentum_matrix;
      bool                                  matrix_changed = operator_rebuilt;
      if (!forcing_terms.empty())
        {
          const bool reassemble =
            !system_matrix_valid ||
            std::any_of(forcing_terms.begin(), forcing_terms.end(), [](const auto *term) {
              return term->matrix_entries_changed();
            });
          StepContext context     = step_context;
          context.assemble_matrix = reassemble;
          if (reassemble)
            {
              momentum_matrix = 0;
              momentum_matrix.add(1.0, momentum_operator);
            }
          for (auto *term : forcing_terms)
            term->add_to_momentum(*this, context, momentum_matrix, rhs);
          if (reassemble)
            momentum_matrix.compress(VectorOperation::add);
          rhs.compress(VectorOperation::add);
          system_matrix_valid = true;
          matrix_changed      = matrix_changed || reassemble;
        }
      stats.matrix_assembled = matrix_changed;
      assembly_scope.stop();
      const bool rebuild =
        !momentum_preconditioner || operator_rebuilt ||
        (matrix_changed && parameters.solver.momentum_preconditioner == "jacobi") ||
        std::any_of(forcing_terms.begin(), forcing_terms.end(), [](const auto *term) {
          return term->matrix_changed();
        });
      solve_momentum_system(*matrix, rhs, rebuild, true, stats);
    }

#define VALVEFSI_INSTANTIATE(dim)                                                       \
  template void NavierStokes<dim>::time_operator_application(                           \
    const TrilinosWrappers::SparseMatrix &);                                            \
  template void NavierStokes<dim>::assemble_constant_momentum_operator(double, double); \
  template std::pair<double, double> NavierStokes<dim>::assemble_explicit_momentum_rhs( \
    TrilinosWrappers::MPI::Vector &);                                                   \
  template void NavierStokes<dim>::solve_explicit_momentum(StepStatistics &);           \
  template internal::MatrixFreeTerms<dim> *NavierStokes<dim>::matrix_free_evaluator();
    VALVEFSI_INSTANTIATE(2)
    VALVEFSI_INSTANTIATE(3)
#undef VALVEFSI_INSTANTIATE
  } // namespace fluid
} // namespace valvefsi
