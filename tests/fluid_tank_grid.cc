// The tank grid (thesis 4.2): a box whose region of interest is meshed uniformly and stretched by
// tanh towards the walls. Checks on a 2D and a 3D tank after one refinement (the new vertices
// come from the chart, so the stretching survives refinement): the domain spans exactly
// lower..upper; every cell inside the region of interest has the same size in each direction
// (to 1e-10; cells straddling the region's edge are excluded); the spacing grows smoothly towards
// the walls (bounded ratio of neighbouring cell widths, which falls as cells are added).
#include <valvefsi/fluid/grids.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>

#include "tests.h"

using namespace valvefsi;

template <int dim>
void
check(const std::vector<unsigned int> &subdivisions,
      const unsigned int               refinements,
      const double                     max_ratio)
{
  fluid::MeshParameters m;
  m.type         = "tank";
  m.lower        = {-2.75, -2.75, 0};
  m.upper        = {2.75, 2.75, 10.5};
  m.roi_lower    = {-0.55, -0.55, 1.5};
  m.roi_upper    = {0.55, 0.55, 4.5};
  m.subdivisions = subdivisions;
  m.stretching   = 2;
  m.lower.resize(dim);
  m.upper.resize(dim);
  m.roi_lower.resize(dim);
  m.roi_upper.resize(dim);
  m.subdivisions.resize(dim);
  dealii::Triangulation<dim> tria;
  m.initial_refinement = refinements;
  fluid::make_fluid_grid<dim>(m, tria);
  tria.refine_global(refinements);

  for (unsigned int d = 0; d < dim; ++d)
    {
      double lo = 1e300, hi = -1e300;
      for (const auto &v : tria.get_vertices())
        {
          lo = std::min(lo, v[d]);
          hi = std::max(hi, v[d]);
        }
      VALVEFSI_CHECK(std::abs(lo - m.lower[d]) < 1e-12 && std::abs(hi - m.upper[d]) < 1e-12,
                     "extent in direction " << d);

      // widths of the cells along a line of cells in direction d
      std::vector<std::pair<double, double>> cells; // (centre, width)
      std::vector<double> first(dim, 1e300);        // the first layer in the other directions
      for (const auto &cell : tria.active_cell_iterators())
        for (unsigned int e = 0; e < dim; ++e)
          first[e] = std::min(first[e], cell->center()[e]);
      for (const auto &cell : tria.active_cell_iterators())
        {
          bool on_line = true;
          for (unsigned int e = 0; e < dim; ++e)
            if (e != d && std::abs(cell->center()[e] - first[e]) > 1e-9)
              on_line = false;
          if (!on_line)
            continue;
          double a = 1e300, b = -1e300;
          for (const auto v : cell->vertex_indices())
            {
              a = std::min(a, cell->vertex(v)[d]);
              b = std::max(b, cell->vertex(v)[d]);
            }
          cells.emplace_back(cell->center()[d], b - a);
        }
      std::sort(cells.begin(), cells.end());
      cells.erase(std::unique(cells.begin(),
                              cells.end(),
                              [](const auto &x, const auto &y) {
                                return std::abs(x.first - y.first) < 1e-12;
                              }),
                  cells.end());
      double roi_min = 1e300, roi_max = 0, worst_ratio = 1;
      for (std::size_t i = 0; i < cells.size(); ++i)
        {
          const double a = cells[i].first - 0.5 * cells[i].second,
                       b = cells[i].first + 0.5 * cells[i].second;
          if (a >= m.roi_lower[d] - 1e-12 && b <= m.roi_upper[d] + 1e-12)
            {
              roi_min = std::min(roi_min, cells[i].second);
              roi_max = std::max(roi_max, cells[i].second);
            }
          if (i > 0)
            worst_ratio = std::max(worst_ratio,
                                   std::max(cells[i].second / cells[i - 1].second,
                                            cells[i - 1].second / cells[i].second));
        }
      const double growth = std::max(cells.front().second, cells.back().second) / roi_min;
      dealii::deallog << dim << "D, direction " << d << ": " << cells.size()
                      << " cells, region of interest spacing " << std::setprecision(6) << roi_min
                      << " (spread " << std::scientific << std::setprecision(1)
                      << (roi_max - roi_min) / roi_min << std::defaultfloat
                      << "), largest neighbour ratio " << std::setprecision(3) << worst_ratio
                      << ", wall cell / region cell " << growth << std::endl;
      VALVEFSI_CHECK((roi_max - roi_min) / roi_min < 1e-10, "uniform region of interest");
      VALVEFSI_CHECK(worst_ratio < max_ratio, "smooth spacing");
      VALVEFSI_CHECK(growth > 2, "stretched towards the walls");
    }
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  // the spacing grows by cosh^2(stretching) = 14.2 over each stretched zone; with n cells there,
  // neighbouring cells differ by about 14.2^(1/n): about 18 cells per zone give 1.16 on
  // average, 1.24 at most (the growth is fastest near the walls)
  check<2>({48, 80}, 1, 1.3);
  // coarse 3D tank without refinement: 3-9 cells per zone, ratios up to 2.3 (a usable tank
  // needs more cells; this checks the map in 3D)
  check<3>({24, 24, 60}, 0, 3.0);
}
