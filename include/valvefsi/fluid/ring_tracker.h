// The vortex-ring tracker on a sampled meridional plane, independent of the flow solver: the
// postprocessor 'vortex rings' feeds it the sampled out-of-plane vorticity of every monitor row,
// and 'valvefsi --retrack' feeds it the planes a run recorded (vortex_planes.bin).
#ifndef valvefsi_fluid_ring_tracker_h
#define valvefsi_fluid_ring_tracker_h

#include <valvefsi/fluid/fluid_parameters.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace fluid
  {
    /**
     * Cores of vortex rings on a uniform ns x nr grid of the (s, r) plane, s-major, followed
     * through time with an identity.
     *
     * A core is a local extremum of omega over its 5 x 5 neighbourhood away from walls; its
     * boundary the connected region where |omega| >= |peak| / e (the Burgers criterion of
     * thesis 3.1.1); its centre the peak refined by parabolas; its circulation the integral of
     * omega over the region. With 'follow formation', a ring that is still the rolling-up
     * shear layer of the nozzle is represented by the region of |omega| above the core
     * threshold connected to the walls at the exit plane: its centre is the extremum in that
     * region, not yet pinched off, with the largest circulation or, without one, the region's
     * circulation centroid (then its circulation is the region's). Rings are matched
     * to the previous row's by their predicted positions; formation, pinch-off, merging and
     * loss are events.
     */
    class RingTracker
    {
    public:
      struct Core
      {
        double t = 0, s = 0, r = 0, peak = 0, circulation = 0, area = 0;
        bool   pinched  = false;
        bool   attached = false; ///< the forming ring: the region attached to the nozzle
        int
        sign() const
        {
          return peak > 0 ? 1 : -1;
        }
      };
      struct Ring
      {
        unsigned int      id     = 0;
        int               sign   = 1;
        bool              active = true, pinched = false;
        unsigned int      missed = 0; ///< rows without a core since the last one
        std::vector<Core> history;
      };
      struct Event
      {
        double       t    = 0;
        unsigned int ring = 0;
        std::string  what;
        unsigned int other = 0;
        double       s = 0, r = 0;
      };

      explicit RingTracker(const VortexRingParameters &parameters);

      unsigned int
      n_s() const
      {
        return ns;
      }
      unsigned int
      n_r() const
      {
        return nr;
      }
      double
      s_of(const unsigned int i) const
      {
        return v.s_min + i * v.spacing;
      }
      double
      r_of(const unsigned int j) const
      {
        return j * v.spacing;
      }

      /// One sampled plane at time @p t: omega_theta at the ns x nr samples (s-major) and
      /// whether each sample lies outside the fluid (then its omega is ignored).
      void
      add_sample(double t, const std::vector<double> &omega, const std::vector<char> &outside);

      double
      last_time() const
      {
        return time;
      }
      bool
      has_samples() const
      {
        return have_samples;
      }
      const std::vector<double> &
      omega() const
      {
        return w_;
      }
      const std::vector<Ring> &
      rings() const
      {
        return rings_;
      }
      const std::vector<Event> &
      events() const
      {
        return events_;
      }

      /// The monitor columns: active ring count, the leading ring's s, r, circulation and core
      /// radius (NaN without one), the window's circulation of each sign.
      static std::vector<std::string>
      columns();
      void
      push_columns(std::vector<double> &row) const;

      /// vortex_ring_<id>.csv per ring and vortex_ring_events.csv into @p directory.
      void
      write_ring_files(const std::string &directory) const;
      /// The last sampled plane as CSV (s, r, omega).
      std::string
      plane_csv() const;

      void
      save(std::ostream &out) const;
      void
      load(std::istream &in);

    private:
      double
      w(const unsigned int i, const unsigned int j) const
      {
        return w_[i * nr + j];
      }
      std::vector<Core>
      find_cores() const;
      std::vector<unsigned int>
      fill(unsigned int      start,
           double            level,
           bool              positive,
           std::vector<int> *label           = nullptr,
           int               index           = 0,
           bool              downstream_only = false) const;
      void
      track(double t, std::vector<Core> cores);

      const VortexRingParameters v;
      const unsigned int         ns, nr;
      std::vector<double>        w_;
      std::vector<char>          outside;
      std::vector<Ring>          rings_;
      std::vector<Event>         events_;
      unsigned int               last_id      = 0;
      double                     time         = 0;
      bool                       have_samples = false;
    };

    /**
     * Runs the tracker with @p parameters on the planes recorded in
     * @p directory/vortex_planes.bin ('record planes') and writes its ring and event files
     * into @p output_directory (records whose time does not increase, written again after a
     * restart, are skipped). Returns the number of planes read; throws InputError when the file
     * is missing, malformed or recorded on another grid.
     */
    unsigned int
    retrack_recorded_planes(const VortexRingParameters &parameters,
                            const std::string          &directory,
                            const std::string          &output_directory);
  } // namespace fluid
} // namespace valvefsi

#endif
