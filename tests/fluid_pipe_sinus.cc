// The pipe with a lobed sinus (the aortic root of the mechanical-valve scene): the wall radius
// is R (1 + b sin^2(pi xi) g(theta)), g = c + (1 - c) cos^2(3 (theta - theta0) / 2). Checks
// after 0-2 global refinements: every wall vertex (the refined ones placed by the manifold)
// lies on that surface to 1e-12 R; the volume integrated with a quadratic mapping converges
// to the exact one,
//   V = pi R^2 L + R^2 pi [b l (c + (1 - c) / 2) + b^2 (3 l / 8) (c^2 + c (1 - c)
//       + 3 (1 - c)^2 / 8)],
// (l the sinus length), at least at second order.
#include <valvefsi/fluid/grids.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>

#include <cmath>

#include "tests.h"

using namespace valvefsi;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  fluid::MeshParameters m;
  m.type              = "pipe";
  m.lower             = {0, 0, 0}; // read for every type
  m.upper             = {1, 1, 1};
  m.radius            = 12.7e-3;
  m.length            = 80e-3;
  m.axial_cells       = 16;
  m.sinus_start       = 20e-3;
  m.sinus_length      = 22e-3;
  m.sinus_bulge       = 0.35;
  m.sinus_commissure  = 0.3;
  m.sinus_orientation = 45;
  const double R = m.radius, b = m.sinus_bulge, c = m.sinus_commissure, l = m.sinus_length;
  const double exact = M_PI * R * R * m.length +
                       R * R * M_PI *
                         (b * l * (c + 0.5 * (1 - c)) +
                          b * b * (3 * l / 8) * (c * c + c * (1 - c) + 3 * (1 - c) * (1 - c) / 8));
  dealii::deallog << "exact volume " << std::setprecision(10) << exact << std::endl;
  double previous = 0;
  for (unsigned int r = 0; r <= 2; ++r)
    {
      dealii::Triangulation<3> tria;
      fluid::make_fluid_grid<3>(m, tria);
      tria.refine_global(r);
      double worst = 0;
      for (const auto &cell : tria.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == 0)
            for (const auto v : face->vertex_indices())
              {
                const auto  &p     = face->vertex(v);
                const double theta = std::atan2(p[2], p[1]);
                const double xi    = (p[0] - m.sinus_start) / l;
                const double s     = (xi > 0 && xi < 1) ? std::sin(M_PI * xi) : 0;
                const double k     = std::cos(1.5 * (theta - M_PI / 4));
                const double f     = 1 + b * s * s * (c + (1 - c) * k * k);
                worst              = std::max(worst, std::abs(std::hypot(p[1], p[2]) - R * f) / R);
              }
      const dealii::MappingQ<3> mapping(2);
      const dealii::FE_Q<3>     fe(1);
      const dealii::QGauss<3>   quadrature(4);
      dealii::FEValues<3>       fe_values(mapping, fe, quadrature, dealii::update_JxW_values);
      double                    volume = 0;
      for (const auto &cell : tria.active_cell_iterators())
        {
          fe_values.reinit(cell);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            volume += fe_values.JxW(q);
        }
      const double error = std::abs(volume - exact) / exact;
      dealii::deallog << r << " refinements: " << tria.n_active_cells()
                      << " cells, wall vertices off the surface " << std::scientific
                      << std::setprecision(1) << worst << ", volume error " << error;
      if (r > 0)
        dealii::deallog << ", rate " << std::fixed << std::setprecision(2)
                        << std::log2(previous / error);
      dealii::deallog << std::defaultfloat << std::endl;
      VALVEFSI_CHECK(worst < 1e-12, "wall vertices on the sinus surface");
      VALVEFSI_CHECK(r == 0 || previous / error > 4, "volume converges at second order or better");
      VALVEFSI_CHECK(r < 2 || error < 1e-3, "volume within 0.1 % at 2 refinements");
      previous = error;
    }
}
