// Postprocessor "vortex rings": samples the out-of-plane (azimuthal) vorticity on a uniform grid
// of a meridional plane at every monitor row and hands it to the RingTracker (ring_tracker.h):
// cores, their 1/e regions, the forming ring attached to the nozzle, identities, events. Writes
// the tracker's files with the fields and, with 'record planes', appends every sampled plane to
// vortex_planes.bin for valvefsi --retrack.
#include <valvefsi/core/output.h>

#include <valvefsi/fluid/postprocessor.h>
#include <valvefsi/fluid/ring_tracker.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    template <int dim>
    class VortexRingsPostprocessor : public Postprocessor<dim>
    {
    public:
      explicit VortexRingsPostprocessor(const FluidParameters &p)
        : v(p.vortex_rings)
        , tracker(v)
      {
        const Point<dim> origin = to_point<dim>(v.origin);
        for (unsigned int d = 0; d < dim; ++d)
          {
            e_axis[d]   = v.axis[d];
            e_radial[d] = v.radial[d];
          }
        if (dim == 3)
          {
            const Tensor<1, 3> a({v.axis[0], v.axis[1], v.axis[2]}),
              r({v.radial[0], v.radial[1], v.radial[2]});
            const Tensor<1, 3> n = cross_product_3d(a, r);
            for (unsigned int d = 0; d < 3; ++d)
              e_normal[d] = n[d];
          }
        points.reserve(tracker.n_s() * tracker.n_r());
        for (unsigned int i = 0; i < tracker.n_s(); ++i)
          for (unsigned int j = 0; j < tracker.n_r(); ++j)
            points.push_back(origin + tracker.s_of(i) * e_axis + tracker.r_of(j) * e_radial);
      }
      static bool
      implied(const FluidParameters &p)
      {
        return p.vortex_rings.enabled;
      }
      std::vector<std::string>
      columns() const override
      {
        return RingTracker::columns();
      }
      void
      execute(const NavierStokes<dim> &solver,
              const FlowQuantities<dim> &,
              std::vector<double> &row) override
      {
        const double t = solver.time();
        if (t <= tracker.last_time() && tracker.has_samples())
          {
            // the same state again (a final row after the last regular one): no new samples
            tracker.push_columns(row);
            return;
          }
        const auto          gradients = solver.velocity_gradients(points);
        std::vector<double> omega(points.size(), 0.);
        std::vector<char>   outside(points.size(), 0);
        for (unsigned int k = 0; k < points.size(); ++k)
          {
            const auto  &g = gradients[k];
            const double w = dim == 2 ? g[1][0] - g[0][1]
                                      : (g[dim - 1][1] - g[1][dim - 1]) * e_normal[0] +
                                          (g[0][dim - 1] - g[dim - 1][0]) * e_normal[1] +
                                          (g[1][0] - g[0][1]) * e_normal[dim - 1];
            omega[k]       = w;
            outside[k]     = !std::isfinite(w); // add_sample ignores these samples
          }
        tracker.add_sample(t, omega, outside);
        if (v.record_planes)
          {
            // one record: t (double), then omega_theta (float32, NaN outside the fluid)
            const std::size_t start = planes.size();
            planes.resize(start + sizeof(double) + omega.size() * sizeof(float));
            std::memcpy(&planes[start], &t, sizeof(double));
            std::vector<float> x(omega.size());
            for (unsigned int k = 0; k < omega.size(); ++k)
              x[k] = outside[k] ? std::numeric_limits<float>::quiet_NaN() : float(omega[k]);
            std::memcpy(&planes[start + sizeof(double)], x.data(), x.size() * sizeof(float));
          }
        tracker.push_columns(row);
      }
      void
      write_files(const NavierStokes<dim> &solver,
                  const std::string       &directory,
                  const bool               is_root) const override
      {
        if (!is_root)
          {
            planes.clear();
            return;
          }
        if (v.record_planes && !planes.empty())
          {
            // appended: a restart writes the rows after its checkpoint again, which a reader
            // drops by their times (not increasing)
            const std::string name   = directory + "/vortex_planes.bin";
            const bool        exists = std::ifstream(name).good();
            std::ofstream     file(name, std::ios::binary | std::ios::app);
            if (!exists)
              file << std::setprecision(17) << "valvefsi vortex planes 1 ns " << tracker.n_s()
                   << " nr " << tracker.n_r() << " s_min " << v.s_min << " spacing " << v.spacing
                   << "\n";
            file.write(planes.data(), planes.size());
            AssertThrow(file, ExcMessage("cannot append to " + name));
            planes.clear();
          }
        // the sampled plane of the last row: s, r, omega_theta (0 outside the fluid)
        if (tracker.has_samples())
          {
            std::ostringstream name;
            name << directory << "/vortex_plane_" << std::setw(6) << std::setfill('0')
                 << solver.step_number() << ".csv";
            write_file_atomically(name.str(), tracker.plane_csv());
          }
        tracker.write_ring_files(directory);
      }
      void
      save(std::ostream &out) const override
      {
        tracker.save(out);
      }
      void
      load(std::istream &in) override
      {
        tracker.load(in);
      }

    private:
      const VortexRingParameters v;
      RingTracker                tracker;
      Tensor<1, dim>             e_axis, e_radial;
      double                     e_normal[3] = {0, 0, 1};
      std::vector<Point<dim>>    points;
      mutable std::vector<char>  planes; // records not yet appended to vortex_planes.bin
    };

    VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(
      VortexRingsPostprocessor,
      "vortex rings",
      85,
      "fluid/vortex rings/track = true",
      "cores of vortex rings on a meridional plane: columns ring_count, leading_ring_s, "
      "leading_ring_r, leading_ring_circulation, leading_ring_core_radius, window_circulation_positive, "
      "window_circulation_negative; files "
      "vortex_ring_<id>.csv, vortex_ring_events.csv.")
  } // namespace fluid
} // namespace valvefsi
