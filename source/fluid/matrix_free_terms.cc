// Matrix-free right-hand sides of the fluid step (see matrix_free_terms.h). The cell integrals
// are those of the FEValues loops in navier_stokes_explicit.cc (volume terms of the explicit
// momentum right-hand side) and navier_stokes_step.cc (the projection's divergence), evaluated
// by sum factorization (FEEvaluation) with the same Gauss rule and the same mapping, so that
// the two paths agree to rounding.
#include "matrix_free_terms.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/vectorization.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <algorithm>
#include <cmath>

#include <Epetra_FEVector.h>

namespace valvefsi
{
  namespace fluid
  {
    namespace internal
    {
      using namespace dealii;
      using VA                = VectorizedArray<double>;
      using DistributedVector = LinearAlgebra::distributed::Vector<double>;

      namespace
      {
        /// Positions of the locally owned entries of a partitioner in the local storage of
        /// Trilinos vectors with one Epetra map (ghosted or not), found once per map layout.
        struct LocalPositions
        {
          int              length  = -1;
          long long        min_gid = 0, max_gid = 0;
          std::vector<int> lid;
        };
      } // namespace

      template <int dim>
      struct MatrixFreeTerms<dim>::Data
      {
        MatrixFree<dim, double>     matrix_free;
        std::vector<double>         inverse_h, delta_squared;
        DistributedVector           un, unm1, pn, phin, phinm1, rhs_u, rhs_div, rhs_phi;
        std::vector<LocalPositions> positions;

        /// The local positions in @p v of the locally owned indices of @p owned.
        const std::vector<int> &
        local_positions(const TrilinosWrappers::MPI::Vector &v, const IndexSet &owned)
        {
          const Epetra_BlockMap &map = v.trilinos_vector().Map();
          for (const auto &p : positions)
            if (p.length == map.NumMyElements() && p.min_gid == map.MinMyGID64() &&
                p.max_gid == map.MaxMyGID64() && p.lid.size() == owned.n_elements())
              return p.lid;
          LocalPositions p;
          p.length  = map.NumMyElements();
          p.min_gid = map.MinMyGID64();
          p.max_gid = map.MaxMyGID64();
          p.lid.reserve(owned.n_elements());
          for (const auto i : owned)
            {
              const int lid = map.LID(static_cast<long long>(i));
              AssertThrow(lid >= 0, ExcInternalError());
              p.lid.push_back(lid);
            }
          positions.push_back(std::move(p));
          return positions.back().lid;
        }

        void
        import(const TrilinosWrappers::MPI::Vector &src, DistributedVector &dst)
        {
          const IndexSet         &owned  = dst.get_partitioner()->locally_owned_range();
          const std::vector<int> &lid    = local_positions(src, owned);
          const double           *values = src.trilinos_vector()[0];
          for (unsigned int k = 0; k < lid.size(); ++k)
            dst.local_element(k) = values[lid[k]];
          dst.update_ghost_values();
        }

        void
        add_owned(const DistributedVector &src, TrilinosWrappers::MPI::Vector &dst)
        {
          const IndexSet         &owned  = src.get_partitioner()->locally_owned_range();
          const std::vector<int> &lid    = local_positions(dst, owned);
          double                 *values = dst.trilinos_vector()[0];
          for (unsigned int k = 0; k < lid.size(); ++k)
            values[lid[k]] += src.local_element(k);
        }
      };

      template <int dim>
      MatrixFreeTerms<dim>::MatrixFreeTerms(const Mapping<dim>              &mapping,
                                            const DoFHandler<dim>           &dof_u,
                                            const DoFHandler<dim>           &dof_p,
                                            const AffineConstraints<double> &constraints_u,
                                            const AffineConstraints<double> &constraints_p,
                                            const AffineConstraints<double> &constraints_phi,
                                            const unsigned int               velocity_degree)
        : degree(velocity_degree)
        , n_lines_u(constraints_u.n_constraints())
        , n_lines_p(constraints_p.n_constraints())
        , n_lines_phi(constraints_phi.n_constraints())
        , d(std::make_unique<Data>())
      {
        typename MatrixFree<dim, double>::AdditionalData additional;
        additional.tasks_parallel_scheme = MatrixFree<dim, double>::AdditionalData::none;
        additional.mapping_update_flags =
          update_values | update_gradients | update_JxW_values | update_quadrature_points;
        const std::vector<const DoFHandler<dim> *>           dofs        = {&dof_u, &dof_p, &dof_p};
        const std::vector<const AffineConstraints<double> *> constraints = {&constraints_u,
                                                                            &constraints_p,
                                                                            &constraints_phi};
        d->matrix_free.reinit(mapping,
                              dofs,
                              constraints,
                              std::vector<QGauss<1>>{QGauss<1>(degree + 1)},
                              additional);
        for (auto *v : {&d->un, &d->unm1, &d->rhs_u})
          d->matrix_free.initialize_dof_vector(*v, 0);
        for (auto *v : {&d->pn, &d->phin, &d->phinm1, &d->rhs_div})
          d->matrix_free.initialize_dof_vector(*v, 1);
        d->matrix_free.initialize_dof_vector(d->rhs_phi, 2);

        const unsigned int width = VA::size();
        const unsigned int n     = d->matrix_free.n_cell_batches();
        d->inverse_h.assign(n * width, 0.);
        d->delta_squared.assign(n * width, 0.);
        for (unsigned int batch = 0; batch < n; ++batch)
          for (unsigned int lane = 0; lane < d->matrix_free.n_active_entries_per_cell_batch(batch);
               ++lane)
            {
              const auto   cell                  = d->matrix_free.get_cell_iterator(batch, lane, 0);
              const double delta                 = std::pow(cell->measure(), 1. / dim) / degree;
              d->inverse_h[batch * width + lane] = degree / cell->diameter();
              d->delta_squared[batch * width + lane] = delta * delta;
            }
      }

      template <int dim>
      MatrixFreeTerms<dim>::~MatrixFreeTerms() = default;

      template <int dim>
      bool
      MatrixFreeTerms<dim>::matches(const AffineConstraints<double> &constraints_u,
                                    const AffineConstraints<double> &constraints_p,
                                    const AffineConstraints<double> &constraints_phi) const
      {
        return constraints_u.n_constraints() == n_lines_u &&
               constraints_p.n_constraints() == n_lines_p &&
               constraints_phi.n_constraints() == n_lines_phi;
      }

      template <int dim>
      ExplicitMomentumBounds
      MatrixFreeTerms<dim>::add_explicit_momentum_rhs(const TrilinosWrappers::MPI::Vector &u_n,
                                                      const TrilinosWrappers::MPI::Vector &u_nm1,
                                                      const TrilinosWrappers::MPI::Vector &p_n,
                                                      const TrilinosWrappers::MPI::Vector &phi_n,
                                                      const TrilinosWrappers::MPI::Vector &phi_nm1,
                                                      const ExplicitMomentumCoefficients<dim> &k,
                                                      TrilinosWrappers::MPI::Vector           &rhs)
      {
        d->import(u_n, d->un);
        d->import(u_nm1, d->unm1);
        d->import(p_n, d->pn);
        d->import(phi_n, d->phin);
        d->import(phi_nm1, d->phinm1);
        d->rhs_u = 0;

        FEEvaluation<dim, -1, 0, dim, double> v_n(d->matrix_free, 0, 0),
          v_nm1(d->matrix_free, 0, 0);
        FEEvaluation<dim, -1, 0, 1, double> q_p(d->matrix_free, 1, 0), q_phi(d->matrix_free, 1, 0),
          q_phi_old(d->matrix_free, 1, 0);
        const unsigned int     width       = VA::size();
        const bool             smagorinsky = k.smagorinsky_constant > 0;
        const double           c_s2        = k.smagorinsky_constant * k.smagorinsky_constant;
        const bool             forced      = k.body_force != nullptr;
        Vector<double>         force_value(dim);
        ExplicitMomentumBounds bounds;
        for (unsigned int batch = 0; batch < d->matrix_free.n_cell_batches(); ++batch)
          {
            const unsigned int lanes = d->matrix_free.n_active_entries_per_cell_batch(batch);
            v_n.reinit(batch);
            v_nm1.reinit(batch);
            q_p.reinit(batch);
            q_phi.reinit(batch);
            q_phi_old.reinit(batch);
            // plain reads: the vectors hold their constrained (Dirichlet, hanging) values, which
            // read_dof_values would overwrite with the homogeneous constraints
            v_n.read_dof_values_plain(d->un);
            v_nm1.read_dof_values_plain(d->unm1);
            v_n.evaluate(EvaluationFlags::values | EvaluationFlags::gradients);
            v_nm1.evaluate(EvaluationFlags::values | EvaluationFlags::gradients);
            q_p.read_dof_values_plain(d->pn);
            q_phi.read_dof_values_plain(d->phin);
            q_phi_old.read_dof_values_plain(d->phinm1);
            for (auto *q : {&q_p, &q_phi, &q_phi_old})
              q->evaluate(EvaluationFlags::values);
            VA inverse_h, c_delta2;
            for (unsigned int lane = 0; lane < width; ++lane)
              {
                const unsigned int i = batch * width + std::min(lane, lanes - 1);
                inverse_h[lane]      = d->inverse_h[i];
                c_delta2[lane]       = c_s2 * d->delta_squared[i];
              }
            VA cfl = 0., nu_t_max = 0.;
            for (unsigned int q = 0; q < v_n.n_q_points; ++q)
              {
                const Tensor<1, dim, VA> un     = v_n.get_value(q);
                const Tensor<1, dim, VA> unm1   = v_nm1.get_value(q);
                const Tensor<1, dim, VA> u_star = k.e0 * un + k.e1 * unm1;
                const Tensor<2, dim, VA> g_star =
                  k.e0 * v_n.get_gradient(q) + k.e1 * v_nm1.get_gradient(q);
                const VA p_sharp =
                  q_p.get_value(q) + k.b1 * q_phi.get_value(q) + k.b2 * q_phi_old.get_value(q);
                Tensor<1, dim, VA> load = (-k.a1 * un - k.a2 * unm1) / k.dt - g_star * u_star;
                if (forced)
                  {
                    const Point<dim, VA> x = v_n.quadrature_point(q);
                    for (unsigned int lane = 0; lane < lanes; ++lane)
                      {
                        Point<dim> p;
                        for (unsigned int e = 0; e < dim; ++e)
                          p[e] = x[e][lane];
                        k.body_force->vector_value(p, force_value);
                        for (unsigned int e = 0; e < dim; ++e)
                          load[e][lane] += force_value[e];
                      }
                  }
                cfl = std::max(cfl, u_star.norm() * inverse_h);
                Tensor<2, dim, VA> flux;
                if (smagorinsky)
                  {
                    const auto S    = symmetrize(g_star);
                    const VA   nu_t = c_delta2 * std::sqrt(2. * (S * S));
                    nu_t_max        = std::max(nu_t_max, nu_t);
                    flux            = -nu_t * g_star;
                  }
                for (unsigned int e = 0; e < dim; ++e)
                  flux[e][e] += p_sharp;
                v_n.submit_value(load, q);
                v_n.submit_gradient(flux, q);
              }
            v_n.integrate_scatter(EvaluationFlags::values | EvaluationFlags::gradients, d->rhs_u);
            for (unsigned int lane = 0; lane < lanes; ++lane)
              {
                bounds.cfl            = std::max(bounds.cfl, k.dt * cfl[lane]);
                bounds.eddy_viscosity = std::max(bounds.eddy_viscosity, nu_t_max[lane]);
                bounds.diffusion =
                  std::max(bounds.diffusion,
                           k.dt * nu_t_max[lane] * inverse_h[lane] * inverse_h[lane]);
              }
          }
        d->rhs_u.compress(VectorOperation::add);
        d->add_owned(d->rhs_u, rhs);
        return bounds;
      }

      template <int dim>
      void
      MatrixFreeTerms<dim>::add_divergence_rhs(const TrilinosWrappers::MPI::Vector &u,
                                               const double                         c,
                                               TrilinosWrappers::MPI::Vector       &rhs_phi,
                                               TrilinosWrappers::MPI::Vector       &rhs_div)
      {
        d->import(u, d->un);
        d->rhs_div = 0;
        d->rhs_phi = 0;
        FEEvaluation<dim, -1, 0, dim, double> velocity(d->matrix_free, 0, 0);
        FEEvaluation<dim, -1, 0, 1, double>   test_div(d->matrix_free, 1, 0),
          test_phi(d->matrix_free, 2, 0);
        for (unsigned int batch = 0; batch < d->matrix_free.n_cell_batches(); ++batch)
          {
            velocity.reinit(batch);
            test_div.reinit(batch);
            test_phi.reinit(batch);
            velocity.read_dof_values_plain(d->un);
            velocity.evaluate(EvaluationFlags::gradients);
            for (unsigned int q = 0; q < velocity.n_q_points; ++q)
              {
                const VA div = velocity.get_divergence(q);
                test_div.submit_value(div, q);
                test_phi.submit_value(-c * div, q);
              }
            test_div.integrate_scatter(EvaluationFlags::values, d->rhs_div);
            test_phi.integrate_scatter(EvaluationFlags::values, d->rhs_phi);
          }
        d->rhs_div.compress(VectorOperation::add);
        d->rhs_phi.compress(VectorOperation::add);
        d->add_owned(d->rhs_div, rhs_div);
        d->add_owned(d->rhs_phi, rhs_phi);
      }

      template class MatrixFreeTerms<2>;
      template class MatrixFreeTerms<3>;
    } // namespace internal
  }   // namespace fluid
} // namespace valvefsi
