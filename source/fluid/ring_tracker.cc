// The vortex-ring tracker on a sampled meridional plane (see ring_tracker.h): cores, their
// regions, the forming ring attached to the nozzle, matching through time, events, files.
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>

#include <valvefsi/fluid/ring_tracker.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>

namespace valvefsi
{
  namespace fluid
  {
    RingTracker::RingTracker(const VortexRingParameters &p)
      : v(p)
      , ns(static_cast<unsigned int>(std::floor((v.s_max - v.s_min) / v.spacing + 1e-9)) + 1)
      , nr(static_cast<unsigned int>(std::floor(v.r_max / v.spacing + 1e-9)) + 1)
    {}

    void
    RingTracker::add_sample(const double               t,
                            const std::vector<double> &omega,
                            const std::vector<char>   &out)
    {
      AssertThrow(omega.size() == std::size_t(ns) * nr && out.size() == omega.size(),
                  dealii::ExcMessage("vortex rings: a plane of the wrong size"));
      w_      = omega;
      outside = out;
      for (std::size_t k = 0; k < w_.size(); ++k)
        if (outside[k] || !std::isfinite(w_[k]))
          {
            w_[k]      = 0;
            outside[k] = 1;
          }
      track(t, find_cores());
      time         = t;
      have_samples = true;
    }

    std::vector<RingTracker::Core>
    RingTracker::find_cores() const
    {
      // candidates: extrema of omega over their 5 x 5 neighbourhood, two samples away from
      // the window's edges but the axis (a maximum on an edge is the cut's), with no sample
      // outside the fluid in that neighbourhood (a maximum there is a wall's)
      std::vector<unsigned int> candidates;
      double                    strongest = 0;
      const auto                wanted    = [&](const double x) {
        return x != 0 && !(v.signs == "positive" && x < 0) && !(v.signs == "negative" && x > 0);
      };
      for (unsigned int i = 2; i + 2 < ns; ++i)
        for (unsigned int j = 1; j + 2 < nr; ++j)
          {
            const double x = w(i, j);
            if (!wanted(x))
              continue;
            bool extremum = true;
            for (int di = -2; di <= 2 && extremum; ++di)
              for (int dj = -2; dj <= 2 && extremum; ++dj)
                {
                  if ((di == 0 && dj == 0) || int(j) + dj < 0)
                    continue;
                  const unsigned int k = (i + di) * nr + (j + dj), me = i * nr + j;
                  const double       y = w_[k];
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
                                      [&](unsigned int k) { return std::abs(w_[k]) < threshold; }),
                       candidates.end());
      std::sort(candidates.begin(), candidates.end(), [&](unsigned int a, unsigned int b) {
        return std::abs(w_[a]) > std::abs(w_[b]);
      });
      std::vector<Core> cores;
      const double      h2        = v.spacing * v.spacing;
      const double      tolerance = 1e-9 * v.spacing;

      // the forming rings: regions of |omega| >= threshold downstream of the exit plane
      // (s >= 0) that touch a wall within two samples of it, i.e. the shear layer leaving the
      // nozzle's lip and rolling up. Extrema inside such a region whose own 1/e region still
      // reaches the nozzle (the roll-up before it pinches off, and the wiggles of the
      // discrete vorticity along the layer) are part of the forming ring, not cores. The
      // forming ring's centre is the one of them with the largest circulation (the roll-up;
      // the wiggles hold little) or, while the region has no extremum of its own, the
      // region's circulation centroid. A core that has pinched off is a core of its own, also
      // inside the region.
      std::vector<int>                       region_of(w_.size(), -1);
      std::vector<std::vector<unsigned int>> regions;
      if (v.follow_formation)
        for (unsigned int i = 0; i < ns && s_of(i) <= 2 * v.spacing + tolerance; ++i)
          {
            if (s_of(i) < -tolerance)
              continue;
            for (unsigned int j = 0; j < nr; ++j)
              {
                const unsigned int k = i * nr + j;
                const double       x = w_[k];
                if (outside[k] || !wanted(x) || std::abs(x) < threshold || region_of[k] >= 0)
                  continue;
                bool at_wall = false;
                for (int di = -1; di <= 1 && !at_wall; ++di)
                  for (int dj = -1; dj <= 1 && !at_wall; ++dj)
                    {
                      const int ii = int(i) + di, jj = int(j) + dj;
                      at_wall =
                        ii >= 0 && ii < int(ns) && jj >= 0 && jj < int(nr) && outside[ii * nr + jj];
                    }
                if (at_wall)
                  regions.push_back(fill(k, threshold, x > 0, &region_of, regions.size(), true));
              }
          }
      std::vector<Core> region_head(regions.size()); // attached = false: none yet

      std::vector<int> label(w_.size(), -1);
      for (const unsigned int c : candidates)
        {
          if (label[c] >= 0)
            continue; // inside the region of a stronger core
          const double peak  = w_[c];
          const int    index = static_cast<int>(cores.size());
          Core         core;
          core.peak         = peak;
          const auto region = fill(c, std::abs(peak) / M_E, peak > 0, &label, index);
          if (region.size() < v.minimum_samples)
            continue; // a wiggle, not a core (its samples stay claimed)
          core.area = region.size() * h2;
          for (const unsigned int k : region)
            core.circulation += w_[k] * h2;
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
          if (region_of[c] >= 0 && !core.pinched)
            {
              // still forming: part of the forming ring, whose core it may be
              auto &head = region_head[region_of[c]];
              if (!head.attached || std::abs(core.circulation) > std::abs(head.circulation))
                {
                  head          = core;
                  head.attached = true;
                }
              continue;
            }
          cores.push_back(core);
        }

      for (std::size_t g = 0; g < regions.size(); ++g)
        {
          const auto &region = regions[g];
          if (region.size() < v.minimum_samples)
            continue;
          if (region_head[g].attached)
            {
              // the roll-up has a maximum of its own: the one with the largest circulation is
              // the forming ring's core (the others are wiggles along the layer)
              cores.push_back(region_head[g]);
              continue;
            }
          Core   core;
          double ws = 0, wr = 0;
          for (const unsigned int m : region)
            {
              const double y = w_[m];
              core.circulation += y * h2;
              ws += y * s_of(m / nr);
              wr += y * r_of(m % nr);
              if (std::abs(y) > std::abs(core.peak))
                core.peak = y;
            }
          const double total = core.circulation / h2;
          core.s             = ws / total;
          core.r             = wr / total;
          core.area          = region.size() * h2;
          core.attached      = true;
          cores.push_back(core);
        }
      return cores;
    }

    std::vector<unsigned int>
    RingTracker::fill(const unsigned int start,
                      const double       level,
                      const bool         positive,
                      std::vector<int>  *label,
                      const int          index,
                      const bool         downstream_only) const
    {
      std::vector<char>         seen(w_.size(), 0);
      std::vector<unsigned int> stack = {start}, region;
      seen[start]                     = 1;
      const double tolerance          = 1e-9 * v.spacing;
      while (!stack.empty())
        {
          const unsigned int k = stack.back();
          stack.pop_back();
          region.push_back(k);
          if (label)
            (*label)[k] = index;
          const unsigned int i = k / nr, j = k % nr;
          const auto         visit = [&](const unsigned int m) {
            if (seen[m] || (label && (*label)[m] >= 0) || outside[m])
              return;
            if (downstream_only && s_of(m / nr) < -tolerance)
              return;
            const double x = w_[m];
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
    RingTracker::track(const double t, std::vector<Core> cores)
    {
      for (auto &c : cores)
        c.t = t;
      // each active ring's predicted position: the last one moved on at its last velocity
      std::vector<std::pair<double, double>> predicted(rings_.size());
      for (unsigned int k = 0; k < rings_.size(); ++k)
        {
          const auto &h = rings_[k].history;
          double      s = h.back().s, r = h.back().r;
          if (h.size() >= 2 && h.back().t > h[h.size() - 2].t)
            {
              const double dt = h.back().t - h[h.size() - 2].t;
              s += (h.back().s - h[h.size() - 2].s) / dt * (t - h.back().t);
              r += (h.back().r - h[h.size() - 2].r) / dt * (t - h.back().t);
            }
          predicted[k] = {s, r};
        }
      // greedy matching by distance; a forming ring that separates from the nozzle (its last
      // core attached, the candidate not) is matched afterwards, to the strongest core within
      // reach: the centroid of the forming region lies between the roll-up and the layer
      // feeding it, about as far from both of the pieces it splits into
      struct Pair
      {
        int          stage;
        double       key;
        unsigned int ring, core;
      };
      std::vector<Pair> pairs;
      for (unsigned int k = 0; k < rings_.size(); ++k)
        if (rings_[k].active)
          for (unsigned int c = 0; c < cores.size(); ++c)
            if (cores[c].sign() == rings_[k].sign)
              {
                const double d =
                  std::hypot(cores[c].s - predicted[k].first, cores[c].r - predicted[k].second);
                if (d > v.match_radius)
                  continue;
                const bool separates = rings_[k].history.back().attached && !cores[c].attached;
                pairs.push_back(
                  {separates ? 1 : 0, separates ? -std::abs(cores[c].peak) : d, k, c});
              }
      std::sort(pairs.begin(), pairs.end(), [](const Pair &a, const Pair &b) {
        return a.stage != b.stage ? a.stage < b.stage : a.key < b.key;
      });
      std::vector<int> ring_of_core(cores.size(), -1), core_of_ring(rings_.size(), -1);
      for (const auto &p : pairs)
        if (ring_of_core[p.core] < 0 && core_of_ring[p.ring] < 0)
          {
            ring_of_core[p.core] = p.ring;
            core_of_ring[p.ring] = p.core;
          }
      const unsigned int n_before = rings_.size();
      for (unsigned int k = 0; k < n_before; ++k)
        {
          auto &ring = rings_[k];
          if (!ring.active)
            continue;
          if (core_of_ring[k] >= 0)
            {
              const Core &c = cores[core_of_ring[k]];
              ring.history.push_back(c);
              ring.missed = 0;
              if (c.pinched && !ring.pinched)
                {
                  ring.pinched = true;
                  events_.push_back({t, ring.id, "pinch-off", 0, c.s, c.r});
                }
              continue;
            }
          // missing: still expected for a few rows
          if (ring.missed < v.gap_rows)
            {
              ++ring.missed;
              continue;
            }
          // lost: merged into a ring of the same sign close to where this one was expected
          ring.active          = false;
          unsigned int into    = 0;
          double       nearest = 2 * v.match_radius;
          for (unsigned int m = 0; m < n_before; ++m)
            if (m != k && core_of_ring[m] >= 0 && rings_[m].sign == ring.sign)
              {
                const Core  &c = cores[core_of_ring[m]];
                const double d = std::hypot(c.s - predicted[k].first, c.r - predicted[k].second);
                if (d < nearest)
                  {
                    nearest = d;
                    into    = rings_[m].id;
                  }
              }
          events_.push_back({t,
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
            rings_.push_back(ring);
            events_.push_back({t, ring.id, "formed", 0, cores[c].s, cores[c].r});
            if (ring.pinched)
              events_.push_back({t, ring.id, "pinch-off", 0, cores[c].s, cores[c].r});
          }
    }

    std::vector<std::string>
    RingTracker::columns()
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
    RingTracker::push_columns(std::vector<double> &row) const
    {
      // the leading ring: of the active rings with at least a quarter of the largest
      // circulation among them, the one farthest downstream
      const double nan     = std::numeric_limits<double>::quiet_NaN();
      unsigned int count   = 0;
      double       largest = 0;
      for (const auto &ring : rings_)
        if (ring.active && ring.history.back().t == time)
          {
            ++count;
            largest = std::max(largest, std::abs(ring.history.back().circulation));
          }
      row.push_back(count);
      const Core *lead = nullptr;
      for (const auto &ring : rings_)
        if (ring.active && ring.history.back().t == time &&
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
      for (const double x : w_)
        (x > 0 ? positive : negative) += x * v.spacing * v.spacing;
      row.push_back(positive);
      row.push_back(negative);
    }

    void
    RingTracker::write_ring_files(const std::string &directory) const
    {
      for (const auto &ring : rings_)
        {
          std::ostringstream out;
          out << std::setprecision(10)
              << "t,s,r,peak_vorticity,circulation,core_radius,core_area,pinched_off";
          if (v.follow_formation)
            out << ",attached";
          out << "\n";
          for (const auto &c : ring.history)
            {
              out << c.t << "," << c.s << "," << c.r << "," << c.peak << "," << c.circulation << ","
                  << std::sqrt(c.area / M_PI) << "," << c.area << "," << c.pinched;
              if (v.follow_formation)
                out << "," << c.attached;
              out << "\n";
            }
          write_file_atomically(directory + "/vortex_ring_" + std::to_string(ring.id) + ".csv",
                                out.str());
        }
      std::ostringstream out;
      out << std::setprecision(10) << "t,ring,event,other_ring,s,r\n";
      for (const auto &e : events_)
        out << e.t << "," << e.ring << "," << e.what << "," << e.other << "," << e.s << "," << e.r
            << "\n";
      write_file_atomically(directory + "/vortex_ring_events.csv", out.str());
    }

    std::string
    RingTracker::plane_csv() const
    {
      std::ostringstream out;
      out << std::setprecision(8) << "s,r,omega\n";
      for (unsigned int i = 0; i < ns; ++i)
        for (unsigned int j = 0; j < nr; ++j)
          out << s_of(i) << "," << r_of(j) << "," << w(i, j) << "\n";
      return out.str();
    }

    void
    RingTracker::save(std::ostream &out) const
    {
      out << std::setprecision(17) << "vortex_rings " << rings_.size() << " " << events_.size()
          << " " << last_id << " " << time << " " << have_samples << "\n";
      for (const auto &ring : rings_)
        {
          out << ring.id << " " << ring.sign << " " << ring.active << " " << ring.pinched << " "
              << ring.missed << " " << ring.history.size() << "\n";
          for (const auto &c : ring.history)
            out << c.t << " " << c.s << " " << c.r << " " << c.peak << " " << c.circulation << " "
                << c.area << " " << c.pinched << " " << c.attached << "\n";
        }
      for (const auto &e : events_)
        out << e.t << " " << e.ring << " " << e.what << " " << e.other << " " << e.s << " " << e.r
            << "\n";
    }

    void
    RingTracker::load(std::istream &in)
    {
      std::string  tag;
      std::size_t  n_rings = 0, n_events = 0;
      unsigned int id = 0;
      in >> tag >> n_rings >> n_events >> id >> time >> have_samples;
      AssertThrow(in && tag == "vortex_rings",
                  dealii::ExcMessage("checkpoint: no state of the vortex-ring tracker"));
      last_id = id;
      rings_.assign(n_rings, Ring());
      for (auto &ring : rings_)
        {
          std::size_t n = 0;
          in >> ring.id >> ring.sign >> ring.active >> ring.pinched >> ring.missed >> n;
          ring.history.resize(n);
          for (auto &c : ring.history)
            in >> c.t >> c.s >> c.r >> c.peak >> c.circulation >> c.area >> c.pinched >> c.attached;
        }
      events_.assign(n_events, Event());
      for (auto &e : events_)
        in >> e.t >> e.ring >> e.what >> e.other >> e.s >> e.r;
      AssertThrow(in,
                  dealii::ExcMessage("checkpoint: the vortex-ring tracker's state is truncated"));
    }

    unsigned int
    retrack_recorded_planes(const VortexRingParameters &parameters,
                            const std::string          &directory,
                            const std::string          &output_directory)
    {
      const std::string name = directory + "/vortex_planes.bin";
      std::ifstream     file(name, std::ios::binary);
      if (!file)
        throw InputError(name + ": no recorded planes (run the scene with 'fluid/vortex "
                                "rings/record planes = true')");
      std::string header;
      std::getline(file, header);
      std::istringstream words(header);
      std::string        a, b, c, d, k_ns, k_nr, k_s, k_h;
      unsigned int       version = 0, n_s = 0, n_r = 0;
      double             s_min = 0, spacing = 0;
      words >> a >> b >> c >> version >> k_ns >> n_s >> k_nr >> n_r >> k_s >> s_min >> k_h >>
        spacing;
      if (!words || a != "valvefsi" || b != "vortex" || c != "planes" || version != 1)
        throw InputError(name + ": not a plane record of valvefsi (header '" + header + "')");
      RingTracker tracker(parameters);
      if (n_s != tracker.n_s() || n_r != tracker.n_r() ||
          std::abs(s_min - parameters.s_min) > 1e-9 * parameters.spacing ||
          std::abs(spacing - parameters.spacing) > 1e-12 * parameters.spacing)
        {
          std::ostringstream m;
          m << name << ": recorded on a " << n_s << " x " << n_r << " grid from s = " << s_min
            << " with spacing " << spacing << ", the scene's window is " << tracker.n_s() << " x "
            << tracker.n_r() << " from " << parameters.s_min << " with " << parameters.spacing
            << " ('axial range', 'radial extent' and 'spacing' must be those of the run)";
          throw InputError(m.str());
        }
      const std::size_t       n = std::size_t(n_s) * n_r;
      std::vector<float>      buffer(n);
      std::vector<double>     omega(n);
      const std::vector<char> outside(n, 0);
      unsigned int            count = 0;
      double                  last  = -std::numeric_limits<double>::infinity();
      while (true)
        {
          double t = 0;
          if (!file.read(reinterpret_cast<char *>(&t), sizeof(double)))
            break;
          if (!file.read(reinterpret_cast<char *>(buffer.data()), n * sizeof(float)))
            throw InputError(name + ": truncated after " + std::to_string(count) + " planes");
          if (!(t > last))
            continue; // written again after a restart
          last = t;
          // NaN marks the samples outside the fluid, which add_sample ignores
          std::copy(buffer.begin(), buffer.end(), omega.begin());
          tracker.add_sample(t, omega, outside);
          ++count;
        }
      if (count == 0)
        throw InputError(name + ": holds no plane");
      create_directories(output_directory);
      tracker.write_ring_files(output_directory);
      return count;
    }
  } // namespace fluid
} // namespace valvefsi
