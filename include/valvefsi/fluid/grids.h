// The fluid grids: generators (box, cavity, DFG channels, tank, pipe) and mesh files.
#ifndef valvefsi_fluid_grids_h
#define valvefsi_fluid_grids_h

#include <valvefsi/fluid/fluid_parameters.h>

#include <deal.II/grid/tria.h>

#include <string>

namespace valvefsi
{
  namespace fluid
  {
    /// Builds the coarse mesh with manifolds and boundary ids (no refinement: periodicity must be
    /// set on the coarse mesh first); returns a
    /// one-line description. Throws InputError for unreadable files.
    template <int dim>
    std::string
    make_fluid_grid(const MeshParameters &m, dealii::Triangulation<dim> &tria);
  } // namespace fluid
} // namespace valvefsi

#endif
