// Platelet activation fields carried by the flow (thesis 5.6, 6.7). The transported scalars:
//  0  SH, the stress accumulation int tau dt [Pa s] (the linear model; Soares' sensitization)
//  1  psi = PAS^(1/beta) of the Soares model (see below), if asked for
//  2  A, the age (residence time) [s] and 3  Q = int |D tau/Dt| dt [Pa], if the loading-rate
//     term is on: its mean loading rate is R = Q / A.
// Transporting psi instead of PAS makes the power-law generation a plain source:
// d psi/dt = (1 - PAS) [C^(1/b) tau^(a/b) + S_r SH psi / b + (d/b) C_r^(1/d) R^(g/d) psi^(1-b/d)]
// (stresses in dyn/cm^2), which starts from psi = 0 without the floor PAS >= 1e-12 that the
// PAS form needs (every term of dPAS/dt vanishes at PAS = 0). doc/theory/hemodynamics.md.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fluid/activation_transport.h>
#include <valvefsi/fluid/navier_stokes.h>
#include <valvefsi/fluid/shear_stress.h>

#include <deal.II/base/partitioner.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    /// Reinitialises @p fu on the velocity's cell of @p cell; the velocity and the scalar
    /// shear stress at the points @p x (the cell's quadrature points) into @p u and @p tau.
    template <int dim>
    typename DoFHandler<dim>::active_cell_iterator
    ActivationTransport<dim>::velocity_at(
      const NavierStokes<dim>                              &s,
      const typename DoFHandler<dim>::active_cell_iterator &cell,
      const std::vector<Point<dim>>                        &x,
      FEValues<dim>                                        &fu,
      std::vector<Tensor<1, dim>>                          &u,
      std::vector<double>                                  &tau) const
    {
      const typename DoFHandler<dim>::active_cell_iterator cell_u(&s.get_triangulation(),
                                                                  cell->level(),
                                                                  cell->index(),
                                                                  &s.velocity_dof_handler());
      fu.reinit(cell_u);
      const FEValuesExtractors::Vector velocity(0);
      grad_scratch.resize(x.size());
      fu[velocity].get_function_gradients(s.velocity(), grad_scratch);
      fu[velocity].get_function_values(s.velocity(), u);
      for (unsigned int q = 0; q < x.size(); ++q)
        tau[q] = viscous_shear_stress(
          gradient_3d(grad_scratch[q], x[q], dim == 2 ? u[q][1] : 0., s.axisymmetric()),
          mu);
      return cell_u;
    }

    template <int dim>
    ActivationTransport<dim>::ActivationTransport(const HemodynamicsParameters &p, const double mu)
      : parameters(p)
      , mu(mu)
      , fe(p.degree)
    {
      const auto has = [&](const char *m) {
        return std::find(p.activation_models.begin(), p.activation_models.end(), m) !=
               p.activation_models.end();
      };
      scalar_names_ = {"stress_accumulation"};
      if (has("linear"))
        {
          field_names.push_back("activation_linear");
          reported.push_back(0);
        }
      if (has("soares"))
        {
          scalar_names_.push_back("soares_psi");
          if (p.soares.C_r > 0)
            {
              scalar_names_.push_back("age");
              scalar_names_.push_back("loading");
            }
          field_names.push_back("activation_soares");
          reported.push_back(1);
        }
    }

    template <int dim>
    ActivationTransport<dim>::~ActivationTransport() = default;

    template <int dim>
    void
    ActivationTransport<dim>::initialize(const NavierStokes<dim> &s)
    {
      const auto &tria = s.get_triangulation();
      dof.reinit(tria);
      dof.distribute_dofs(fe);
      owned    = dof.locally_owned_dofs();
      relevant = DoFTools::extract_locally_relevant_dofs(dof);
      constraints.clear();
      constraints.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dof, constraints);
      constraints.close();
      DynamicSparsityPattern dsp(relevant);
      DoFTools::make_sparsity_pattern(dof, dsp, constraints, false);
      SparsityTools::distribute_sparsity_pattern(dsp, owned, s.get_communicator(), relevant);
      matrix.reinit(owned, owned, dsp, s.get_communicator());
      const std::size_t n = scalar_names_.size() + 2; // + tau_h at t^n and t^{n+1}
      phi.assign(n, TrilinosWrappers::MPI::Vector(owned, relevant, s.get_communicator()));
      phi_old           = phi;
      mesh_cells        = tria.n_global_active_cells();
      steps_since_reset = 0;
      last_time         = s.time();
      last_dt           = 0;
      pas.reinit(owned, relevant, s.get_communicator());
      if (parameters.fct)
        fct_partitioner =
          std::make_shared<Utilities::MPI::Partitioner>(owned, relevant, s.get_communicator());
      mass.clear();
      if (scalar_names_.size() > 2)
        project_shear_stress(s, phi[scalar_names_.size()]);
    }

    template <int dim>
    const TrilinosWrappers::MPI::Vector &
    ActivationTransport<dim>::field(const unsigned int i) const
    {
      if (field_names[i] == "activation_soares")
        return pas;
      return phi[reported[i]];
    }

    /// The L2 projection of the scalar shear stress into the activation space (the weighted
    /// mass matrix, CG; a lumped mass would vanish on the axis for Q2 in the axisymmetric
    /// geometry, where int r N_i dr = 0 for the axis node).
    template <int dim>
    void
    ActivationTransport<dim>::project_shear_stress(const NavierStokes<dim>       &s,
                                                   TrilinosWrappers::MPI::Vector &tau_h) const
    {
      const unsigned int                   degree_u = s.velocity_dof_handler().get_fe().degree;
      const QGauss<dim>                    quadrature(std::max(fe.degree, degree_u) + 1);
      FEValues<dim>                        fs(s.get_mapping(),
                       fe,
                       quadrature,
                       update_values | update_JxW_values | update_quadrature_points);
      FEValues<dim>                        fu(s.get_mapping(),
                       s.velocity_dof_handler().get_fe(),
                       quadrature,
                       update_values | update_gradients);
      const FEValuesExtractors::Vector     velocity(0);
      std::vector<Tensor<1, dim>>          u(quadrature.size());
      std::vector<double>                  tau(quadrature.size());
      TrilinosWrappers::MPI::Vector        integral(owned, s.get_communicator());
      std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
      Vector<double>                       cell_integral(fe.n_dofs_per_cell());
      FullMatrix<double>                   cell_mass(fe.n_dofs_per_cell());
      const bool                           assemble_mass = mass.m() == 0;
      if (assemble_mass)
        mass.reinit(matrix);
      for (const auto &cell : dof.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fs.reinit(cell);
            velocity_at(s, cell, fs.get_quadrature_points(), fu, u, tau);
            cell_integral = 0;
            cell_mass     = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                const Point<dim> &x  = fs.quadrature_point(q);
                const double      dV = fs.JxW(q) * s.volume_weight(x);
                for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
                  {
                    cell_integral(i) += tau[q] * fs.shape_value(i, q) * dV;
                    if (assemble_mass)
                      for (unsigned int j = 0; j < fe.n_dofs_per_cell(); ++j)
                        cell_mass(i, j) += fs.shape_value(i, q) * fs.shape_value(j, q) * dV;
                  }
              }
            cell->get_dof_indices(indices);
            if (assemble_mass)
              constraints.distribute_local_to_global(cell_mass,
                                                     cell_integral,
                                                     indices,
                                                     mass,
                                                     integral);
            else
              constraints.distribute_local_to_global(cell_integral, indices, integral);
          }
      integral.compress(VectorOperation::add);
      if (assemble_mass)
        {
          mass.compress(VectorOperation::add);
          mass_preconditioner.initialize(mass);
        }
      TrilinosWrappers::MPI::Vector solution(owned, s.get_communicator());
      solution = tau_h;
      SolverControl control(200, std::max(1e-12 * integral.l2_norm(), 1e-300));
      SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
      cg.solve(mass, solution, integral, mass_preconditioner);
      constraints.distribute(solution);
      tau_h = solution;
    }

    template <int dim>
    void
    ActivationTransport<dim>::advance(const NavierStokes<dim> &s)
    {
      Timer timer;
      if (s.get_triangulation().n_global_active_cells() != mesh_cells && total_steps == 0)
        {
          // the mesh was refined before the first step (an immersed surface's band): start
          // the still empty fields on it
          const double t0 = last_time;
          initialize(s);
          last_time = t0;
        }
      if (s.get_triangulation().n_global_active_cells() != mesh_cells)
        throw InputError("fluid/hemodynamics/platelet activation: the fluid mesh changed at t = " +
                         std::to_string(s.time()) +
                         " (mesh adaptation); the activation fields are not yet transferred "
                         "between meshes: switch the adaptation off for this scene");
      const double dt = s.time() - last_time;
      if (!(dt > 0))
        return;
      // reset at t = k T: the fields restart from 0 and the history from BDF1
      if (parameters.reset_period > 0 && std::floor(s.time() / parameters.reset_period + 1e-9) >
                                           std::floor(last_time / parameters.reset_period + 1e-9))
        {
          for (std::size_t k = 0; k < scalar_names_.size(); ++k)
            {
              phi[k]     = 0;
              phi_old[k] = 0;
            }
          steps_since_reset = 0;
        }
      const unsigned int n_s = scalar_names_.size();
      const bool         fct = parameters.fct;
      // (the low-order scheme of 'fct' is positive with backward Euler only)
      const bool   bdf2 = !fct && steps_since_reset > 0 && std::abs(dt - last_dt) < 1e-12 * dt;
      const double c0   = bdf2 ? 1.5 / dt : 1. / dt;
      // tau_h at t^{n+1}; its value at t^n is phi[n_s]
      // (only the loading-rate term needs the projected stress)
      if (n_s > 2)
        {
          project_shear_stress(s, phi[n_s + 1]);
          std::swap(phi[n_s], phi[n_s + 1]); // phi[n_s]: t^{n+1}, phi[n_s + 1]: t^n
        }

      const auto       &sc = parameters.soares;
      const QGauss<dim> quadrature(std::max(fe.degree, s.velocity_dof_handler().get_fe().degree) +
                                   1);
      const QGauss<dim - 1>            face_quadrature(fe.degree + 1);
      FEValues<dim>                    fs(s.get_mapping(),
                       fe,
                       quadrature,
                       update_values | update_gradients | update_JxW_values |
                         update_quadrature_points);
      FEValues<dim>                    fu(s.get_mapping(),
                       s.velocity_dof_handler().get_fe(),
                       quadrature,
                       update_values | update_gradients);
      FEFaceValues<dim>                fsf(s.get_mapping(),
                            fe,
                            face_quadrature,
                            update_values | update_JxW_values | update_normal_vectors |
                              update_quadrature_points);
      FEFaceValues<dim>                fuf(s.get_mapping(),
                            s.velocity_dof_handler().get_fe(),
                            face_quadrature,
                            update_values);
      const FEValuesExtractors::Vector velocity(0);
      const unsigned int               nq = quadrature.size(), nd = fe.n_dofs_per_cell();
      std::vector<Tensor<1, dim>>      u(nq), uf(face_quadrature.size());
      std::vector<double>              tau_q(nq);
      // old values per scalar at the quadrature points: phi^n, phi^{n-1}
      std::vector<std::vector<double>> now(n_s + 2, std::vector<double>(nq)),
        before(n_s + 2, std::vector<double>(nq));
      std::vector<Tensor<1, dim>> grad_tau(nq);
      std::vector<double>         source(n_s);
      FullMatrix<double>          cell_matrix(nd, nd), cell_mass(nd, nd);
      Vector<double>              local_old(nd), cell_lumped(nd);
      if (fct)
        {
          fct_element_matrices.resize(2 * nd * nd *
                                      s.get_triangulation().n_locally_owned_active_cells());
          std::fill(fct_element_matrices.begin(), fct_element_matrices.end(), 0.);
          fct_lumped_mass.reinit(fct_partitioner);
        }
      std::size_t                                fct_cell = 0;
      std::vector<Vector<double>>                cell_rhs(n_s, Vector<double>(nd));
      std::vector<types::global_dof_index>       indices(nd);
      std::vector<TrilinosWrappers::MPI::Vector> rhs(
        n_s,
        TrilinosWrappers::MPI::Vector(owned, s.get_communicator()));
      matrix = 0;
      for (const auto &cell : dof.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fs.reinit(cell);
            const auto cell_u = velocity_at(s, cell, fs.get_quadrature_points(), fu, u, tau_q);
            const unsigned int n_read = n_s > 2 ? n_s + 2 : n_s;
            for (unsigned int k = 0; k < n_read; ++k)
              {
                fs.get_function_values(phi[k], now[k]);
                fs.get_function_values(phi_old[k], before[k]);
              }
            if (n_s > 2)
              fs.get_function_gradients(phi[n_s], grad_tau);
            const double h = cell->diameter() / std::sqrt(double(dim)) / fe.degree;
            cell_matrix    = 0;
            cell_mass      = 0;
            for (auto &r : cell_rhs)
              r = 0;
            for (unsigned int q = 0; q < nq; ++q)
              {
                const Point<dim> &x     = fs.quadrature_point(q);
                const double      dV    = fs.JxW(q) * s.volume_weight(x);
                const double      tau   = tau_q[q];
                const double      un    = u[q].norm();
                const double      D     = parameters.diffusivity;
                const double      delta = fct ? 0.
                                              : 1. / std::sqrt(4. * c0 * c0 + 4. * un * un / (h * h) +
                                                          144. * D * D / (h * h * h * h));
                // the explicit sources, from phi extrapolated to t^{n+1}
                const auto extrapolated = [&](const unsigned int k) {
                  return bdf2 ? 2. * now[k][q] - before[k][q] : now[k][q];
                };
                std::fill(source.begin(), source.end(), 0.);
                source[0] = tau;
                if (n_s > 1)
                  {
                    const double psi     = std::max(extrapolated(1), 0.);
                    double       loading = -1;
                    if (n_s > 2)
                      {
                        // the mean loading rate Q / A; the age is at least a step (where
                        // blood enters, both vanish and their noise would rule the ratio)
                        const double age = std::max(extrapolated(2), dt);
                        loading          = std::max(extrapolated(3), 0.) / age;
                        source[2]        = 1.;
                        // D tau / Dt of the projected stress
                        source[3] =
                          std::abs((now[n_s][q] - now[n_s + 1][q]) / dt + u[q] * grad_tau[q]);
                      }
                    source[1] =
                      soares_psi_rate(sc, tau, std::max(extrapolated(0), 0.), psi, loading);
                  }
                if (fct)
                  {
                    // the Galerkin operator and the consistent mass, kept apart
                    for (unsigned int i = 0; i < nd; ++i)
                      {
                        const double w = fs.shape_value(i, q);
                        for (unsigned int j = 0; j < nd; ++j)
                          {
                            cell_matrix(i, j) += ((u[q] * fs.shape_grad(j, q)) * w +
                                                  D * (fs.shape_grad(j, q) * fs.shape_grad(i, q))) *
                                                 dV;
                            cell_mass(i, j) += fs.shape_value(j, q) * w * dV;
                          }
                        for (unsigned int k = 0; k < n_s; ++k)
                          cell_rhs[k](i) += source[k] * w * dV;
                      }
                    continue;
                  }
                for (unsigned int i = 0; i < nd; ++i)
                  {
                    const double w = fs.shape_value(i, q) + delta * (u[q] * fs.shape_grad(i, q));
                    for (unsigned int j = 0; j < nd; ++j)
                      cell_matrix(i, j) +=
                        ((c0 * fs.shape_value(j, q) + u[q] * fs.shape_grad(j, q)) * w +
                         D * (fs.shape_grad(j, q) * fs.shape_grad(i, q))) *
                        dV;
                    for (unsigned int k = 0; k < n_s; ++k)
                      {
                        const double history =
                          bdf2 ? (2. * now[k][q] - 0.5 * before[k][q]) / dt : now[k][q] / dt;
                        cell_rhs[k](i) += (history + source[k]) * w * dV;
                      }
                  }
              }
            // phi = 0 imposed weakly where blood enters: -int_{u.n<0} (u.n) phi v ds
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary() &&
                  std::find(parameters.inflow_boundaries.begin(),
                            parameters.inflow_boundaries.end(),
                            cell->face(f)->boundary_id()) != parameters.inflow_boundaries.end())
                {
                  fsf.reinit(cell, f);
                  fuf.reinit(cell_u, f);
                  fuf[velocity].get_function_values(s.velocity(), uf);
                  for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                    {
                      const double un = uf[q] * fsf.normal_vector(q);
                      if (un >= 0)
                        continue;
                      const double dS = fsf.JxW(q) * s.volume_weight(fsf.quadrature_point(q));
                      for (unsigned int i = 0; i < nd; ++i)
                        for (unsigned int j = 0; j < nd; ++j)
                          cell_matrix(i, j) -=
                            un * fsf.shape_value(j, q) * fsf.shape_value(i, q) * dS;
                    }
                }
            if (fct)
              {
                // discrete upwinding (Kuzmin & Turek 2002), element by element: the smallest
                // symmetric diffusion D^e with zero row sums that leaves no positive
                // off-diagonal entry; with the lumped mass and backward Euler the matrix is
                // then an M-matrix and the fields stay non-negative
                double *const d_e = &fct_element_matrices[2 * nd * nd * fct_cell];
                double *const m_e = d_e + nd * nd;
                for (unsigned int i = 0; i < nd; ++i)
                  for (unsigned int j = i + 1; j < nd; ++j)
                    {
                      const double d = std::max({0., cell_matrix(i, j), cell_matrix(j, i)});
                      d_e[i * nd + j] -= d;
                      d_e[j * nd + i] -= d;
                      d_e[i * nd + i] += d;
                      d_e[j * nd + j] += d;
                    }
                for (unsigned int i = 0; i < nd; ++i)
                  {
                    double lumped = 0;
                    for (unsigned int j = 0; j < nd; ++j)
                      {
                        cell_matrix(i, j) += d_e[i * nd + j];
                        m_e[i * nd + j] = cell_mass(i, j);
                        lumped += cell_mass(i, j);
                      }
                    cell_matrix(i, i) += lumped / dt;
                    cell_lumped(i) = lumped;
                  }
                for (unsigned int k = 0; k < n_s; ++k)
                  {
                    cell->get_dof_values(phi[k], local_old);
                    for (unsigned int i = 0; i < nd; ++i)
                      cell_rhs[k](i) += cell_lumped(i) * local_old(i) / dt;
                  }
                ++fct_cell;
              }
            cell->get_dof_indices(indices);
            constraints.distribute_local_to_global(cell_matrix, indices, matrix);
            for (unsigned int k = 0; k < n_s; ++k)
              constraints.distribute_local_to_global(cell_rhs[k], indices, rhs[k]);
            if (fct)
              constraints.distribute_local_to_global(cell_lumped, indices, fct_lumped_mass);
          }
      matrix.compress(VectorOperation::add);
      if (fct)
        fct_lumped_mass.compress(VectorOperation::add);
      assembly_seconds += timer.wall_time();
      TrilinosWrappers::PreconditionILU ilu;
      ilu.initialize(matrix);
      for (unsigned int k = 0; k < n_s; ++k)
        {
          rhs[k].compress(VectorOperation::add);
          TrilinosWrappers::MPI::Vector solution(owned, s.get_communicator());
          solution = phi[k];
          SolverControl                 control(1000, std::max(1e-10 * rhs[k].l2_norm(), 1e-300));
          TrilinosWrappers::SolverGMRES gmres(control);
          try
            {
              gmres.solve(matrix, solution, rhs[k], ilu);
            }
          catch (const std::exception &)
            {
              throw SolverError("platelet activation: the transport of '" + scalar_names_[k] +
                                "' did not converge at t = " + std::to_string(s.time()) + " (" +
                                std::to_string(control.last_step()) +
                                " GMRES iterations, residual " +
                                std::to_string(control.last_value()) + ")");
            }
          constraints.distribute(solution);
          if (fct)
            correct_low_order(k, solution, dt);
          phi_old[k] = phi[k];
          phi[k]     = solution;
        }
      if (n_s > 1)
        {
          // PAS = psi^beta, clipped to [0, 1] for output only
          TrilinosWrappers::MPI::Vector p(owned, s.get_communicator());
          p = phi[1];
          for (const auto i : owned)
            p[i] = std::min(std::pow(std::max(double(p[i]), 0.), sc.beta), 1.);
          p.compress(VectorOperation::insert);
          pas.reinit(owned, relevant, s.get_communicator());
          pas = p;
        }
      ++steps_since_reset;
      ++total_steps;
      last_dt   = dt;
      last_time = s.time();
      seconds += timer.wall_time();
    }

    /// Linearised flux-corrected transport (Kuzmin 2009) with Zalesak's limiter. The Galerkin
    /// scheme, written in the form of the low-order one, is  M_L du/dt + (K + D) u = s + f
    /// with f = (M_L - M) du/dt + D u. Element by element, f splits into antisymmetric fluxes
    /// between node pairs,  f_ij = m_ij (du_i/dt - du_j/dt) - d_ij (u_i - u_j)  (m_ij, d_ij the
    /// entries of the element's M^e and D^e; d_ij <= 0). They are evaluated with u = u^L, the
    /// low-order solution, and du/dt = (u^n - u^{n-1}) / dt: the last step's rate vanishes in a
    /// steady state, where the low-order rate (u^L - u^n) / dt would leave a mass-matrix
    /// residual (3-13 % in the Poiseuille test). Each flux is scaled by alpha_ij in [0, 1]
    /// so that no node leaves the range of u^L over the cells around it, and
    /// u = u^L + dt M_L^{-1} sum alpha_ij f_ij. (Prelimiting, dropping the fluxes that point
    /// down the gradient of u^L, moved the Poiseuille box integral from -0.6 % to -2.3 %.)
    /// (Scaling a whole element's contribution by one factor, as Loehner et al. 1987 do, was
    /// slightly more accurate on the Poiseuille test, but that factor switches between 0 and 1
    /// with the sign of the element's share at an extremum node however small the share is;
    /// the pair factors vanish with their flux.)
    template <int dim>
    void
    ActivationTransport<dim>::correct_low_order(const unsigned int             k,
                                                TrilinosWrappers::MPI::Vector &u,
                                                const double                   dt)
    {
      using Vec          = LinearAlgebra::distributed::Vector<double>;
      const auto &layout = fct_partitioner;
      Vec         low(layout), upper(layout), lower(layout), plus(layout), minus(layout),
        correction(layout);
      const Vec &lumped = fct_lumped_mass;
      for (const auto i : owned)
        low(i) = u[i];
      low.update_ghost_values();
      const unsigned int                   nd = fe.n_dofs_per_cell();
      std::vector<types::global_dof_index> indices(nd);
      Vector<double>                       ul(nd), un(nd), uo(nd), p_plus(nd), p_minus(nd);
      FullMatrix<double>                   flux(nd, nd);
      for (const auto i : relevant)
        {
          upper(i) = -std::numeric_limits<double>::max();
          lower(i) = std::numeric_limits<double>::max();
        }
      // the fluxes f_ij (i < j; f_ji = -f_ij) of cell number c
      const auto fluxes = [&](const typename DoFHandler<dim>::active_cell_iterator &cell,
                              const std::size_t                                     c) {
        cell->get_dof_indices(indices);
        cell->get_dof_values(low, ul);
        cell->get_dof_values(phi[k], un);
        cell->get_dof_values(phi_old[k], uo);
        const double *d_e = &fct_element_matrices[2 * nd * nd * c], *m_e = d_e + nd * nd;
        for (unsigned int i = 0; i < nd; ++i)
          for (unsigned int j = i + 1; j < nd; ++j)
            {
              flux(i, j) = m_e[i * nd + j] * ((un(i) - uo(i)) - (un(j) - uo(j))) / dt -
                           d_e[i * nd + j] * (ul(i) - ul(j));
            }
      };
      // pass 1: the sums of positive and negative fluxes into each node and the local bounds
      std::size_t c = 0;
      for (const auto &cell : dof.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fluxes(cell, c);
            p_plus  = 0;
            p_minus = 0;
            for (unsigned int i = 0; i < nd; ++i)
              for (unsigned int j = i + 1; j < nd; ++j)
                {
                  const double f = flux(i, j);
                  p_plus(i) += std::max(f, 0.);
                  p_minus(i) += std::min(f, 0.);
                  p_plus(j) += std::max(-f, 0.);
                  p_minus(j) += std::min(-f, 0.);
                }
            constraints.distribute_local_to_global(p_plus, indices, plus);
            constraints.distribute_local_to_global(p_minus, indices, minus);
            const double hi = *std::max_element(ul.begin(), ul.end()),
                         lo = *std::min_element(ul.begin(), ul.end());
            for (const auto i : indices)
              {
                upper(i) = std::max(upper(i), hi);
                lower(i) = std::min(lower(i), lo);
              }
            ++c;
          }
      plus.compress(VectorOperation::add);
      minus.compress(VectorOperation::add);
      upper.compress(VectorOperation::max);
      lower.compress(VectorOperation::min);
      // the nodal factors R+ (into plus) and R- (into minus)
      for (const auto i : owned)
        {
          const double m = lumped(i), q_plus = m * (upper(i) - low(i)) / dt,
                       q_minus = m * (lower(i) - low(i)) / dt;
          plus(i)              = plus(i) > 0 ? std::min(1., q_plus / plus(i)) : 1.;
          minus(i)             = minus(i) < 0 ? std::min(1., q_minus / minus(i)) : 1.;
        }
      plus.update_ghost_values();
      minus.update_ghost_values();
      // a node's factor; a hanging node's fluxes go to its masters, so theirs count
      const auto factor = [&](const Vec &r, const types::global_dof_index i) {
        if (const auto *entries = constraints.get_constraint_entries(i))
          {
            double a = 1;
            for (const auto &e : *entries)
              a = std::min(a, r(e.first));
            return a;
          }
        return r(i);
      };
      // pass 2: each flux scaled by the smaller factor of its two nodes
      c = 0;
      Vector<double> part(nd);
      for (const auto &cell : dof.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fluxes(cell, c);
            part = 0;
            for (unsigned int i = 0; i < nd; ++i)
              for (unsigned int j = i + 1; j < nd; ++j)
                {
                  const double f = flux(i, j);
                  if (f == 0)
                    continue;
                  const double alpha =
                    f > 0 ? std::min(factor(plus, indices[i]), factor(minus, indices[j]))
                          : std::min(factor(minus, indices[i]), factor(plus, indices[j]));
                  part(i) += alpha * f;
                  part(j) -= alpha * f;
                  alpha_sum += alpha;
                  alpha_cells += 1;
                }
            constraints.distribute_local_to_global(part, indices, correction);
            ++c;
          }
      correction.compress(VectorOperation::add);
      for (const auto i : owned)
        if (!constraints.is_constrained(i) && lumped(i) > 0)
          u[i] = low(i) + dt * correction(i) / lumped(i);
      u.compress(VectorOperation::insert);
      constraints.distribute(u);
    }

    template <int dim>
    std::vector<double>
    ActivationTransport<dim>::statistics(const NavierStokes<dim> &s) const
    {
      const std::size_t   n_f = field_names.size(), n_r = parameters.activation_regions.size();
      const QGauss<dim>   quadrature(fe.degree + 1);
      FEValues<dim>       fs(s.get_mapping(),
                       fe,
                       quadrature,
                       update_values | update_JxW_values | update_quadrature_points);
      std::vector<double> values(quadrature.size());
      // per field: total, regions
      std::vector<double> sums(n_f * (1 + n_r), 0.), lo(n_f, 0.), hi(n_f, 0.);
      for (std::size_t f = 0; f < n_f; ++f)
        {
          const auto &v = field(f);
          lo[f]         = std::numeric_limits<double>::max();
          hi[f]         = -std::numeric_limits<double>::max();
          for (const auto i : owned)
            {
              lo[f] = std::min(lo[f], double(v[i]));
              hi[f] = std::max(hi[f], double(v[i]));
            }
        }
      Utilities::MPI::min(lo, s.get_communicator(), lo);
      Utilities::MPI::max(hi, s.get_communicator(), hi);
      for (const auto &cell : dof.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fs.reinit(cell);
            for (std::size_t f = 0; f < n_f; ++f)
              {
                const bool soares = field_names[f] == "activation_soares";
                // PAS = psi^beta at the quadrature points (not the interpolated nodal PAS)
                fs.get_function_values(soares ? phi[1] : field(f), values);
                if (soares)
                  for (double &v : values)
                    v = std::min(std::pow(std::max(v, 0.), parameters.soares.beta), 1.);
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  {
                    const Point<dim> &x  = fs.quadrature_point(q);
                    const double      dV = fs.JxW(q) * s.volume_weight(x);
                    sums[f * (1 + n_r)] += values[q] * dV;
                    for (std::size_t r = 0; r < n_r; ++r)
                      if (parameters.activation_regions[r].contains(x, dim))
                        sums[f * (1 + n_r) + 1 + r] += values[q] * dV;
                  }
              }
          }
      Utilities::MPI::sum(sums, s.get_communicator(), sums);
      std::vector<double> out;
      for (std::size_t f = 0; f < n_f; ++f)
        {
          out.insert(out.end(), sums.begin() + f * (1 + n_r), sums.begin() + (f + 1) * (1 + n_r));
          out.push_back(lo[f]);
          out.push_back(hi[f]);
        }
      return out;
    }

    template class ActivationTransport<2>;
    template class ActivationTransport<3>;
  } // namespace fluid
} // namespace valvefsi
