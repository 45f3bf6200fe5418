// The vortex-ring tracker's formation phase on a synthetic plane with a known answer. A nozzle
// wall occupies s < 0, 0.5 <= r <= 0.54. A Gaussian core (peak 20, radius 0.05) starts at the
// lip (s = 0, r = 0.563) and moves downstream at 0.31; until t_p = 0.52 a shear layer (peak 8,
// half-width 0.015, centred on r = 0.52) joins it to the lip, then the stroke ends and the
// layer is gone. Checked:
// - with 'follow formation' one ring carries the core from the first row to the last; it is
//   the forming (attached) ring exactly while the layer joins it to the nozzle; its centre is
//   the circulation centroid of the field above the threshold while the maximum sits at the
//   wall (t = 0), then the core's own maximum; it pinches off at the first row after t_p and
//   then sits on the Gaussian's centre;
// - without it the ring appears only when the maximum leaves the wall's neighbourhood;
// - planes written to vortex_planes.bin (float32, with a restart's repeated rows) and tracked
//   again by retrack_recorded_planes give the same files as the tracker fed the same values.
#include <valvefsi/fluid/ring_tracker.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "tests.h"

using namespace valvefsi;

namespace
{
  const double t_p = 0.52, speed = 0.31, sigma = 0.05, peak = 20, r_core = 0.563;

  double
  core_s(const double t)
  {
    return speed * t;
  }

  bool
  in_wall(const double s, const double r)
  {
    return s < -1e-9 && r >= 0.5 - 1e-9 && r <= 0.54 + 1e-9;
  }

  double
  field(const double s, const double r, const double t)
  {
    const double ds = s - core_s(t), dr = r - r_core;
    double       w = peak * std::exp(-(ds * ds + dr * dr) / (sigma * sigma));
    if (t < t_p && s >= 0 && s <= core_s(t))
      w += 8 * std::exp(-std::pow((r - 0.52) / 0.015, 2));
    return w;
  }

  fluid::VortexRingParameters
  parameters(const bool formation)
  {
    fluid::VortexRingParameters v;
    v.enabled           = true;
    v.s_min             = -0.3;
    v.s_max             = 2;
    v.r_max             = 1.2;
    v.spacing           = 0.01;
    v.peak_fraction     = 0.02;
    v.minimum_vorticity = 1;
    v.minimum_samples   = 20;
    v.match_radius      = 0.1;
    v.signs             = "positive";
    v.follow_formation  = formation;
    return v;
  }

  void
  plane(const fluid::RingTracker &tr,
        const double              t,
        std::vector<double>      &w,
        std::vector<char>        &out,
        const bool                as_float)
  {
    w.assign(tr.n_s() * tr.n_r(), 0.);
    out.assign(w.size(), 0);
    for (unsigned int i = 0; i < tr.n_s(); ++i)
      for (unsigned int j = 0; j < tr.n_r(); ++j)
        {
          const unsigned int k = i * tr.n_r() + j;
          out[k]               = in_wall(tr.s_of(i), tr.r_of(j));
          w[k]                 = out[k] ? 0. : field(tr.s_of(i), tr.r_of(j), t);
          if (as_float)
            w[k] = double(float(w[k]));
        }
  }

  std::string
  slurp(const std::string &name)
  {
    std::ifstream      f(name);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
  }
} // namespace

int
main()
{
  initlog();
  const unsigned int n_rows = 21; // t = 0, 0.05, ..., 1
  const auto         time   = [](unsigned int n) { return 0.05 * n; };

  for (const bool formation : {true, false})
    {
      fluid::RingTracker  tracker(parameters(formation));
      std::vector<double> w;
      std::vector<char>   out;
      double              centroid_error = 1, head_error = 0;
      for (unsigned int n = 0; n < n_rows; ++n)
        {
          plane(tracker, time(n), w, out, false);
          tracker.add_sample(time(n), w, out);
          if (formation && time(n) < t_p)
            for (const auto &ring : tracker.rings())
              if (ring.history.back().t == time(n) && ring.history.back().attached)
                {
                  const auto &c = ring.history.back();
                  if (n == 0)
                    {
                      // the maximum is at the wall: the circulation centroid of the field
                      // above the threshold 1 downstream of s = 0 (one connected region)
                      double g = 0, gs = 0;
                      for (unsigned int i = 0; i < tracker.n_s(); ++i)
                        for (unsigned int j = 0; j < tracker.n_r(); ++j)
                          {
                            const double x = w[i * tracker.n_r() + j];
                            if (tracker.s_of(i) >= -1e-9 && x >= 1)
                              {
                                g += x;
                                gs += x * tracker.s_of(i);
                              }
                          }
                      centroid_error = std::abs(c.s - gs / g);
                    }
                  else // the roll-up's own maximum heads the forming ring
                    head_error = std::max(head_error, std::hypot(c.s - core_s(c.t), c.r - r_core));
                }
        }
      // the ring of the core: the longest-lived one
      const fluid::RingTracker::Ring *ring = nullptr;
      for (const auto &r : tracker.rings())
        if (ring == nullptr || r.history.size() > ring->history.size())
          ring = &r;
      unsigned int attached = 0;
      double       pinch = std::numeric_limits<double>::quiet_NaN(), position_error = 0;
      for (const auto &c : ring->history)
        {
          attached += c.attached;
          if (c.pinched && std::isnan(pinch))
            pinch = c.t;
          if (c.pinched)
            position_error = std::max(position_error, std::hypot(c.s - core_s(c.t), c.r - r_core));
        }
      unsigned int first_attached_rows = 0;
      while (first_attached_rows < ring->history.size() &&
             ring->history[first_attached_rows].attached)
        ++first_attached_rows;
      dealii::deallog << (formation ? "follow formation" : "without formation") << ": "
                      << tracker.rings().size()
                      << " rings, the core's ring from t = " << ring->history.front().t << " to "
                      << ring->history.back().t << " (" << ring->history.size()
                      << " rows), attached rows " << attached << ", pinch-off at t = " << pinch
                      << ", centre error after pinch-off " << std::setprecision(2)
                      << std::scientific << position_error << std::fixed << std::setprecision(8)
                      << std::endl;
      if (formation)
        {
          dealii::deallog << "attached phase: at t = 0 the centre is the circulation centroid "
                          << (centroid_error < 1e-12 ? "to 1e-12" : "NOT MET")
                          << ", then the core's maximum to " << std::setprecision(2)
                          << std::scientific << head_error << std::fixed << std::setprecision(8)
                          << std::endl;
          VALVEFSI_CHECK(ring->history.size() == n_rows && ring->history.front().t == 0,
                         "one ring from the first row to the last");
          VALVEFSI_CHECK(attached == 11 && first_attached_rows == 11,
                         "attached exactly in the rows t < t_p");
          VALVEFSI_CHECK(centroid_error < 1e-12, "without a maximum the centre is the centroid");
          VALVEFSI_CHECK(head_error < 2e-3, "with a maximum the centre is the roll-up's peak");
        }
      else
        {
          VALVEFSI_CHECK(ring->history.front().t > 0.01 && attached == 0,
                         "without formation the ring starts when its maximum leaves the wall");
        }
      VALVEFSI_CHECK(std::abs(pinch - 0.55) < 1e-12, "pinch-off at the first row after t_p");
      VALVEFSI_CHECK(position_error < 2e-3, "the pinched core sits on the Gaussian's centre");
    }

  // a ring missing for two rows (blank planes at t = 0.7, 0.75): lost and formed again
  // without 'gap rows', the same ring with gap rows = 2
  for (const unsigned int gap : {0u, 2u})
    {
      auto p     = parameters(true);
      p.gap_rows = gap;
      fluid::RingTracker  tracker(p);
      std::vector<double> w;
      std::vector<char>   out;
      for (unsigned int n = 0; n < n_rows; ++n)
        {
          plane(tracker, time(n), w, out, false);
          if (n == 14 || n == 15)
            std::fill(w.begin(), w.end(), 0.);
          tracker.add_sample(time(n), w, out);
        }
      std::size_t longest = 0;
      for (const auto &r : tracker.rings())
        longest = std::max(longest, r.history.size());
      dealii::deallog << "core missing for two rows, gap rows " << gap << ": "
                      << tracker.rings().size() << " rings, the longest with " << longest << " rows"
                      << std::endl;
      VALVEFSI_CHECK((gap == 0 && tracker.rings().size() == 2) ||
                       (gap == 2 && tracker.rings().size() == 1 && longest == n_rows - 2),
                     "a missing core ends a ring only after 'gap rows' rows");
    }

  // record and replay: the planes as float32 in vortex_planes.bin, the last three rows
  // written again (as after a restart), tracked by retrack_recorded_planes
  const auto        v   = parameters(true);
  const std::string dir = "retrack_run", direct = "retrack_direct";
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(direct);
  std::filesystem::create_directories(dir);
  std::filesystem::create_directories(direct);
  {
    fluid::RingTracker tracker(v);
    std::ofstream      file(dir + "/vortex_planes.bin", std::ios::binary);
    file << std::setprecision(17) << "valvefsi vortex planes 1 ns " << tracker.n_s() << " nr "
         << tracker.n_r() << " s_min " << v.s_min << " spacing " << v.spacing << "\n";
    std::vector<double> w;
    std::vector<char>   out;
    for (unsigned int n = 0; n < n_rows + 3; ++n)
      {
        const unsigned int m = n < n_rows ? n : n - 3; // rows 18, 19, 20 again
        plane(tracker, time(m), w, out, true);
        if (n < n_rows)
          tracker.add_sample(time(m), w, out);
        const double t = time(m);
        file.write(reinterpret_cast<const char *>(&t), sizeof(double));
        for (std::size_t k = 0; k < w.size(); ++k)
          {
            const float x = out[k] ? std::numeric_limits<float>::quiet_NaN() : float(w[k]);
            file.write(reinterpret_cast<const char *>(&x), sizeof(float));
          }
      }
    tracker.write_ring_files(direct);
  }
  const unsigned int n_read  = fluid::retrack_recorded_planes(v, dir, dir);
  unsigned int       n_files = 0, n_same = 0;
  for (const auto &entry : std::filesystem::directory_iterator(direct))
    {
      ++n_files;
      const std::string name = entry.path().filename().string();
      n_same += slurp(direct + "/" + name) == slurp(dir + "/" + name);
    }
  dealii::deallog << "retrack: " << n_read << " planes tracked, " << n_same << " of " << n_files
                  << " ring files equal to the direct tracking" << std::endl;
  VALVEFSI_CHECK(n_read == n_rows && n_same == n_files && n_files >= 2,
                 "the replayed record gives the direct tracker's files");

  // a record of another window is refused with a message
  try
    {
      auto other    = v;
      other.spacing = 0.02;
      fluid::retrack_recorded_planes(other, dir, dir);
      VALVEFSI_CHECK(false, "a record of another grid is refused");
    }
  catch (const std::exception &e)
    {
      const std::string m = e.what();
      dealii::deallog << "another grid: "
                      << (m.find("spacing") != std::string::npos ? "refused, names the spacing" : m)
                      << std::endl;
    }
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(direct);
}
