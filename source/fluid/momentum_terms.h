// Pieces of the momentum step shared by the implicit (navier_stokes_step.cc) and the explicit
// (navier_stokes_explicit.cc) assemblies; internal to the fluid module.
#ifndef valvefsi_fluid_momentum_terms_h
#define valvefsi_fluid_momentum_terms_h

#include <valvefsi/fluid/dynamic_smagorinsky.h>
#include <valvefsi/fluid/fluid_parameters.h>
#include <valvefsi/fluid/shear_stress.h>

#include <deal.II/base/tensor.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace valvefsi
{
  namespace fluid
  {
    namespace internal
    {
      /// The open boundaries: traction-free and prescribed-pressure ids.
      inline std::set<dealii::types::boundary_id>
      open_boundary_ids(const FluidParameters &parameters)
      {
        std::set<dealii::types::boundary_id> open(parameters.boundaries.traction_free.begin(),
                                                  parameters.boundaries.traction_free.end());
        for (const auto &v : parameters.boundaries.pressure)
          open.insert(v.ids.begin(), v.ids.end());
        return open;
      }

      /// The velocity component of each shape function of @p fe (FE_Q^dim is primitive) and,
      /// per component, its shape functions.
      template <int dim>
      void
      component_tables(const dealii::FiniteElement<dim>       &fe,
                       std::vector<unsigned int>              &component,
                       std::vector<std::vector<unsigned int>> &same_component)
      {
        const unsigned int n = fe.n_dofs_per_cell();
        component.resize(n);
        same_component.assign(dim, {});
        for (unsigned int k = 0; k < n; ++k)
          {
            component[k] = fe.system_to_component_index(k).first;
            same_component[component[k]].push_back(k);
          }
      }

      /// Adds @p factor (div phi_i)(div phi_j) at quadrature point @p q to @p cell_matrix (all
      /// components; div u = du_r/dr + u_r/r + du_z/dz in the axisymmetric geometry), with
      /// @p divergence as scratch of the cell's size.
      template <int dim>
      void
      add_grad_div(const dealii::FEValues<dim>     &fe,
                   const unsigned int               q,
                   const std::vector<unsigned int> &component,
                   const bool                       axisymmetric,
                   const double                     factor,
                   std::vector<double>             &divergence,
                   dealii::FullMatrix<double>      &cell_matrix)
      {
        const unsigned int n     = component.size();
        const double       inv_r = axisymmetric ? 1. / fe.quadrature_point(q)[1] : 0.;
        for (unsigned int k = 0; k < n; ++k)
          divergence[k] = fe.shape_grad(k, q)[component[k]] +
                          (axisymmetric && component[k] == 1 ? fe.shape_value(k, q) * inv_r : 0.);
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int j = 0; j < n; ++j)
            cell_matrix(i, j) += factor * divergence[i] * divergence[j];
      }

      /**
       * (C_s Delta)^2 of the cell @p fe was reinitialized for, Delta = volume^(1/dim) / degree:
       * with the constant of 'smagorinsky', or for 'dynamic smagorinsky' the Germano-Lilly
       * coefficient (cell-mean test filter, at most the constant squared) of the extrapolated
       * velocity u* = e0 u^n + e1 u^{n-1} at the quadrature points.
       */
      template <int dim>
      double
      subgrid_length_squared(const FluidParameters                     &parameters,
                             const dealii::FEValues<dim>               &fe,
                             const double                               cell_measure,
                             const std::vector<dealii::Tensor<1, dim>> &un,
                             const std::vector<dealii::Tensor<1, dim>> &unm1,
                             const std::vector<dealii::Tensor<2, dim>> &grad_n,
                             const std::vector<dealii::Tensor<2, dim>> &grad_nm1,
                             const double                               e0,
                             const double                               e1)
      {
        const unsigned int degree       = parameters.velocity_degree;
        const double       c_s          = parameters.turbulence.smagorinsky_constant;
        const bool         axisymmetric = dim == 2 && parameters.axisymmetric();
        const double       delta        = std::pow(cell_measure, 1. / dim) / degree;
        if (parameters.turbulence.model != "dynamic smagorinsky")
          return (c_s * delta) * (c_s * delta);
        const unsigned int                nq = fe.n_quadrature_points;
        std::vector<dealii::Tensor<1, 3>> u_dyn(nq);
        std::vector<dealii::Tensor<2, 3>> S_dyn(nq);
        std::vector<double>               w_dyn(nq);
        for (unsigned int q = 0; q < nq; ++q)
          {
            const dealii::Point<dim> &x = fe.quadrature_point(q);
            const auto                u = e0 * un[q] + e1 * unm1[q];
            const auto                g = e0 * grad_n[q] + e1 * grad_nm1[q];
            const auto g3 = gradient_3d(g, x, dim == 2 ? u[dim - 1] : 0., axisymmetric);
            for (unsigned int d = 0; d < dim; ++d)
              u_dyn[q][d] = u[d];
            S_dyn[q] = 0.5 * (g3 + transpose(g3));
            w_dyn[q] = fe.JxW(q) * (axisymmetric ? 2. * M_PI * std::max(x[1], 0.) : 1.);
          }
        return germano_lilly_coefficient(u_dyn, S_dyn, w_dyn, delta, degree, c_s * c_s) * delta *
               delta;
      }
    } // namespace internal
  }   // namespace fluid
} // namespace valvefsi

#endif
