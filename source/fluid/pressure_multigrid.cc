// Geometric multigrid for the pressure Poisson problem (see pressure_multigrid.h).
//
// The hierarchy follows deal.II's step-37 and ExaDG's Poisson solver: on every level a
// matrix-free Laplace operator (Q1, 2 Gauss points per direction, MatrixFree with the level's
// Dirichlet and periodicity constraints), the matrix-free transfer between levels (local
// smoothing: refinement edges are handled by the interface operators), and a Chebyshev
// smoother of the Jacobi-preconditioned operator that damps the upper part of the spectrum
// (smoothing range 15, eigenvalue estimate by 12 CG steps; by 40 steps of power iteration on
// levels of fewer than 1000 free DoFs). The coarse level gets one V-cycle
// of Trilinos ML on its assembled matrix, so that the whole V-cycle is a fixed symmetric
// operator for the outer CG.
#include "pressure_multigrid.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/matrix_free/operators.h>
#include <deal.II/multigrid/mg_base.h>
#include <deal.II/multigrid/mg_constrained_dofs.h>
#include <deal.II/multigrid/mg_matrix.h>
#include <deal.II/multigrid/mg_smoother.h>
#include <deal.II/multigrid/mg_tools.h>
#include <deal.II/multigrid/mg_transfer_matrix_free.h>
#include <deal.II/multigrid/multigrid.h>

#include <stdexcept>
#include <string>

namespace valvefsi
{
  namespace fluid
  {
    namespace internal
    {
      using namespace dealii;
      using LevelVector = LinearAlgebra::distributed::Vector<double>;

      namespace
      {
        template <int dim>
        using LevelOperator = MatrixFreeOperators::LaplaceOperator<dim, 1, 2, 1, LevelVector>;

        /// Entries of @p v at the positions where @p mask is set: their global sum.
        double
        masked_sum(const LevelVector &v, const std::vector<bool> &mask, const MPI_Comm comm)
        {
          double sum = 0;
          for (unsigned int k = 0; k < mask.size(); ++k)
            if (mask[k])
              sum += v.local_element(k);
          return Utilities::MPI::sum(sum, comm);
        }

        /// Subtracts the mean over the masked entries from those entries.
        void
        remove_mean(LevelVector &v, const std::vector<bool> &mask, const double count)
        {
          const double mean = masked_sum(v, mask, v.get_mpi_communicator()) / count;
          for (unsigned int k = 0; k < mask.size(); ++k)
            if (mask[k])
              v.local_element(k) -= mean;
        }

        /// The coarse level: one V-cycle of Trilinos ML on the level's assembled matrix (a
        /// fixed linear operator, so that the outer CG sees a symmetric preconditioner). On a
        /// singular level the matrix is shifted by a small multiple of the mass matrix for ML,
        /// and the right-hand side and the correction are kept free of the constant.
        class CoarseSolver : public MGCoarseGridBase<LevelVector>
        {
        public:
          CoarseSolver(const TrilinosWrappers::SparseMatrix &matrix,
                       std::vector<bool>                     free,
                       const bool                            singular,
                       const MPI_Comm                        communicator)
            : free(std::move(free))
            , singular(singular)
          {
            double n = 0;
            for (const bool f : this->free)
              n += f ? 1 : 0;
            count = Utilities::MPI::sum(n, communicator);
            TrilinosWrappers::PreconditionAMG::AdditionalData amg;
            amg.elliptic              = true;
            amg.smoother_sweeps       = 2;
            amg.aggregation_threshold = 0.02;
            this->amg.initialize(matrix, amg);
          }

          void
          operator()(const unsigned int, LevelVector &dst, const LevelVector &src) const override
          {
            if (!singular)
              {
                amg.vmult(dst, src);
                return;
              }
            rhs = src;
            remove_mean(rhs, free, count);
            amg.vmult(dst, rhs);
            remove_mean(dst, free, count);
          }

        private:
          std::vector<bool>                 free;
          bool                              singular;
          double                            count = 0;
          TrilinosWrappers::PreconditionAMG amg;
          mutable LevelVector               rhs;
        };

        /// The matrix-free transfer with periodicity: deal.II's MGTransferMatrixFree knows the
        /// Dirichlet and refinement-edge DoFs but not the periodic level constraints of
        /// MGConstrainedDoFs. The level operators see a vector only at the master DoFs (their
        /// results vanish at the slaves), so before the geometric transfer reads a level
        /// vector its slaves get their masters' values, and after it writes residuals the
        /// slaves' entries are moved to their masters: prolongation P C and restriction
        /// C^T P^T, with C the periodic constraints of the coarse level.
        template <int dim>
        class PeriodicTransfer : public MGTransferMatrixFree<dim, double>
        {
        public:
          using Base = MGTransferMatrixFree<dim, double>;
          using Base::copy_from_mg;
          using Base::copy_to_mg;

          /// The periodic lines of each level: owned slave, (master, weight) pairs, and the
          /// partitioner that holds the masters of the owned slaves as ghosts.
          struct Lines
          {
            std::vector<types::global_dof_index>                                 slaves;
            std::vector<std::vector<std::pair<types::global_dof_index, double>>> masters;
            std::shared_ptr<const Utilities::MPI::Partitioner>                   partitioner;
            mutable LevelVector                                                  work;
          };

          void
          set_periodic_lines(const DoFHandler<dim> &dof, const MGConstrainedDoFs &constrained)
          {
            const unsigned int n_levels = dof.get_triangulation().n_global_levels();
            lines.resize(0, n_levels - 1);
            periodic = false;
            for (unsigned int level = 0; level < n_levels; ++level)
              {
                const auto     &c     = constrained.get_level_constraints(level);
                const IndexSet &owned = dof.locally_owned_mg_dofs(level);
                IndexSet        ghosts(owned.size());
                Lines          &l = lines[level];
                for (const auto &line : c.get_lines())
                  if (owned.is_element(line.index) && !line.entries.empty())
                    {
                      l.slaves.push_back(line.index);
                      l.masters.emplace_back(line.entries.begin(), line.entries.end());
                      for (const auto &[m, w] : line.entries)
                        if (!owned.is_element(m))
                          ghosts.add_index(m);
                    }
                periodic =
                  periodic || Utilities::MPI::max(l.slaves.size(), dof.get_communicator()) > 0;
                l.partitioner =
                  std::make_shared<Utilities::MPI::Partitioner>(owned,
                                                                ghosts,
                                                                dof.get_communicator());
                l.work.reinit(l.partitioner);
              }
          }

          void
          prolongate(const unsigned int to_level,
                     LevelVector       &dst,
                     const LevelVector &src) const override
          {
            dst = 0;
            prolongate_and_add(to_level, dst, src);
          }

          void
          prolongate_and_add(const unsigned int to_level,
                             LevelVector       &dst,
                             const LevelVector &src) const override
          {
            if (!periodic)
              return Base::prolongate_and_add(to_level, dst, src);
            coarse = src;
            distribute(to_level - 1, coarse);
            Base::prolongate_and_add(to_level, dst, coarse);
          }

          void
          restrict_and_add(const unsigned int from_level,
                           LevelVector       &dst,
                           const LevelVector &src) const override
          {
            if (!periodic)
              return Base::restrict_and_add(from_level, dst, src);
            fine = src;
            zero_slaves(from_level, fine);
            coarse.reinit(dst);
            Base::restrict_and_add(from_level, coarse, fine);
            condense(from_level - 1, coarse);
            dst += coarse;
          }

          /// The active vector onto the levels: its entries at the level slaves go to their
          /// masters (the active and the level constraints may choose opposite sides).
          void
          copy_to_mg(const DoFHandler<dim>      &dof,
                     MGLevelObject<LevelVector> &dst,
                     const LevelVector          &src) const
          {
            Base::copy_to_mg(dof, dst, src);
            if (periodic)
              for (unsigned int level = dst.min_level(); level <= dst.max_level(); ++level)
                condense(level, dst[level]);
          }

          /// The level solutions onto the active vector: the level slaves take their
          /// masters' values first.
          void
          copy_from_mg(const DoFHandler<dim>            &dof,
                       LevelVector                      &dst,
                       const MGLevelObject<LevelVector> &src) const
          {
            if (!periodic)
              return Base::copy_from_mg(dof, dst, src);
            solution.resize(src.min_level(), src.max_level());
            for (unsigned int level = src.min_level(); level <= src.max_level(); ++level)
              {
                solution[level] = src[level];
                distribute(level, solution[level]);
              }
            Base::copy_from_mg(dof, dst, solution);
          }

        private:
          void
          zero_slaves(const unsigned int level, LevelVector &v) const
          {
            for (const auto s : lines[level].slaves)
              v(s) = 0;
          }

          /// v(slave) = sum of weight v(master)
          void
          distribute(const unsigned int level, LevelVector &v) const
          {
            const Lines &l = lines[level];
            for (unsigned int k = 0; k < l.partitioner->locally_owned_size(); ++k)
              l.work.local_element(k) = v.local_element(k);
            l.work.update_ghost_values();
            for (unsigned int j = 0; j < l.slaves.size(); ++j)
              {
                double value = 0;
                for (const auto &[m, w] : l.masters[j])
                  value += w * l.work(m);
                v(l.slaves[j]) = value;
              }
          }

          /// v(master) += weight v(slave), v(slave) = 0
          void
          condense(const unsigned int level, LevelVector &v) const
          {
            const Lines &l = lines[level];
            l.work         = 0;
            for (unsigned int j = 0; j < l.slaves.size(); ++j)
              {
                const double value = v(l.slaves[j]);
                for (const auto &[m, w] : l.masters[j])
                  l.work(m) += w * value;
                v(l.slaves[j]) = 0;
              }
            l.work.compress(VectorOperation::add);
            for (unsigned int k = 0; k < l.partitioner->locally_owned_size(); ++k)
              v.local_element(k) += l.work.local_element(k);
          }

          MGLevelObject<Lines>               lines;
          bool                               periodic = false;
          mutable LevelVector                coarse, fine;
          mutable MGLevelObject<LevelVector> solution;
        };

        /// The Laplace matrix (+ shift times the mass matrix) of level 0 with its Dirichlet
        /// and periodicity constraints, Gauss rule of 2 points per direction as the level
        /// operators.
        template <int dim>
        void
        assemble_coarse_matrix(const Mapping<dim>              &mapping,
                               const DoFHandler<dim>           &dof,
                               const AffineConstraints<double> &constraints,
                               const double                     shift,
                               TrilinosWrappers::SparseMatrix  &matrix)
        {
          const MPI_Comm         communicator = dof.get_communicator();
          const IndexSet        &owned        = dof.locally_owned_mg_dofs(0);
          const IndexSet         relevant = DoFTools::extract_locally_relevant_level_dofs(dof, 0);
          DynamicSparsityPattern dsp(relevant);
          MGTools::make_sparsity_pattern(dof, dsp, 0, constraints, false);
          SparsityTools::distribute_sparsity_pattern(dsp, owned, communicator, relevant);
          matrix.reinit(owned, owned, dsp, communicator);

          const QGauss<dim>                    quadrature(2);
          FEValues<dim>                        fe(mapping,
                           dof.get_fe(),
                           quadrature,
                           update_values | update_gradients | update_JxW_values);
          const unsigned int                   n = dof.get_fe().n_dofs_per_cell();
          FullMatrix<double>                   local(n, n);
          std::vector<types::global_dof_index> dofs(n);
          for (const auto &cell : dof.mg_cell_iterators_on_level(0))
            if (cell->is_locally_owned_on_level())
              {
                fe.reinit(cell);
                local = 0;
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  for (unsigned int i = 0; i < n; ++i)
                    for (unsigned int j = 0; j < n; ++j)
                      local(i, j) += (fe.shape_grad(i, q) * fe.shape_grad(j, q) +
                                      shift * fe.shape_value(i, q) * fe.shape_value(j, q)) *
                                     fe.JxW(q);
                cell->get_mg_dof_indices(dofs);
                constraints.distribute_local_to_global(local, dofs, matrix);
              }
          matrix.compress(VectorOperation::add);
        }
      } // namespace

      template <int dim>
      struct PressureMultigrid<dim>::Data
      {
        using Operator  = LevelOperator<dim>;
        using Smoother  = PreconditionChebyshev<Operator, LevelVector>;
        using Transfer  = PeriodicTransfer<dim>;
        using Interface = MatrixFreeOperators::MGInterfaceOperator<Operator>;

        MPI_Comm                                                    communicator;
        bool                                                        is_singular = false;
        MGConstrainedDoFs                                           mg_constrained;
        MGLevelObject<Operator>                                     operators;
        MGLevelObject<Interface>                                    interfaces;
        Transfer                                                    transfer;
        MGSmootherPrecondition<Operator, Smoother, LevelVector>     smoother;
        TrilinosWrappers::SparseMatrix                              coarse_matrix;
        std::unique_ptr<CoarseSolver>                               coarse;
        mg::Matrix<LevelVector>                                     mg_matrix, mg_interface;
        std::unique_ptr<Multigrid<LevelVector>>                     multigrid;
        std::unique_ptr<PreconditionMG<dim, LevelVector, Transfer>> preconditioner;
        const DoFHandler<dim>                                      *dof = nullptr;

        // the active mesh: local positions of the constrained DoFs and their inverse
        // diagonal, the mask of the unconstrained ones and their global number
        std::vector<unsigned int> constrained_local;
        std::vector<double>       constrained_inverse_diagonal;
        std::vector<bool>         unconstrained;
        double                    n_unconstrained = 0;
        types::global_dof_index   first_owned     = 0;
        mutable LevelVector       src, dst;
      };

      template <int dim>
      PressureMultigrid<dim>::PressureMultigrid(const Mapping<dim>                   &mapping,
                                                const DoFHandler<dim>                &dof,
                                                const AffineConstraints<double>      &constraints,
                                                const std::set<types::boundary_id>   &dirichlet,
                                                const TrilinosWrappers::SparseMatrix &fine_matrix,
                                                const unsigned int smoother_degree)
        : d(std::make_unique<Data>())
      {
        AssertThrow(dof.get_fe().degree == 1,
                    ExcMessage("the pressure multigrid is implemented for linear pressure "
                               "elements (velocity degree 2)"));
        d->communicator             = dof.get_communicator();
        d->dof                      = &dof;
        d->is_singular              = dirichlet.empty();
        const unsigned int n_levels = dof.get_triangulation().n_global_levels();

        d->mg_constrained.initialize(dof);
        if (!dirichlet.empty())
          d->mg_constrained.make_zero_boundary_constraints(dof, dirichlet);

        d->operators.resize(0, n_levels - 1);
        std::vector<bool>                    coarse_free;
        std::vector<types::global_dof_index> level_free(n_levels, 0);
        for (unsigned int level = 0; level < n_levels; ++level)
          {
            const IndexSet relevant = DoFTools::extract_locally_relevant_level_dofs(dof, level);
            AffineConstraints<double> level_constraints;
            level_constraints.reinit(relevant);
            if (d->mg_constrained.have_boundary_indices())
              level_constraints.add_lines(d->mg_constrained.get_boundary_indices(level));
            level_constraints.merge(d->mg_constrained.get_level_constraints(level),
                                    AffineConstraints<double>::left_object_wins);
            level_constraints.close();
            {
              types::global_dof_index n_free = 0;
              for (const auto i : dof.locally_owned_mg_dofs(level))
                n_free += level_constraints.is_constrained(i) ? 0 : 1;
              level_free[level] = Utilities::MPI::sum(n_free, d->communicator);
            }

            typename MatrixFree<dim, double>::AdditionalData additional;
            additional.tasks_parallel_scheme = MatrixFree<dim, double>::AdditionalData::none;
            additional.mapping_update_flags  = update_gradients | update_JxW_values;
            additional.mg_level              = level;
            auto data                        = std::make_shared<MatrixFree<dim, double>>();
            data->reinit(mapping, dof, level_constraints, QGauss<1>(2), additional);
            d->operators[level].initialize(data, d->mg_constrained, level);
            d->operators[level].compute_diagonal();
            if (level == 0)
              {
                // which owned DoFs of the coarse level are free, and its matrix
                const IndexSet &owned = dof.locally_owned_mg_dofs(0);
                coarse_free.assign(owned.n_elements(), true);
                unsigned int k = 0;
                for (const auto i : owned)
                  coarse_free[k++] = !level_constraints.is_constrained(i);
                // singular: a shift of 1e-4 (pi / diameter)^2, about 1e-4 of the smallest
                // nonzero eigenvalue, makes the matrix definite for ML
                const double diameter = GridTools::diameter(dof.get_triangulation());
                const double shift =
                  d->is_singular ? 1e-4 * numbers::PI * numbers::PI / (diameter * diameter) : 0.;
                assemble_coarse_matrix(mapping, dof, level_constraints, shift, d->coarse_matrix);
              }
          }

        d->transfer.initialize_constraints(d->mg_constrained);
        d->transfer.build(dof);
        d->transfer.set_periodic_lines(dof, d->mg_constrained);

        MGLevelObject<typename Data::Smoother::AdditionalData> smoother_data(0, n_levels - 1);
        for (unsigned int level = 0; level < n_levels; ++level)
          {
            smoother_data[level].smoothing_range     = 15.;
            smoother_data[level].degree              = smoother_degree;
            smoother_data[level].eig_cg_n_iterations = 12;
            // on a level with few free DoFs the Lanczos (CG) estimate can converge exactly
            // within its 12 steps and then break down on the part of its start vector in the
            // operator's null space (periodic slaves, the constant of a singular level): NaN
            // (a fully periodic box of one coarse cell on one rank). Power iteration cannot
            // break down, and on such a level 40 of its steps cost nothing.
            if (level_free[level] < 1000)
              {
                smoother_data[level].eigenvalue_algorithm =
                  Data::Smoother::AdditionalData::EigenvalueAlgorithm::power_iteration;
                smoother_data[level].eig_cg_n_iterations = 40;
              }
            smoother_data[level].preconditioner = d->operators[level].get_matrix_diagonal_inverse();
          }
        d->smoother.initialize(d->operators, smoother_data);

        d->coarse = std::make_unique<CoarseSolver>(d->coarse_matrix,
                                                   std::move(coarse_free),
                                                   d->is_singular,
                                                   d->communicator);

        d->mg_matrix.initialize(d->operators);
        d->interfaces.resize(0, n_levels - 1);
        for (unsigned int level = 0; level < n_levels; ++level)
          d->interfaces[level].initialize(d->operators[level]);
        d->mg_interface.initialize(d->interfaces);
        d->multigrid = std::make_unique<Multigrid<LevelVector>>(d->mg_matrix,
                                                                *d->coarse,
                                                                d->transfer,
                                                                d->smoother,
                                                                d->smoother);
        d->multigrid->set_edge_matrices(d->mg_interface, d->mg_interface);
        d->preconditioner =
          std::make_unique<PreconditionMG<dim, LevelVector, typename Data::Transfer>>(dof,
                                                                                      *d->multigrid,
                                                                                      d->transfer);

        // the active mesh
        const IndexSet &owned = dof.locally_owned_dofs();
        AssertThrow(owned.is_contiguous(), ExcInternalError());
        d->first_owned = owned.n_elements() > 0 ? *owned.begin() : 0;
        d->unconstrained.assign(owned.n_elements(), true);
        unsigned int k = 0;
        for (const auto i : owned)
          {
            if (constraints.is_constrained(i))
              {
                d->unconstrained[k] = false;
                d->constrained_local.push_back(k);
                const double diagonal = fine_matrix.diag_element(i);
                d->constrained_inverse_diagonal.push_back(diagonal != 0 ? 1. / diagonal : 1.);
              }
            ++k;
          }
        double n_free = 0;
        for (const bool u : d->unconstrained)
          n_free += u ? 1 : 0;
        d->n_unconstrained = Utilities::MPI::sum(n_free, d->communicator);
        d->src.reinit(owned, d->communicator);
        d->dst.reinit(owned, d->communicator);
      }

      template <int dim>
      PressureMultigrid<dim>::~PressureMultigrid() = default;

      template <int dim>
      void
      PressureMultigrid<dim>::vmult(TrilinosWrappers::MPI::Vector       &dst,
                                    const TrilinosWrappers::MPI::Vector &src) const
      {
        const unsigned int n = d->unconstrained.size();
        AssertThrow(static_cast<unsigned int>(src.trilinos_vector().MyLength()) == n &&
                      static_cast<unsigned int>(dst.trilinos_vector().MyLength()) == n,
                    ExcInternalError());
        const double *in  = src.trilinos_vector()[0];
        double       *out = dst.trilinos_vector()[0];
        for (unsigned int k = 0; k < n; ++k)
          d->src.local_element(k) = d->unconstrained[k] ? in[k] : 0.;
        if (d->is_singular)
          remove_mean(d->src, d->unconstrained, d->n_unconstrained);
        d->preconditioner->vmult(d->dst, d->src);
        if (d->is_singular)
          remove_mean(d->dst, d->unconstrained, d->n_unconstrained);
        for (unsigned int k = 0; k < n; ++k)
          out[k] = d->unconstrained[k] ? d->dst.local_element(k) : 0.;
        for (unsigned int j = 0; j < d->constrained_local.size(); ++j)
          out[d->constrained_local[j]] =
            in[d->constrained_local[j]] * d->constrained_inverse_diagonal[j];
      }

      template <int dim>
      void
      PressureMultigrid<dim>::make_consistent(TrilinosWrappers::MPI::Vector &rhs) const
      {
        if (!d->is_singular)
          return;
        const unsigned int n   = d->unconstrained.size();
        double            *v   = rhs.trilinos_vector()[0];
        double             sum = 0;
        for (unsigned int k = 0; k < n; ++k)
          if (d->unconstrained[k])
            sum += v[k];
        const double mean = Utilities::MPI::sum(sum, d->communicator) / d->n_unconstrained;
        for (unsigned int k = 0; k < n; ++k)
          if (d->unconstrained[k])
            v[k] -= mean;
      }

      template <int dim>
      bool
      PressureMultigrid<dim>::singular() const
      {
        return d->is_singular;
      }

      template <int dim>
      unsigned int
      PressureMultigrid<dim>::n_levels() const
      {
        return d->operators.max_level() + 1;
      }

      template <int dim>
      types::global_dof_index
      PressureMultigrid<dim>::n_coarse_dofs() const
      {
        return d->dof->n_dofs(0);
      }

      template class PressureMultigrid<2>;
      template class PressureMultigrid<3>;
    } // namespace internal
  }   // namespace fluid
} // namespace valvefsi
