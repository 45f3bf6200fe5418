// The closed valve of the generator ('coaptation height' > 0): every free-edge vertex lies at
// R sin(gap/2) from the line where its leaflet meets a neighbour (so that neighbouring free
// edges are R sin(gap/2) * 2 apart along their whole length), the row below the free edge
// hangs vertically under it (the coaptation band), the band is c H high at the leaflet's
// middle, and the net passes the mesh checks.
#include <valvefsi/shell/mesh_generators.h>

#include <algorithm>

#include "tests.h"

using namespace valvefsi::shell;

int
main()
{
  initlog(6);
  generators::ValveGeometry g;
  g.n_across              = 12;
  g.n_along               = 8;
  g.commissure_gap        = 0.5;
  g.free_edge_rise        = 0.15;
  g.coaptation_height     = 0.3;
  const SurfaceMesh valve = generators::bioprosthetic_valve(g);
  valve.validate("valve_generator");

  const int    columns = g.n_across + 1, per_leaflet = columns * (g.n_along + 1);
  const double delta      = g.radius * std::sin(0.5 * g.commissure_gap * M_PI / 180.);
  double       line_error = 0., band_error = 0., middle_band = 0.;
  for (int k = 0; k < 3; ++k)
    {
      const double phi_c = 2. * M_PI / 3. * k;
      auto         at    = [&](const int row, const int i) {
        return valve.vertices[k * per_leaflet + row * columns + i];
      };
      for (int i = 0; i < columns; ++i)
        {
          const auto  &F = at(g.n_along, i);
          const double s = 2. * i / g.n_across - 1.;
          // distance to the meeting line on the vertex's half of the leaflet
          const double alpha = phi_c + (s < 0. ? -1. : 1.) * M_PI / 3.;
          const double d     = std::abs(-F[0] * std::sin(alpha) + F[1] * std::cos(alpha));
          if (i != g.n_across / 2) // the middle vertex is where the two lines meet
            line_error = std::max(line_error, std::abs(d - delta) / delta);
          const auto &below = at(g.n_along - 1, i);
          band_error =
            std::max(band_error, std::hypot(below[0] - F[0], below[1] - F[1]) / g.radius);
        }
      // the band at the middle column reaches c H below the free edge; the rows of the band
      // are those whose xy equals the free edge's
      const int middle = g.n_across / 2;
      int       row    = g.n_along;
      while (row > 0 &&
             std::hypot(at(row - 1, middle)[0] - at(g.n_along, middle)[0],
                        at(row - 1, middle)[1] - at(g.n_along, middle)[1]) < 1e-12 * g.radius)
        --row;
      middle_band = std::max(middle_band, at(g.n_along, middle)[2] - at(row, middle)[2]);
    }
  dealii::deallog << "free-edge vertices off R sin(gap/2) from the meeting lines: max relative "
                  << line_error << std::endl;
  dealii::deallog << "row below the free edge: max horizontal offset / R " << band_error
                  << std::endl;
  dealii::deallog << "band rows at the middle reach " << middle_band / g.height
                  << " H below the free edge (band c H = " << g.coaptation_height << " H)"
                  << std::endl;
  VALVEFSI_CHECK(line_error < 1e-9, "free edges on the lines of the three-pointed star");
  VALVEFSI_CHECK(band_error < 1e-12, "the coaptation band hangs vertically");
  // the rows are spaced evenly in t: the lowest band row is within one row of c H
  VALVEFSI_CHECK(middle_band <= g.coaptation_height * g.height * (1. + 1e-12) && middle_band > 0.,
                 "band rows lie within the band");

  // the default (coaptation height 0) keeps the bowed free edge: its middle vertex is at
  // (1 - reach) of the chord midpoint's radius R/2 from the axis
  generators::ValveGeometry d;
  d.n_across                = 12;
  d.n_along                 = 8;
  const SurfaceMesh bowed   = generators::bioprosthetic_valve(d);
  const auto       &mid     = bowed.vertices[d.n_along * (d.n_across + 1) + d.n_across / 2];
  const double      r_mid   = std::hypot(mid[0], mid[1]);
  const double      r_chord = d.radius * std::cos((60. - 0.5 * d.commissure_gap) * M_PI / 180.);
  dealii::deallog << "default free edge: middle at " << r_mid / r_chord
                  << " of the chord midpoint's radius (1 - reach = " << 1. - d.free_edge_reach
                  << ")" << std::endl;
  VALVEFSI_CHECK(std::abs(r_mid / r_chord - (1. - d.free_edge_reach)) < 1e-9,
                 "default free edge unchanged");
  return 0;
}
