// The fluid grids: generated boxes, channels, tanks with tanh stretching, pipes, and files.
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>

#include <valvefsi/fluid/grids.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace valvefsi
{
  namespace fluid
  {
    namespace
    {
      /// The wall of a pipe along x with a lobed sinus: chart coordinates (x, theta, rho) with
      /// the physical radius r = rho f(x, theta), f = 1 + bulge sin^2(pi xi) g(theta) on the
      /// sinus (xi = (x - start) / length in [0, 1]) and 1 elsewhere. rho = R on the wall, so
      /// new wall points found by averaging in the chart lie on the bulged wall.
      class SinusPipeManifold : public dealii::ChartManifold<3, 3, 3>
      {
      public:
        explicit SinusPipeManifold(const MeshParameters &m)
          : dealii::ChartManifold<3, 3, 3>(dealii::Tensor<1, 3>({0., 2 * M_PI, 0.}))
          , start(m.sinus_start)
          , length(m.sinus_length)
          , bulge(m.sinus_bulge)
          , commissure(m.sinus_commissure)
          , half_lobes(0.5 * m.sinus_lobes)
          , theta0(m.sinus_orientation * M_PI / 180)
        {}

        std::unique_ptr<dealii::Manifold<3, 3>>
        clone() const override
        {
          return std::make_unique<SinusPipeManifold>(*this);
        }

        double
        factor(const double x, const double theta) const
        {
          const double xi = (x - start) / length;
          if (xi <= 0 || xi >= 1)
            return 1;
          const double c = std::cos(half_lobes * (theta - theta0));
          const double g = commissure + (1 - commissure) * c * c;
          const double s = std::sin(M_PI * xi);
          return 1 + bulge * s * s * g;
        }

        dealii::Point<3>
        pull_back(const dealii::Point<3> &p) const override
        {
          const double theta = std::atan2(p[2], p[1]);
          const double r     = std::sqrt(p[1] * p[1] + p[2] * p[2]);
          return {p[0], theta, r / factor(p[0], theta)};
        }

        dealii::Point<3>
        push_forward(const dealii::Point<3> &chart) const override
        {
          const double r = chart[2] * factor(chart[0], chart[1]);
          return {chart[0], r * std::cos(chart[1]), r * std::sin(chart[1])};
        }

      private:
        double start, length, bulge, commissure, half_lobes, theta0;
      };

      /// One coordinate of the tank map: uniform (slope 1) on the region of interest, tanh
      /// stretched outside with matching slope, so that spacing varies smoothly.
      struct StretchedAxis
      {
        double a, b;       // region of interest in physical space
        double lo, hi;     // domain ends
        double beta;       // stretching strength
        double e_lo, e_hi; // extents of the stretched zones in the computational coordinate

        StretchedAxis(double lo, double a, double b, double hi, double beta)
          : a(a)
          , b(b)
          , lo(lo)
          , hi(hi)
          , beta(beta)
        {
          const double g = beta / (std::cosh(beta) * std::cosh(beta) * std::tanh(beta));
          e_lo           = (a - lo) * g;
          e_hi           = (hi - b) * g;
        }
        // computational coordinate xi in [a - e_lo, b + e_hi]
        double
        forward(const double xi) const
        {
          if (xi > b && e_hi > 0)
            {
              const double eta = std::min((xi - b) / e_hi, 1.0);
              return b + (hi - b) * (1 - std::tanh(beta * (1 - eta)) / std::tanh(beta));
            }
          if (xi < a && e_lo > 0)
            {
              const double eta = std::min((a - xi) / e_lo, 1.0);
              return a - (a - lo) * (1 - std::tanh(beta * (1 - eta)) / std::tanh(beta));
            }
          return xi;
        }
        double
        backward(const double x) const
        {
          if (x > b && hi > b)
            {
              const double r = std::clamp(1 - (x - b) / (hi - b), 0.0, 1.0);
              return b + e_hi * (1 - std::atanh(r * std::tanh(beta)) / beta);
            }
          if (x < a && a > lo)
            {
              const double r = std::clamp(1 - (a - x) / (a - lo), 0.0, 1.0);
              return a - e_lo * (1 - std::atanh(r * std::tanh(beta)) / beta);
            }
          return x;
        }
      };

      template <int dim>
      class TankManifold : public dealii::ChartManifold<dim, dim, dim>
      {
      public:
        explicit TankManifold(std::vector<StretchedAxis> axes)
          : axes(std::move(axes))
        {}
        dealii::Point<dim>
        pull_back(const dealii::Point<dim> &x) const override
        {
          dealii::Point<dim> xi;
          for (unsigned int d = 0; d < dim; ++d)
            xi[d] = axes[d].backward(x[d]);
          return xi;
        }
        dealii::Point<dim>
        push_forward(const dealii::Point<dim> &xi) const override
        {
          dealii::Point<dim> x;
          for (unsigned int d = 0; d < dim; ++d)
            x[d] = axes[d].forward(xi[d]);
          return x;
        }
        std::unique_ptr<dealii::Manifold<dim, dim>>
        clone() const override
        {
          return std::make_unique<TankManifold<dim>>(axes);
        }

      private:
        std::vector<StretchedAxis> axes;
      };

      /// Boundary ids of a box with removed cells: the box faces as hyper rectangle
      /// (0..2dim-1), every other boundary face the obstacle's (2 dim).
      template <int dim>
      void
      set_box_and_obstacle_ids(const dealii::Point<dim>   &lower,
                               const dealii::Point<dim>   &upper,
                               dealii::Triangulation<dim> &tria)
      {
        for (const auto &cell : tria.active_cell_iterators())
          for (const auto &face : cell->face_iterators())
            if (face->at_boundary())
              {
                const dealii::Point<dim>   c  = face->center();
                dealii::types::boundary_id id = 2 * dim;
                for (unsigned int d = 0; d < dim; ++d)
                  {
                    const double tol = 1e-10 * (upper[d] - lower[d]);
                    if (std::abs(c[d] - lower[d]) < tol)
                      id = 2 * d;
                    else if (std::abs(c[d] - upper[d]) < tol)
                      id = 2 * d + 1;
                  }
                face->set_boundary_id(id);
              }
      }

      /// Whether @p m names an obstacle box (lower < upper in every direction).
      bool
      has_obstacle(const MeshParameters &m, const unsigned int dim)
      {
        if (m.obstacle_lower.size() < dim || m.obstacle_upper.size() < dim)
          return false;
        for (unsigned int d = 0; d < dim; ++d)
          if (!(m.obstacle_upper[d] > m.obstacle_lower[d]))
            return false;
        return true;
      }

      /// The cells of @p box whose centre lies inside the obstacle box of @p m.
      template <int dim>
      std::set<typename dealii::Triangulation<dim>::active_cell_iterator>
      cells_in_obstacle(const MeshParameters &m, const dealii::Triangulation<dim> &box)
      {
        std::set<typename dealii::Triangulation<dim>::active_cell_iterator> removed;
        for (const auto &cell : box.active_cell_iterators())
          {
            bool inside = true;
            for (unsigned int d = 0; d < dim; ++d)
              inside = inside && cell->center()[d] > m.obstacle_lower[d] &&
                       cell->center()[d] < m.obstacle_upper[d];
            if (inside)
              removed.insert(cell);
          }
        return removed;
      }

      /// Makes @p tria from @p box less the cells of the obstacle box of @p m (which must be
      /// made of whole cells), with the box and obstacle ids; returns the description's tail.
      template <int dim>
      std::string
      remove_obstacle(const MeshParameters             &m,
                      const dealii::Point<dim>         &lower,
                      const dealii::Point<dim>         &upper,
                      const dealii::Triangulation<dim> &box,
                      dealii::Triangulation<dim>       &tria)
      {
        const auto removed = cells_in_obstacle(m, box);
        double     volume = 1, removed_volume = 0;
        for (unsigned int d = 0; d < dim; ++d)
          volume *=
            std::min(m.obstacle_upper[d], upper[d]) - std::max(m.obstacle_lower[d], lower[d]);
        for (const auto &cell : removed)
          removed_volume += cell->measure();
        if (removed.empty() || !(std::abs(removed_volume - volume) <= 1e-6 * volume))
          throw InputError("fluid/mesh (" + m.type +
                           "): the obstacle box 'obstacle lower'..'obstacle upper' is not made "
                           "of whole cells (its volume " +
                           std::to_string(volume) + ", the cells with their centre in it " +
                           std::to_string(removed_volume) +
                           "); put its faces on grid lines of the mesh");
        dealii::GridGenerator::create_triangulation_with_removed_cells(box, removed, tria);
        set_box_and_obstacle_ids(lower, upper, tria);
        return " with an obstacle (" + std::to_string(removed.size()) + " cells removed)";
      }

      template <int dim>
      void
      read_grid_file(const std::string &file, dealii::Triangulation<dim> &tria)
      {
        dealii::GridIn<dim> in(tria);
        const std::string   ext = std::filesystem::path(file).extension().string();
        std::ifstream       stream(file);
        if (!stream)
          throw InputError(file + ": cannot open the mesh file");
        try
          {
            if (ext == ".msh")
              in.read_msh(stream);
            else if (ext == ".inp" || ext == ".ucd")
              in.read_ucd(stream);
            else if (ext == ".vtk")
              in.read_vtk(stream);
            else
              throw InputError(file + ": unknown mesh format '" + ext +
                               "' (use .msh, .inp/.ucd or .vtk)");
          }
        catch (const InputError &)
          {
            throw;
          }
        catch (const std::exception &e)
          {
            throw InputError(file + ": cannot read the mesh: " + exception_message(e));
          }
        if (tria.n_active_cells() == 0)
          throw InputError(file + ": the mesh has no cells");
      }
    } // namespace

    template <int dim>
    std::string
    make_fluid_grid(const MeshParameters &m, dealii::Triangulation<dim> &tria)
    {
      std::ostringstream description;
      dealii::Point<dim> lower, upper;
      for (unsigned int d = 0; d < dim; ++d)
        {
          lower[d] = m.lower[d];
          upper[d] = m.upper[d];
        }
      if (m.type == "hyper rectangle" || m.type == "cavity")
        {
          if (m.type == "cavity")
            {
              lower = dealii::Point<dim>();
              for (unsigned int d = 0; d < dim; ++d)
                upper[d] = 1;
            }
          std::vector<unsigned int> subdivisions(m.subdivisions.begin(),
                                                 m.subdivisions.begin() + dim);
          if (m.type == "cavity")
            std::fill(subdivisions.begin(), subdivisions.end(), 1u);
          dealii::GridGenerator::subdivided_hyper_rectangle(tria, subdivisions, lower, upper, true);
          description << m.type;
        }
      else if (m.type == "channel with obstacle")
        {
          std::vector<unsigned int>  subdivisions(m.subdivisions.begin(),
                                                 m.subdivisions.begin() + dim);
          dealii::Triangulation<dim> box;
          dealii::GridGenerator::subdivided_hyper_rectangle(box, subdivisions, lower, upper);
          const auto removed = cells_in_obstacle(m, box);
          if (removed.empty())
            throw InputError("fluid/mesh (channel with obstacle): no cell lies inside the "
                             "obstacle box");
          dealii::GridGenerator::create_triangulation_with_removed_cells(box, removed, tria);
          set_box_and_obstacle_ids(lower, upper, tria);
          description << "channel with obstacle (" << removed.size() << " cells removed)";
        }
      else if (m.type == "tensor grid")
        {
          const bool                             obstacle = has_obstacle(m, dim);
          const std::vector<std::vector<double>> steps(m.steps.begin(), m.steps.begin() + dim);
          dealii::Triangulation<dim>             box;
          dealii::GridGenerator::subdivided_hyper_rectangle(obstacle ? box : tria,
                                                            steps,
                                                            lower,
                                                            upper,
                                                            true);
          description << "tensor grid";
          for (unsigned int d = 0; d < dim; ++d)
            description << (d == 0 ? " " : " x ") << steps[d].size();
          if (obstacle)
            description << remove_obstacle(m, lower, upper, box, tria);
        }
      else if (m.type == "tank")
        {
          std::vector<StretchedAxis> axes;
          dealii::Point<dim>         xi_lower, xi_upper;
          for (unsigned int d = 0; d < dim; ++d)
            {
              axes.emplace_back(m.lower[d],
                                m.roi_lower[d],
                                m.roi_upper[d],
                                m.upper[d],
                                m.stretching);
              xi_lower[d] = m.roi_lower[d] - axes[d].e_lo;
              xi_upper[d] = m.roi_upper[d] + axes[d].e_hi;
            }
          std::vector<unsigned int> subdivisions(m.subdivisions.begin(),
                                                 m.subdivisions.begin() + dim);
          // the spacing grows by cosh^2(stretching) across each stretched zone: with fewer than
          // three cells there the mesh jumps from fine to coarse, which the user should hear of
          for (unsigned int d = 0; d < dim; ++d)
            {
              const double h =
                (xi_upper[d] - xi_lower[d]) / (subdivisions[d] << m.initial_refinement);
              for (const double e : {axes[d].e_lo, axes[d].e_hi})
                if (e > 0 && e / h < 3)
                  throw InputError(
                    "fluid/mesh (tank): direction " + std::to_string(d) + " has only " +
                    std::to_string(e / h).substr(0, 4) +
                    " cells in a stretched zone between the region of interest and the wall "
                    "(at least 3 needed); increase 'subdivisions' or 'initial refinement', or "
                    "lower 'stretching'");
            }
          // an obstacle (e.g. the wall of the nozzle of a pulsed jet): the cells whose centre
          // lies in the box are removed; its faces must lie on grid lines of the stretched mesh
          const bool                 obstacle = has_obstacle(m, dim);
          TankManifold<dim>          manifold(axes);
          dealii::Triangulation<dim> box;
          dealii::GridGenerator::subdivided_hyper_rectangle(obstacle ? box : tria,
                                                            subdivisions,
                                                            xi_lower,
                                                            xi_upper,
                                                            true);
          dealii::GridTools::transform(
            [&](const dealii::Point<dim> &xi) { return manifold.push_forward(xi); },
            obstacle ? box : tria);
          description << "tank (tanh stretching " << m.stretching << ")";
          if (obstacle)
            description << remove_obstacle(m, lower, upper, box, tria);
          tria.set_all_manifold_ids(0);
          tria.set_manifold(0, manifold);
        }
      else if (m.type == "channel with cylinder")
        {
          dealii::GridGenerator::channel_with_cylinder(tria,
                                                       m.shell_region_width,
                                                       m.n_shells,
                                                       m.skewness,
                                                       true);
          description << "channel with cylinder (DFG)";
          if (std::abs(m.cylinder_x - 0.2) > 1e-12)
            {
              // move the cylinder downstream: stretch x < 0.1 (no vertex of the shells around
              // the cylinder lies there) and shift the rest
              const double shift = m.cylinder_x - 0.2, x0 = 0.1;
              dealii::GridTools::transform(
                [&](const dealii::Point<dim> &p) {
                  dealii::Point<dim> q = p;
                  q[0]                 = p[0] < x0 ? p[0] * (x0 + shift) / x0 : p[0] + shift;
                  return q;
                },
                tria);
              dealii::Point<dim> centre;
              centre[0] = m.cylinder_x;
              centre[1] = 0.2;
              if constexpr (dim == 2)
                tria.set_manifold(0, dealii::PolarManifold<2>(centre));
              else
                tria.set_manifold(0,
                                  dealii::CylindricalManifold<3>(dealii::Tensor<1, 3>({0., 0., 1.}),
                                                                 centre));
              dealii::TransfiniteInterpolationManifold<dim> transfinite;
              transfinite.initialize(tria);
              tria.set_manifold(1, transfinite);
              description << ", cylinder at x = " << m.cylinder_x;
            }
        }
      else if (m.type == "pipe")
        {
          if constexpr (dim == 3)
            {
              dealii::GridGenerator::subdivided_cylinder(tria,
                                                         m.axial_cells,
                                                         m.radius,
                                                         0.5 * m.length);
              dealii::Tensor<1, dim> shift;
              shift[0] = 0.5 * m.length;
              dealii::GridTools::shift(shift, tria);
              tria.set_all_manifold_ids(1);
              for (const auto &cell : tria.active_cell_iterators())
                for (const auto &face : cell->face_iterators())
                  if (face->at_boundary() && face->boundary_id() == 0)
                    face->set_all_manifold_ids(0);
              if (m.sinus_length > 0)
                {
                  // bulge the coarse vertices radially, then let the wall manifold place the
                  // new ones; the interior follows by transfinite interpolation
                  const SinusPipeManifold wall(m);
                  dealii::GridTools::transform(
                    [&](const dealii::Point<dim> &p) {
                      dealii::Point<dim> q = p;
                      if (p[1] * p[1] + p[2] * p[2] > 0)
                        {
                          const double f = wall.factor(p[0], std::atan2(p[2], p[1]));
                          q[1] *= f;
                          q[2] *= f;
                        }
                      return q;
                    },
                    tria);
                  tria.set_manifold(0, wall);
                }
              else
                tria.set_manifold(0, dealii::CylindricalManifold<dim>(0));
              dealii::TransfiniteInterpolationManifold<dim> transfinite;
              transfinite.initialize(tria);
              tria.set_manifold(1, transfinite);
              description << "pipe (radius " << m.radius << ", length " << m.length << ")";
              if (m.sinus_length > 0)
                description << " with a " << m.sinus_lobes << "-lobed sinus at x = ["
                            << m.sinus_start << ", " << m.sinus_start + m.sinus_length
                            << "], bulge " << m.sinus_bulge << ", first lobe at "
                            << m.sinus_orientation << " deg";
            }
        }
      else if (m.type == "file")
        {
          read_grid_file(m.file, tria);
          description << "file " << std::filesystem::path(m.file).filename().string();
        }
      else
        throw InputError("fluid/mesh/type: unknown type '" + m.type + "'");
      if (!m.boundary_boxes.empty())
        {
          // tolerance: a small fraction of the mesh extent, so that faces on a box's side count
          const auto   bb  = dealii::GridTools::compute_bounding_box(tria);
          const double tol = 1e-8 * bb.side_length(0);
          for (const auto &box : m.boundary_boxes)
            {
              unsigned int n_faces = 0;
              for (const auto &cell : tria.active_cell_iterators())
                for (const auto &face : cell->face_iterators())
                  if (face->at_boundary())
                    {
                      const dealii::Point<dim> c      = face->center();
                      bool                     inside = true;
                      for (unsigned int d = 0; d < dim; ++d)
                        inside = inside && c[d] >= box.lower[d] - tol && c[d] <= box.upper[d] + tol;
                      if (inside)
                        {
                          face->set_boundary_id(box.id);
                          ++n_faces;
                        }
                    }
              if (n_faces == 0)
                throw InputError("fluid/mesh/boundary id boxes: the box of id " +
                                 std::to_string(box.id) +
                                 " contains no boundary face centre of the coarse mesh");
              description << ", " << n_faces << " faces to id " << box.id;
            }
        }
      description << ", " << m.initial_refinement << " global refinements";
      return description.str();
    }

    template std::string
    make_fluid_grid<2>(const MeshParameters &, dealii::Triangulation<2> &);
    template std::string
    make_fluid_grid<3>(const MeshParameters &, dealii::Triangulation<3> &);
  } // namespace fluid
} // namespace valvefsi
