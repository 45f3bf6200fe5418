// Evaluation of fluid fields at arbitrary points of a distributed mesh (monitor points, line
// profiles, immersed-surface quadrature points), through deal.II's
// Utilities::MPI::RemotePointEvaluation: the points are located once per mesh, every later
// evaluation is one exchange for all points.
#ifndef valvefsi_fluid_point_evaluation_h
#define valvefsi_fluid_point_evaluation_h

#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/base/point.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>

#include <vector>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class PointEvaluation
    {
    public:
      /// @p tolerance in unit-cell coordinates for points on cell boundaries and curved faces.
      explicit PointEvaluation(double tolerance = 1e-6);

      /// Locates @p points (the same list on every rank, or each rank its own) in the mesh.
      /// Collective.
      void
      reinit(const std::vector<dealii::Point<dim>> &points,
             const dealii::Triangulation<dim>      &triangulation,
             const dealii::Mapping<dim>            &mapping);

      const std::vector<dealii::Point<dim>> &
      points() const
      {
        return evaluation_points;
      }
      /// Whether point @p i lies in a locally owned cell of some rank.
      bool
      point_found(unsigned int i) const;
      bool
      all_points_found() const;
      /// The deal.II search structure, for VectorTools::point_values / point_gradients.
      const dealii::Utilities::MPI::RemotePointEvaluation<dim> &
      search() const
      {
        return rpe;
      }
      /// Whether the structure was built for this point list (same size, same coordinates).
      bool
      is_for(const std::vector<dealii::Point<dim>> &points) const;

    private:
      dealii::Utilities::MPI::RemotePointEvaluation<dim> rpe;
      std::vector<dealii::Point<dim>>                    evaluation_points;
    };
  } // namespace fluid
} // namespace valvefsi

#endif
