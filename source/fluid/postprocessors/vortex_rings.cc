// Postprocessor "vortex rings": the cores of vortex rings on a meridional plane, followed through
// time with an identity. At every monitor row the out-of-plane (azimuthal) vorticity is sampled on
// a uniform grid of the plane; a core is a local extremum of it, its boundary the connected region
// around the extremum where |omega| >= |omega_peak| / e (the Burgers-vortex criterion of thesis
// 3.1.1, exact for a Lamb-Oseen or Burgers vortex), its centre the peak (refined by a parabola
// through the neighbouring samples), its circulation the integral of omega over that region.
// Rings are matched to the cores of the previous row by their predicted positions; formation,
// pinch-off (the region above a fraction of the peak no longer reaches the exit plane s = 0 or
// the window's upstream edge), merging (pairing) and loss are events.
#include <valvefsi/core/output.h>

#include <valvefsi/fluid/postprocessor.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <istream>
#include <limits>
#include <numeric>
#include <ostream>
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
        , ns(static_cast<unsigned int>(std::floor((v.s_max - v.s_min) / v.spacing + 1e-9)) + 1)
        , nr(static_cast<unsigned int>(std::floor(v.r_max / v.spacing + 1e-9)) + 1)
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
        points.reserve(ns * nr);
        for (unsigned int i = 0; i < ns; ++i)
          for (unsigned int j = 0; j < nr; ++j)
            points.push_back(origin + s_of(i) * e_axis + r_of(j) * e_radial);
      }
      static bool
      implied(const FluidParameters &p)
      {
        return p.vortex_rings.enabled;
      }
      std::vector<std::string>
      columns() const override
      {
        return {"ring_count",
                "leading_ring_s",
                "leading_ring_r",
                "leading_ring_circulation",
                "leading_ring_core_radius",
                "window_circulation_positive",
                "window_circulation_negative"};
      }
      void
      execute(const NavierStokes<dim> &solver,
              const FlowQuantities<dim> &,
              std::vector<double> &row) override
      {
        const double t = solver.time();
        if (t <= last_time && have_rows)
          {
            // the same state again (a final row after the last regular one): no new samples
            push_columns(row);
            return;
          }
        const auto gradients = solver.velocity_gradients(points);
        omega.assign(points.size(), 0.);
        outside.assign(points.size(), 0);
        for (unsigned int k = 0; k < points.size(); ++k)
          {
            const auto  &g = gradients[k];
            const double w = dim == 2 ? g[1][0] - g[0][1]
                                      : (g[dim - 1][1] - g[1][dim - 1]) * e_normal[0] +
                                          (g[0][dim - 1] - g[dim - 1][0]) * e_normal[1] +
                                          (g[1][0] - g[0][1]) * e_normal[dim - 1];
            omega[k]       = std::isfinite(w) ? w : 0.;
            outside[k]     = !std::isfinite(w);
          }
        track(t, find_cores());
        last_time = t;
        have_rows = true;
        push_columns(row);
      }
      void
      write_files(const NavierStokes<dim> &solver,
                  const std::string       &directory,
                  const bool               is_root) const override
      {
        if (!is_root)
          return;
        // the sampled plane of the last row: s, r, omega_theta (0 outside the fluid)
        if (!omega.empty())
          {
            std::ostringstream out;
            out << std::setprecision(8) << "s,r,omega\n";
            for (unsigned int i = 0; i < ns; ++i)
              for (unsigned int j = 0; j < nr; ++j)
                out << s_of(i) << "," << r_of(j) << "," << w(i, j) << "\n";
            std::ostringstream name;
            name << directory << "/vortex_plane_" << std::setw(6) << std::setfill('0')
                 << solver.step_number() << ".csv";
            write_file_atomically(name.str(), out.str());
          }
        for (const auto &ring : rings)
          {
            std::ostringstream out;
            out << std::setprecision(10)
                << "t,s,r,peak_vorticity,circulation,core_radius,core_area,pinched_off\n";
            for (const auto &c : ring.history)
              out << c.t << "," << c.s << "," << c.r << "," << c.peak << "," << c.circulation << ","
                  << std::sqrt(c.area / M_PI) << "," << c.area << "," << c.pinched << "\n";
            write_file_atomically(directory + "/vortex_ring_" + std::to_string(ring.id) + ".csv",
                                  out.str());
          }
        std::ostringstream out;
        out << std::setprecision(10) << "t,ring,event,other_ring,s,r\n";
        for (const auto &e : events)
          out << e.t << "," << e.ring << "," << e.what << "," << e.other << "," << e.s << "," << e.r
              << "\n";
        write_file_atomically(directory + "/vortex_ring_events.csv", out.str());
      }
      void
      save(std::ostream &out) const override
      {
        out << std::setprecision(17) << "vortex_rings " << rings.size() << " " << events.size()
            << " " << last_id << " " << last_time << " " << have_rows << "\n";
        for (const auto &ring : rings)
          {
            out << ring.id << " " << ring.sign << " " << ring.active << " " << ring.pinched << " "
                << ring.history.size() << "\n";
            for (const auto &c : ring.history)
              out << c.t << " " << c.s << " " << c.r << " " << c.peak << " " << c.circulation << " "
                  << c.area << " " << c.pinched << "\n";
          }
        for (const auto &e : events)
          out << e.t << " " << e.ring << " " << e.what << " " << e.other << " " << e.s << " " << e.r
              << "\n";
      }
      void
      load(std::istream &in) override
      {
        std::string  tag;
        std::size_t  n_rings = 0, n_events = 0;
        unsigned int id = 0;
        in >> tag >> n_rings >> n_events >> id >> last_time >> have_rows;
        AssertThrow(in && tag == "vortex_rings",
                    ExcMessage("checkpoint: no state of the vortex-ring tracker"));
        last_id = id;
        rings.assign(n_rings, Ring());
        for (auto &ring : rings)
          {
            std::size_t n = 0;
            in >> ring.id >> ring.sign >> ring.active >> ring.pinched >> n;
            ring.history.resize(n);
            for (auto &c : ring.history)
              in >> c.t >> c.s >> c.r >> c.peak >> c.circulation >> c.area >> c.pinched;
          }
        events.assign(n_events, Event());
        for (auto &e : events)
          in >> e.t >> e.ring >> e.what >> e.other >> e.s >> e.r;
        AssertThrow(in, ExcMessage("checkpoint: the vortex-ring tracker's state is truncated"));
      }

    private:
      struct Core
      {
        double t = 0, s = 0, r = 0, peak = 0, circulation = 0, area = 0;
        bool   pinched = false;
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
      double
      w(const unsigned int i, const unsigned int j) const
      {
        return omega[i * nr + j];
      }

      /// The cores of the sampled field, strongest first.
      std::vector<Core>
      find_cores() const
      {
        // candidates: extrema of omega over their 5 x 5 neighbourhood, two samples away from
        // the window's edges but the axis (a maximum on an edge is the cut's), with no sample
        // outside the fluid in that neighbourhood (a maximum there is a wall's)
        std::vector<unsigned int> candidates;
        double                    strongest = 0;
        for (unsigned int i = 2; i + 2 < ns; ++i)
          for (unsigned int j = 1; j + 2 < nr; ++j)
            {
              const double x = w(i, j);
              if (x == 0 || (v.signs == "positive" && x < 0) || (v.signs == "negative" && x > 0))
                continue;
              bool extremum = true;
              for (int di = -2; di <= 2 && extremum; ++di)
                for (int dj = -2; dj <= 2 && extremum; ++dj)
                  {
                    if ((di == 0 && dj == 0) || int(j) + dj < 0)
                      continue;
                    const unsigned int k = (i + di) * nr + (j + dj), me = i * nr + j;
                    const double       y = omega[k];
                    // ties go to the lower index
                    extremum = !outside[k] && (x > 0 ? (x > y || (x == y && me < k))
                                                     : (x < y || (x == y && me < k)));
                  }
              if (extremum)
                {
                  candidates.push_back(i * nr + j);
                  strongest = std::max(strongest, std::abs(x));
                }
            }
        // the weak ones: below the fraction of the strongest core or the absolute floor
        const double threshold = std::max(v.peak_fraction * strongest, v.minimum_vorticity);
        candidates.erase(std::remove_if(candidates.begin(),
                                        candidates.end(),
                                        [&](unsigned int k) {
                                          return std::abs(omega[k]) < threshold;
                                        }),
                         candidates.end());
        std::sort(candidates.begin(), candidates.end(), [&](unsigned int a, unsigned int b) {
          return std::abs(omega[a]) > std::abs(omega[b]);
        });
        std::vector<int>  label(omega.size(), -1);
        std::vector<Core> cores;
        const double      h2 = v.spacing * v.spacing;
        for (const unsigned int c : candidates)
          {
            if (label[c] >= 0)
              continue; // inside the region of a stronger core
            const double peak  = omega[c];
            const int    index = static_cast<int>(cores.size());
            Core         core;
            core.peak         = peak;
            const auto region = fill(c, std::abs(peak) / M_E, peak > 0, &label, index);
            if (region.size() < v.minimum_samples)
              continue; // a wiggle, not a core (its samples stay claimed)
            core.area = region.size() * h2;
            for (const unsigned int k : region)
              core.circulation += omega[k] * h2;
            // the centre: a parabola through the peak and its neighbours in s and in r
            const unsigned int i = c / nr, j = c % nr;
            const auto         vertex = [](double a, double b, double e) {
              const double curvature = a - 2 * b + e;
              return curvature != 0 ? std::clamp(0.5 * (a - e) / curvature, -0.5, 0.5) : 0.;
            };
            core.s = s_of(i) + v.spacing * vertex(w(i - 1, j), w(i, j), w(i + 1, j));
            core.r =
              r_of(j) + v.spacing * vertex(j > 0 ? w(i, j - 1) : w(i, j + 1), w(i, j), w(i, j + 1));
            // pinch-off: the region above a small fraction of the peak no longer reaches the
            // exit plane (or the window's upstream edge)
            bool reaches = false;
            for (const unsigned int k : fill(c, v.pinch_fraction * std::abs(peak), peak > 0))
              if (k / nr == 0 || s_of(k / nr) <= 0)
                {
                  reaches = true;
                  break;
                }
            core.pinched = !reaches;
            cores.push_back(core);
          }
        return cores;
      }

      /// The samples connected to @p start (4-neighbours) with omega of the start's sign and
      /// |omega| >= @p level; with @p label, unlabelled ones only, labelled @p index.
      std::vector<unsigned int>
      fill(const unsigned int start,
           const double       level,
           const bool         positive,
           std::vector<int>  *label = nullptr,
           const int          index = 0) const
      {
        std::vector<char>         seen(omega.size(), 0);
        std::vector<unsigned int> stack = {start}, region;
        seen[start]                     = 1;
        while (!stack.empty())
          {
            const unsigned int k = stack.back();
            stack.pop_back();
            region.push_back(k);
            if (label)
              (*label)[k] = index;
            const unsigned int i = k / nr, j = k % nr;
            const auto         visit = [&](const unsigned int m) {
              if (seen[m] || (label && (*label)[m] >= 0))
                return;
              const double x = omega[m];
              if ((positive ? x : -x) >= level)
                {
                  seen[m] = 1;
                  stack.push_back(m);
                }
            };
            if (i > 0)
              visit(k - nr);
            if (i + 1 < ns)
              visit(k + nr);
            if (j > 0)
              visit(k - 1);
            if (j + 1 < nr)
              visit(k + 1);
          }
        return region;
      }

      void
      track(const double t, std::vector<Core> cores)
      {
        for (auto &c : cores)
          c.t = t;
        // each active ring's predicted position: the last one moved on at its last velocity
        std::vector<std::pair<double, double>> predicted(rings.size());
        for (unsigned int k = 0; k < rings.size(); ++k)
          {
            const auto &h = rings[k].history;
            double      s = h.back().s, r = h.back().r;
            if (h.size() >= 2 && h.back().t > h[h.size() - 2].t)
              {
                const double dt = h.back().t - h[h.size() - 2].t;
                s += (h.back().s - h[h.size() - 2].s) / dt * (t - h.back().t);
                r += (h.back().r - h[h.size() - 2].r) / dt * (t - h.back().t);
              }
            predicted[k] = {s, r};
          }
        // greedy matching by distance
        struct Pair
        {
          double       distance;
          unsigned int ring, core;
        };
        std::vector<Pair> pairs;
        for (unsigned int k = 0; k < rings.size(); ++k)
          if (rings[k].active)
            for (unsigned int c = 0; c < cores.size(); ++c)
              if (cores[c].sign() == rings[k].sign)
                {
                  const double d =
                    std::hypot(cores[c].s - predicted[k].first, cores[c].r - predicted[k].second);
                  if (d <= v.match_radius)
                    pairs.push_back({d, k, c});
                }
        std::sort(pairs.begin(), pairs.end(), [](const Pair &a, const Pair &b) {
          return a.distance < b.distance;
        });
        std::vector<int> ring_of_core(cores.size(), -1), core_of_ring(rings.size(), -1);
        for (const auto &p : pairs)
          if (ring_of_core[p.core] < 0 && core_of_ring[p.ring] < 0)
            {
              ring_of_core[p.core] = p.ring;
              core_of_ring[p.ring] = p.core;
            }
        const unsigned int n_before = rings.size();
        for (unsigned int k = 0; k < n_before; ++k)
          {
            auto &ring = rings[k];
            if (!ring.active)
              continue;
            if (core_of_ring[k] >= 0)
              {
                const Core &c = cores[core_of_ring[k]];
                ring.history.push_back(c);
                if (c.pinched && !ring.pinched)
                  {
                    ring.pinched = true;
                    events.push_back({t, ring.id, "pinch-off", 0, c.s, c.r});
                  }
                continue;
              }
            // lost: merged into a ring of the same sign close to where this one was expected
            ring.active          = false;
            unsigned int into    = 0;
            double       nearest = 2 * v.match_radius;
            for (unsigned int m = 0; m < n_before; ++m)
              if (m != k && core_of_ring[m] >= 0 && rings[m].sign == ring.sign)
                {
                  const Core  &c = cores[core_of_ring[m]];
                  const double d = std::hypot(c.s - predicted[k].first, c.r - predicted[k].second);
                  if (d < nearest)
                    {
                      nearest = d;
                      into    = rings[m].id;
                    }
                }
            events.push_back({t,
                              ring.id,
                              into > 0 ? "merged" : "lost",
                              into,
                              ring.history.back().s,
                              ring.history.back().r});
          }
        for (unsigned int c = 0; c < cores.size(); ++c)
          if (ring_of_core[c] < 0)
            {
              Ring ring;
              ring.id      = ++last_id;
              ring.sign    = cores[c].sign();
              ring.pinched = cores[c].pinched;
              ring.history.push_back(cores[c]);
              rings.push_back(ring);
              events.push_back({t, ring.id, "formed", 0, cores[c].s, cores[c].r});
              if (ring.pinched)
                events.push_back({t, ring.id, "pinch-off", 0, cores[c].s, cores[c].r});
            }
      }

      void
      push_columns(std::vector<double> &row) const
      {
        // the leading ring: of the active rings with at least a quarter of the largest
        // circulation among them, the one farthest downstream
        const double nan     = std::numeric_limits<double>::quiet_NaN();
        unsigned int count   = 0;
        double       largest = 0;
        for (const auto &ring : rings)
          if (ring.active && ring.history.back().t == last_time)
            {
              ++count;
              largest = std::max(largest, std::abs(ring.history.back().circulation));
            }
        row.push_back(count);
        const Core *lead = nullptr;
        for (const auto &ring : rings)
          if (ring.active && ring.history.back().t == last_time &&
              std::abs(ring.history.back().circulation) >= 0.25 * largest &&
              (lead == nullptr || ring.history.back().s > lead->s))
            lead = &ring.history.back();
        if (lead != nullptr)
          {
            row.push_back(lead->s);
            row.push_back(lead->r);
            row.push_back(lead->circulation);
            row.push_back(std::sqrt(lead->area / M_PI));
          }
        else
          row.insert(row.end(), {nan, nan, nan, nan});
        // the circulation of the window, of each sign: the integral of omega_theta over the
        // sampled part of the meridional plane (midpoint rule on the samples)
        double positive = 0, negative = 0;
        for (const double x : omega)
          (x > 0 ? positive : negative) += x * v.spacing * v.spacing;
        row.push_back(positive);
        row.push_back(negative);
      }

      const VortexRingParameters v;
      const unsigned int         ns, nr;
      Tensor<1, dim>             e_axis, e_radial;
      double                     e_normal[3] = {0, 0, 1};
      std::vector<Point<dim>>    points;
      std::vector<double>        omega;
      std::vector<char>          outside; // the sample is not in the fluid
      std::vector<Ring>          rings;
      std::vector<Event>         events;
      unsigned int               last_id   = 0;
      double                     last_time = 0;
      bool                       have_rows = false;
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
