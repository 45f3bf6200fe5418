#include <valvefsi/fluid/point_evaluation.h>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    template <int dim>
    PointEvaluation<dim>::PointEvaluation(const double tolerance)
      : rpe(tolerance)
    {}

    template <int dim>
    void
    PointEvaluation<dim>::reinit(const std::vector<Point<dim>> &points,
                                 const Triangulation<dim>      &triangulation,
                                 const Mapping<dim>            &mapping)
    {
      evaluation_points = points;
      rpe.reinit(points, triangulation, mapping);
    }

    template <int dim>
    bool
    PointEvaluation<dim>::point_found(const unsigned int i) const
    {
      return rpe.point_found(i);
    }

    template <int dim>
    bool
    PointEvaluation<dim>::all_points_found() const
    {
      return rpe.all_points_found();
    }

    template <int dim>
    bool
    PointEvaluation<dim>::is_for(const std::vector<Point<dim>> &points) const
    {
      return points == evaluation_points;
    }

    template class PointEvaluation<2>;
    template class PointEvaluation<3>;
  } // namespace fluid
} // namespace valvefsi
