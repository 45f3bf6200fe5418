// An immersed surface: linear elements (segments in 2D, triangles in 3D) replicated on all ranks,
// a prescribed or caller-set motion, and the quadrature points the forcing acts at.
#ifndef valvefsi_immersed_surface_h
#define valvefsi_immersed_surface_h

#include <valvefsi/immersed/immersed_parameters.h>
#include <valvefsi/shell/surface_mesh.h>

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace immersed
  {
    /// Vertices and elements (dim vertices each) of a surface in its reference configuration.
    template <int dim>
    struct SurfaceGeometry
    {
      std::vector<dealii::Point<dim>>            vertices;
      std::vector<std::array<unsigned int, dim>> elements;
      bool                                       closed = false; // encloses a region
      /// 3D: the elements are the physical triangles of a Loop subdivision control net (its
      /// vertices, ghosts included, are @p vertices in the same order): the quadrature lies on
      /// the limit surface (shell module's basis), not on the triangles.
      std::shared_ptr<const shell::SurfaceMesh> loop_net;
    };

    /// "(x, y, z)" for messages.
    template <int dim>
    std::string
    format_point(const dealii::Point<dim> &p);

    /// The geometry a surface subsection describes (generators, files; throws InputError).
    /// @p spacing is the target element size of generated curves.
    template <int dim>
    SurfaceGeometry<dim>
    make_geometry(const SurfaceParameters &p, double spacing);

    /// Checks a geometry: no degenerate element, every edge (3D) or vertex (2D) shared by at
    /// most two elements (manifold), no two elements crossing (2D: segments; 3D: triangles
    /// sharing no vertex). Throws InputError naming @p source and the element.
    template <int dim>
    void
    check_geometry(const SurfaceGeometry<dim> &g, const std::string &source);

    template <int dim>
    class Surface
    {
    public:
      /// A fixed surface if @p motion is empty (until set_configuration() is called).
      Surface(const std::string      &name,
              SurfaceGeometry<dim>    geometry,
              const MotionParameters &motion);

      const std::string &
      name() const
      {
        return surface_name;
      }
      bool
      closed() const
      {
        return geometry.closed;
      }
      /// True if the surface moves (prescribed motion or set_configuration() was called).
      bool
      moves() const
      {
        return prescribed || caller_set;
      }
      /// True if the surface moves by prescribed functions of t.
      bool
      prescribed_motion() const
      {
        return prescribed;
      }
      const SurfaceGeometry<dim> &
      reference() const
      {
        return geometry;
      }

      /// Builds the quadrature: every element split into pieces no longer than @p spacing, two
      /// Gauss points per piece (2D) or three points per sub-triangle (3D, degree 2), on the
      /// elements or, for a Loop net, on its limit surface. Each point keeps the stencil of
      /// its position and tangents in the vertices.
      void
      make_quadrature(double spacing);

      /// Moves the vertices to the prescribed configuration at time @p t (no-op when fixed).
      void
      move_to(double t);
      /// Sets the current vertex positions and velocities (the FSI driver does this).
      void
      set_configuration(const std::vector<dealii::Point<dim>>     &positions,
                        const std::vector<dealii::Tensor<1, dim>> &velocities);

      const std::vector<dealii::Point<dim>> &
      vertices() const
      {
        return x;
      }
      const std::vector<dealii::Tensor<1, dim>> &
      vertex_velocities() const
      {
        return v;
      }
      unsigned int
      n_points() const
      {
        return points.size();
      }
      /// Quadrature points, unit normals, weights (length or area) and velocities w in the
      /// current configuration.
      const std::vector<dealii::Point<dim>> &
      quadrature_points() const
      {
        return points;
      }
      const std::vector<dealii::Tensor<1, dim>> &
      normals() const
      {
        return point_normals;
      }
      const std::vector<double> &
      weights() const
      {
        return point_weights;
      }
      const std::vector<dealii::Tensor<1, dim>> &
      velocities() const
      {
        return point_velocities;
      }
      /// Consistent nodal forces: F_a = sum_q N_a(x_q) t_q w_q for point tractions t_q.
      std::vector<dealii::Tensor<1, dim>>
      nodal_forces(const std::vector<dealii::Tensor<1, dim>> &traction) const;

      /// Enclosed area (2D) or volume (3D) of a closed surface in the current configuration
      /// (positive for outward normals), and its centroid.
      double
      enclosed_volume() const;
      dealii::Point<dim>
      enclosed_centroid() const;
      /// Acceleration of the enclosed centroid at time @p t (prescribed motion; zero otherwise).
      dealii::Tensor<1, dim>
      centroid_acceleration(double t) const;
      /// Largest vertex displacement since the last call of mark_located().
      double
      displacement_since_located() const;
      void
      mark_located()
      {
        x_located = x;
      }

    private:
      /// Positions of the prescribed configuration at time @p t.
      std::vector<dealii::Point<dim>>
      configuration(double t) const;
      void
      update_points();

      std::string                            surface_name;
      SurfaceGeometry<dim>                   geometry;
      bool                                   prescribed = false, caller_set = false;
      std::unique_ptr<dealii::Function<dim>> translation, angle, displacement;
      dealii::Point<dim>                     centre;
      dealii::Tensor<1, dim>                 axis;

      std::vector<dealii::Point<dim>>     x, x_located;
      std::vector<dealii::Tensor<1, dim>> v;
      // quadrature: per point a stencil in the vertices for the position and the dim - 1
      // tangents (entries [stencil_start[q], stencil_start[q + 1])), and the reference weight:
      // weight = reference weight * |tangent| (2D) or |a1 x a2| (3D)
      std::vector<unsigned int>                stencil_start;
      std::vector<unsigned int>                stencil_vertex;
      std::vector<double>                      stencil_value;
      std::vector<std::array<double, dim - 1>> stencil_tangent;
      std::vector<double>                      reference_weight;
      std::vector<dealii::Point<dim>>          points;
      std::vector<dealii::Tensor<1, dim>>      point_normals, point_velocities;
      std::vector<double>                      point_weights;
    };
  } // namespace immersed
} // namespace valvefsi

#endif
