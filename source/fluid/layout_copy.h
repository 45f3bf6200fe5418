// Copies between the owned and the ghosted (locally relevant) layouts of Trilinos vectors;
// internal to the fluid module. deal.II 9.4's assignment between TrilinosWrappers::MPI::Vector
// objects with different maps builds a new Epetra_Import on every call: a search of every
// local entry in the other map and an exchange of the remote IDs. On 1.6e6 velocity DoFs
// that was most of the explicit momentum solve's time outside its products. Here the owned
// part is copied locally, and the importer to the ghosted layout is built once per pair of
// maps.
#ifndef valvefsi_fluid_layout_copy_h
#define valvefsi_fluid_layout_copy_h

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>

class Epetra_BlockMap;
class Epetra_Import;

namespace valvefsi
{
  namespace fluid
  {
    namespace internal
    {
      class LayoutCopy
      {
      public:
        LayoutCopy();
        ~LayoutCopy();

        /// dst (owned layout) = the locally owned entries of src (owned or ghosted layout of
        /// the same owned index set): a local copy, no communication.
        static void
        owned_part(const dealii::TrilinosWrappers::MPI::Vector &src,
                   dealii::TrilinosWrappers::MPI::Vector       &dst);

        /// dst (ghosted layout) = src (owned layout) with the ghost entries fetched.
        void
        ghosted(const dealii::TrilinosWrappers::MPI::Vector &src,
                dealii::TrilinosWrappers::MPI::Vector       &dst);

        /// constraints.distribute(u) followed by ghosted = u, with the masters read from the
        /// ghosted layout (falls back to AffineConstraints::distribute() where a master is not
        /// among its entries).
        void
        distribute_and_ghost(const dealii::AffineConstraints<double> &constraints,
                             dealii::TrilinosWrappers::MPI::Vector   &u,
                             dealii::TrilinosWrappers::MPI::Vector   &ghosted_u);

      private:
        std::unique_ptr<Epetra_BlockMap> target, source;
        std::unique_ptr<Epetra_Import>   importer;
      };
    } // namespace internal
  }   // namespace fluid
} // namespace valvefsi

#endif
