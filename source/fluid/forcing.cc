// The volume forcing term: (f, v) on the right-hand side of the momentum step.
#include <valvefsi/fluid/forcing.h>
#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    template <int dim>
    VolumeForcing<dim>::VolumeForcing(Function<dim> &force)
      : force(force)
    {
      AssertThrow(force.n_components == dim,
                  ExcMessage("VolumeForcing: the force needs dim components"));
    }

    template <int dim>
    void
    VolumeForcing<dim>::add_to_momentum(const NavierStokes<dim> &solver,
                                        const StepContext       &context,
                                        TrilinosWrappers::SparseMatrix &,
                                        TrilinosWrappers::MPI::Vector &rhs)
    {
      const auto                          &dof = solver.velocity_dof_handler();
      const auto                          &fe  = dof.get_fe();
      const QGauss<dim>                    quadrature(fe.degree + 1);
      FEValues<dim>                        values(solver.get_mapping(),
                           fe,
                           quadrature,
                           update_values | update_JxW_values | update_quadrature_points);
      const unsigned int                   n = fe.n_dofs_per_cell();
      Vector<double>                       cell_rhs(n);
      std::vector<Vector<double>>          f(quadrature.size(), Vector<double>(dim));
      std::vector<types::global_dof_index> dofs(n);
      force.set_time(context.time);
      for (const auto &cell : dof.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            values.reinit(cell);
            force.vector_value_list(values.get_quadrature_points(), f);
            cell_rhs = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              for (unsigned int i = 0; i < n; ++i)
                {
                  const unsigned int c = fe.system_to_component_index(i).first;
                  cell_rhs(i) += f[q][c] * values.shape_value(i, q) * values.JxW(q) *
                                 solver.volume_weight(values.quadrature_point(q));
                }
            cell->get_dof_indices(dofs);
            solver.velocity_constraints().distribute_local_to_global(cell_rhs, dofs, rhs);
          }
    }

    template class VolumeForcing<2>;
    template class VolumeForcing<3>;
  } // namespace fluid
} // namespace valvefsi
