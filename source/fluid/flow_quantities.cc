// Integral quantities of the flow state (forces by the volume-integral form, energy, enstrophy,
// divergence, CFL, errors against exact solutions) and point values.
#include <valvefsi/fluid/navier_stokes.h>
#include <valvefsi/fluid/point_evaluation.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <cmath>
#include <limits>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    template <int dim>
    FlowQuantities<dim>
    NavierStokes<dim>::compute_quantities() const
    {
      TimerOutput::Scope               scope(timer_output, "monitors");
      FlowQuantities<dim>              r;
      const QGauss<dim>                quadrature(parameters.velocity_degree + 2);
      FEValues<dim>                    fe(mapping,
                       fe_u,
                       quadrature,
                       update_values | update_gradients | update_JxW_values |
                         update_quadrature_points);
      FEValues<dim>                    fe_pressure(mapping, fe_p, quadrature, update_values);
      const unsigned int               nq = quadrature.size();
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

      double local[8] =
        {0, 0, 0, 0, 0, 0, 0, 0}; // E, enstrophy, div^2, eu^2, ep^2, ep, vol, |u_ex|^2
      double         umax = 0, cfl = 0, max_error = 0;
      Tensor<1, dim> force;
      if (exact_velocity)
        exact_velocity->set_time(current_time);
      if (exact_pressure)
        exact_pressure->set_time(current_time);
      body_force->set_time(current_time);
      const bool                           have_history = step > 0;
      const bool                           bdf2         = parameters.time.scheme == "bdf2";
      std::vector<types::global_dof_index> cell_dofs(fe_u.n_dofs_per_cell());
      // axisymmetric: integrals over the body of revolution, the hoop parts u_r / r of div u
      // and of the viscous term
      const bool axisymmetric = this->axisymmetric();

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
                const Point<dim> &x   = fe.quadrature_point(q);
                const double      JxW = fe.JxW(q) * volume_weight(x);
                local[0] += 0.5 * u[q].norm_square() * JxW;
                const Tensor<2, dim> W = grad[q] - transpose(grad[q]);
                local[1] += 0.25 * scalar_product(W, W) * JxW; // 1/2 |w|^2
                const double div = trace(grad[q]) + (axisymmetric ? u[q][1] / x[1] : 0.);
                local[2] += div * div * JxW;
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
                          step >= 2 && bdf2 ? (1.5 * u[q] - 2.0 * un1[q] + 0.5 * un2[q]) / dt
                          : have_history    ? (u[q] - un1[q]) / dt
                                            : Tensor<1, dim>();
                        Tensor<1, dim> fq;
                        for (unsigned int k = 0; k < dim; ++k)
                          fq[k] = f[q][k];
                        const Tensor<1, dim> conv = grad[q] * u[q];
                        const Point<dim>    &x    = fe.quadrature_point(q);
                        double               hoop = 0; // nu u_r v_r / r^2 - p v_r / r
                        if (axisymmetric)
                          hoop = (nu * u[q][1] / x[1] - p[q]) * v[q][1] / x[1];
                        F += ((dudt + conv - fq) * v[q] + nu * scalar_product(grad[q], grad_v[q]) -
                              p[q] * div_v[q] + hoop) *
                             fe.JxW(q) * volume_weight(x);
                      }
                    force[d] -= parameters.density * F;
                  }
              }
          }
      Utilities::MPI::sum(ArrayView<const double>(local, 8),
                          communicator,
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
    const PointEvaluation<dim> &
    NavierStokes<dim>::search_for(const std::vector<Point<dim>> &points) const
    {
      // monitors ask for the same few point sets every time: keep their searches (a driver
      // with moving points should hold its own PointEvaluation)
      for (const auto &s : point_searches)
        if (s->is_for(points))
          return *s;
      TimerOutput::Scope scope(timer_output, "monitors: point search");
      if (point_searches.size() >= 8)
        point_searches.erase(point_searches.begin());
      point_searches.push_back(std::make_unique<PointEvaluation<dim>>());
      point_searches.back()->reinit(points, triangulation, mapping);
      return *point_searches.back();
    }

    template <int dim>
    std::vector<Vector<double>>
    NavierStokes<dim>::point_values(const std::vector<Point<dim>> &points) const
    {
      return point_values(search_for(points));
    }

    template <int dim>
    std::vector<Tensor<2, dim>>
    NavierStokes<dim>::velocity_gradients(const std::vector<Point<dim>> &points) const
    {
      const PointEvaluation<dim> &search = search_for(points);
      TimerOutput::Scope          scope(timer_output, "monitors: points");
      const auto g = VectorTools::point_gradients<dim>(search.search(), dof_u, u_n);
      std::vector<Tensor<2, dim>> result(points.size());
      for (unsigned int i = 0; i < result.size(); ++i)
        for (unsigned int c = 0; c < dim; ++c)
          for (unsigned int d = 0; d < dim; ++d)
            result[i][c][d] =
              search.point_found(i) ? g[i][c][d] : std::numeric_limits<double>::quiet_NaN();
      return result;
    }

    template <int dim>
    std::vector<Vector<double>>
    NavierStokes<dim>::point_values(const PointEvaluation<dim> &search) const
    {
      TimerOutput::Scope scope(timer_output, "monitors: points");
      // a point on a cell or partition boundary is found in several cells: the average
      const auto                  u = VectorTools::point_values<dim>(search.search(), dof_u, u_n);
      const auto                  p = VectorTools::point_values<1>(search.search(), dof_p, p_n);
      std::vector<Vector<double>> result(search.points().size(), Vector<double>(dim + 1));
      for (unsigned int i = 0; i < result.size(); ++i)
        {
          if (!search.point_found(i))
            {
              result[i] = std::numeric_limits<double>::quiet_NaN();
              continue;
            }
          for (unsigned int d = 0; d < dim; ++d)
            result[i][d] = u[i][d];
          result[i][dim] = parameters.density * p[i];
        }
      return result;
    }

#define VALVEFSI_INSTANTIATE(dim)                                                     \
  template FlowQuantities<dim>         NavierStokes<dim>::compute_quantities() const; \
  template std::vector<Vector<double>> NavierStokes<dim>::point_values(               \
    const std::vector<Point<dim>> &) const;                                           \
  template std::vector<Vector<double>> NavierStokes<dim>::point_values(               \
    const PointEvaluation<dim> &) const;                                              \
  template std::vector<Tensor<2, dim>> NavierStokes<dim>::velocity_gradients(         \
    const std::vector<Point<dim>> &) const;                                           \
  template const PointEvaluation<dim> &NavierStokes<dim>::search_for(                 \
    const std::vector<Point<dim>> &) const;
    VALVEFSI_INSTANTIATE(2)
    VALVEFSI_INSTANTIATE(3)
#undef VALVEFSI_INSTANTIATE
  } // namespace fluid
} // namespace valvefsi
