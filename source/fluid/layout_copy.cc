// Copies between the owned and the ghosted layouts of Trilinos vectors (see layout_copy.h).
#include "layout_copy.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <algorithm>

#include <Epetra_BlockMap.h>
#include <Epetra_FEVector.h>
#include <Epetra_Import.h>

namespace valvefsi
{
  namespace fluid
  {
    namespace internal
    {
      using namespace dealii;

      LayoutCopy::LayoutCopy()  = default;
      LayoutCopy::~LayoutCopy() = default;

      void
      LayoutCopy::owned_part(const TrilinosWrappers::MPI::Vector &src,
                             TrilinosWrappers::MPI::Vector       &dst)
      {
        const Epetra_BlockMap &from = src.trilinos_vector().Map();
        const Epetra_BlockMap &to   = dst.trilinos_vector().Map();
        const int              n    = to.NumMyElements();
        // the owned entries of src form one block when the owned set is contiguous (the
        // ghosted map lists the relevant indices in increasing order)
        bool block = n == 0 || (to.MaxMyGID64() - to.MinMyGID64() + 1 == n);
        int  first = 0;
        if (block && n > 0)
          {
            first = from.LID(to.MinMyGID64());
            block = first >= 0 && first + n <= from.NumMyElements() &&
                    from.GID64(first + n - 1) == to.MaxMyGID64();
          }
        if (Utilities::MPI::min(block ? 1 : 0, src.get_mpi_communicator()) == 0)
          {
            dst = src;
            return;
          }
        const double *in  = src.trilinos_vector()[0] + first;
        double       *out = dst.trilinos_vector()[0];
        std::copy(in, in + n, out);
      }

      void
      LayoutCopy::ghosted(const TrilinosWrappers::MPI::Vector &src,
                          TrilinosWrappers::MPI::Vector       &dst)
      {
        const Epetra_BlockMap &from = src.trilinos_vector().Map();
        const Epetra_BlockMap &to   = dst.trilinos_vector().Map();
        if (!importer || !target->SameAs(to) || !source->SameAs(from))
          {
            target   = std::make_unique<Epetra_BlockMap>(to);
            source   = std::make_unique<Epetra_BlockMap>(from);
            importer = std::make_unique<Epetra_Import>(to, from);
          }
        const int ierr = dst.trilinos_vector().Import(src.trilinos_vector(), *importer, Insert);
        AssertThrow(ierr == 0, ExcTrilinosError(ierr));
      }

      void
      LayoutCopy::distribute_and_ghost(const AffineConstraints<double> &constraints,
                                       TrilinosWrappers::MPI::Vector   &u,
                                       TrilinosWrappers::MPI::Vector   &ghosted_u)
      {
        // the masters' values (they are not constrained themselves) from the ghosted layout
        ghosted(u, ghosted_u);
        const Epetra_BlockMap &map    = ghosted_u.trilinos_vector().Map();
        const double          *values = ghosted_u.trilinos_vector()[0];
        const IndexSet         owned  = u.locally_owned_elements();
        bool                   found  = true;
        for (const auto &line : constraints.get_lines())
          if (owned.is_element(line.index))
            for (const auto &[j, w] : line.entries)
              if (map.LID(static_cast<long long>(j)) < 0)
                found = false;
        if (Utilities::MPI::min(found ? 1 : 0, u.get_mpi_communicator()) == 0)
          {
            constraints.distribute(u);
            ghosted(u, ghosted_u);
            return;
          }
        const Epetra_BlockMap &owned_map = u.trilinos_vector().Map();
        double                *out       = u.trilinos_vector()[0];
        for (const auto &line : constraints.get_lines())
          if (owned.is_element(line.index))
            {
              double value = line.inhomogeneity;
              for (const auto &[j, w] : line.entries)
                value += w * values[map.LID(static_cast<long long>(j))];
              out[owned_map.LID(static_cast<long long>(line.index))] = value;
            }
        ghosted(u, ghosted_u);
      }
    } // namespace internal
  }   // namespace fluid
} // namespace valvefsi
