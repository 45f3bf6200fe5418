// Geometric multigrid for the pressure Poisson problem of the projection step; internal to the
// fluid module. Used for 'fluid/linear solvers/pressure preconditioner = multigrid': a V-cycle
// over the levels of the p4est mesh (local smoothing on adaptive meshes) with matrix-free
// Laplace operators (sum factorization, the fluid's cached mapping on every level), Chebyshev
// smoothing around the inverse diagonal, and a coarse level solved by CG with Jacobi. It
// preconditions a CG on the assembled matrix of the finest level, so that the iterates and the
// residual check are those of the AMG path; only the preconditioner differs.
#ifndef valvefsi_fluid_pressure_multigrid_h
#define valvefsi_fluid_pressure_multigrid_h

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <set>

namespace valvefsi
{
  namespace fluid
  {
    namespace internal
    {
      template <int dim>
      class PressureMultigrid
      {
      public:
        /// Builds the hierarchy on the levels of @p dof (which must have its multigrid DoFs
        /// distributed). The pressure increment vanishes on the @p dirichlet boundaries; with
        /// none the problem is singular (constants) and this preconditioner keeps its input
        /// and output free of the constant. @p fine_matrix is the assembled operator on the
        /// active mesh with @p constraints (its constrained rows are diagonal: they get a
        /// Jacobi step).
        PressureMultigrid(const dealii::Mapping<dim>                   &mapping,
                          const dealii::DoFHandler<dim>                &dof,
                          const dealii::AffineConstraints<double>      &constraints,
                          const std::set<dealii::types::boundary_id>   &dirichlet,
                          const dealii::TrilinosWrappers::SparseMatrix &fine_matrix,
                          unsigned int                                  smoother_degree);
        ~PressureMultigrid();

        /// One V-cycle: dst = P^-1 src (locally owned vectors of the active mesh).
        void
        vmult(dealii::TrilinosWrappers::MPI::Vector       &dst,
              const dealii::TrilinosWrappers::MPI::Vector &src) const;

        /// Singular problems: removes the constant from @p rhs (the mean over the
        /// unconstrained DoFs), so that the system is consistent. No-op otherwise.
        void
        make_consistent(dealii::TrilinosWrappers::MPI::Vector &rhs) const;

        bool
        singular() const;

        unsigned int
        n_levels() const;

        /// Size of the coarse level and the CG iterations of its last solve.
        dealii::types::global_dof_index
        n_coarse_dofs() const;

      private:
        // the level operators, transfer, smoothers and vectors (pressure_multigrid.cc: the
        // multigrid and matrix-free headers stay out of the rest of the fluid module)
        struct Data;
        std::unique_ptr<Data> d;
      };
    } // namespace internal
  }   // namespace fluid
} // namespace valvefsi

#endif
