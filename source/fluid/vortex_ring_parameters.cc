// Parameters of the vortex-ring tracker (fluid/vortex rings, postprocessor 'vortex rings').
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>

#include <cmath>

#include "fluid_parameters_internal.h"

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii::Patterns;

    void
    declare_vortex_ring_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("vortex rings");
      prm.declare_entry("track",
                        "false",
                        Bool(),
                        "Track the cores of vortex rings on a meridional plane (postprocessor "
                        "'vortex rings'): the out-of-plane vorticity is sampled on a uniform "
                        "grid of the plane at every monitor row; cores are its local extrema, "
                        "each core's boundary is where |omega| falls to 1/e of its peak (the "
                        "Burgers-vortex criterion of thesis 3.1.1); rings keep an identity from "
                        "row to row. Files vortex_ring_<id>.csv, vortex_ring_events.csv "
                        "(formation, pinch-off, merging, loss) and, with the fields, "
                        "vortex_plane_<step>.csv (the sampled omega_theta); columns ring_count "
                        "and leading_ring_s, _r, _circulation, _core_radius (the ring farthest "
                        "downstream among those with at least a quarter of the largest "
                        "circulation), window_circulation_positive and _negative (the "
                        "integral of omega_theta of each sign over the window).");
      prm.declare_entry("origin",
                        "0, 0, 0",
                        Anything(),
                        "The point s = r = 0 on the axis (e.g. the centre of the nozzle exit).");
      prm.declare_entry("axis direction",
                        "1, 0, 0",
                        Anything(),
                        "e_a: the ring axis (normalised). In the axisymmetric geometry x.");
      prm.declare_entry("radial direction",
                        "0, 1, 0",
                        Anything(),
                        "e_r: the direction of the meridional plane normal to the axis (3D; in "
                        "2D the normal of e_a with e_a x e_r = +z).");
      prm.declare_entry("axial range",
                        "0, 1",
                        Anything(),
                        "'s_min, s_max' of the sampled window along e_a (s_min < 0 reaches "
                        "into the nozzle: pinch-off is judged against s = 0).");
      prm.declare_entry("radial extent", "1", Double(0), "r_max of the window (r from 0).");
      prm.declare_entry("spacing",
                        "0.01",
                        Double(0),
                        "Spacing of the sampling grid (about the node spacing of the mesh).");
      prm.declare_entry("peak fraction",
                        "0.1",
                        Double(0, 1),
                        "A core's peak |omega| must reach this fraction of the strongest "
                        "core's (extrema next to samples outside the fluid, i.e. on walls, "
                        "are not cores).");
      prm.declare_entry("minimum vorticity",
                        "0",
                        Double(0),
                        "... and at least this absolute value [1/s].");
      prm.declare_entry("minimum core samples",
                        "9",
                        dealii::Patterns::Integer(1),
                        "A core's region (|omega| >= peak/e) must hold at least this many "
                        "samples; smaller extrema are wiggles of the discrete vorticity.");
      prm.declare_entry("match radius",
                        "0",
                        Double(0),
                        "A core continues a ring of the previous row if it lies within this "
                        "distance of the ring's predicted position (0: 10 spacings).");
      prm.declare_entry("pinch-off fraction",
                        "0.3678794412",
                        Double(0, 1),
                        "A ring has pinched off once the region around its core where |omega| "
                        "exceeds this fraction of its peak no longer reaches s <= 0 (default "
                        "1/e: the Burgers core boundary disconnected from the nozzle, the "
                        "criterion of thesis 4.4).");
      prm.declare_entry("signs",
                        "both",
                        Selection("both|positive|negative"),
                        "Which cores to track by the sign of omega_theta (positive: the "
                        "leading rings of a jet along +e_a; negative: stopping vortices).");
      prm.declare_entry("follow formation",
                        "false",
                        Bool(),
                        "Follow a ring from the start of its pulse: while it is the shear layer "
                        "rolling up at the nozzle's lip, without a vorticity maximum of its own "
                        "(the lip's wall maximum is not a core), the ring is the region of "
                        "|omega| above the core threshold ('peak fraction', 'minimum "
                        "vorticity') downstream of s = 0 that touches a wall within two "
                        "samples of the exit plane; its centre is that region's circulation "
                        "centroid, its circulation the region's (column 'attached' = 1 in "
                        "vortex_ring_<id>.csv). Once the region holds a core's peak, that core "
                        "continues the ring. Needed for the formation-included speed (FI) of "
                        "thesis 4.4 at low Reynolds numbers, where the roll-up has no maximum "
                        "of its own until it pinches off.");
      prm.declare_entry("gap rows",
                        "0",
                        dealii::Patterns::Integer(0, 100),
                        "A ring that no core continues stays expected for up to this many "
                        "monitor rows, its position extrapolated with its last velocity, "
                        "before it is lost or merged; this bridges rows where its core dips "
                        "below the "
                        "threshold or lies inside a stronger neighbour's 1/e region (the "
                        "trailing layer of a pulsed jet after the stroke). 0: lost at once.");
      prm.declare_entry("record planes",
                        "false",
                        Bool(),
                        "Append every sampled plane to vortex_planes.bin (a text header line, "
                        "then per sample its time as a double and omega_theta at the ns x nr "
                        "samples as float32, s-major, NaN outside the fluid), so that the "
                        "tracker can be run again on a finished run with other settings "
                        "(valvefsi-retrack). About 4 ns nr bytes per monitor row.");
      prm.leave_subsection();
    }

    VortexRingParameters
    parse_vortex_ring_parameters(dealii::ParameterHandler &prm, const unsigned int dim)
    {
      VortexRingParameters v;
      const std::string    key = "fluid/vortex rings/";
      prm.enter_subsection("vortex rings");
      v.enabled         = prm.get_bool("track");
      const auto vector = [&](const std::string &name, const bool unit) {
        auto x = parse_numbers(prm.get(name), key + name);
        if (x.size() < dim)
          throw InputError("parameter '" + key + name + "': needs " + std::to_string(dim) +
                           " numbers");
        x.resize(dim);
        if (unit)
          {
            double n = 0;
            for (const double c : x)
              n += c * c;
            n = std::sqrt(n);
            if (!(n > 0))
              throw InputError("parameter '" + key + name + "': the zero vector has no direction");
            for (double &c : x)
              c /= n;
          }
        return x;
      };
      v.origin = vector("origin", false);
      v.axis   = vector("axis direction", true);
      if (dim == 3)
        {
          v.radial = vector("radial direction", true);
          // the radial direction: its part normal to the axis
          double dot = 0;
          for (unsigned int d = 0; d < 3; ++d)
            dot += v.radial[d] * v.axis[d];
          double n = 0;
          for (unsigned int d = 0; d < 3; ++d)
            {
              v.radial[d] -= dot * v.axis[d];
              n += v.radial[d] * v.radial[d];
            }
          if (!(std::sqrt(n) > 1e-8))
            throw InputError("parameter '" + key +
                             "radial direction': parallel to the axis direction");
          for (double &c : v.radial)
            c /= std::sqrt(n);
        }
      else
        v.radial = {-v.axis[1], v.axis[0]};
      const auto range = parse_numbers(prm.get("axial range"), key + "axial range");
      if (range.size() != 2 || !(range[1] > range[0]))
        throw InputError("parameter '" + key +
                         "axial range': needs 's_min, s_max' with s_min < "
                         "s_max");
      v.s_min             = range[0];
      v.s_max             = range[1];
      v.r_max             = prm.get_double("radial extent");
      v.spacing           = prm.get_double("spacing");
      v.peak_fraction     = prm.get_double("peak fraction");
      v.minimum_vorticity = prm.get_double("minimum vorticity");
      v.match_radius      = prm.get_double("match radius");
      v.minimum_samples   = prm.get_integer("minimum core samples");
      v.pinch_fraction    = prm.get_double("pinch-off fraction");
      v.signs             = prm.get("signs");
      v.record_planes     = prm.get_bool("record planes");
      v.follow_formation  = prm.get_bool("follow formation");
      v.gap_rows          = prm.get_integer("gap rows");
      prm.leave_subsection();
      if (v.enabled)
        {
          if (!(v.spacing > 0 && v.r_max > 0))
            throw InputError("fluid/vortex rings: 'spacing' and 'radial extent' must be > 0");
          const double n = (v.s_max - v.s_min) / v.spacing * (v.r_max / v.spacing);
          if (n > 4e6)
            throw InputError("fluid/vortex rings: the window has " + std::to_string(n) +
                             " sampling points (more than 4e6); raise 'spacing'");
        }
      if (v.match_radius == 0)
        v.match_radius = 10 * v.spacing;
      return v;
    }
  } // namespace fluid
} // namespace valvefsi
