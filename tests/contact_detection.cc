// Contact detection (thesis 2.3): closest points on triangles against hand-computed cases; two
// perturbed sheets, a sphere and a folded sheet: the control-cell search must return exactly
// the pairs of the brute-force search (same nodes, triangles and distances), self-contact only
// when asked for, and the signed normal distance of a flat sheet above another equal to the gap.
#include <valvefsi/contact/detection.h>

#include <cmath>
#include <random>

#include "tests.h"

using namespace valvefsi::contact;

namespace
{
  // n x n nodes on [0,1]^2 at height z (optionally folded back over itself at x = fold)
  void
  add_sheet(SurfaceSet   &s,
            const int     n,
            const double  z,
            const int     body,
            std::mt19937 &rng,
            const double  noise,
            const bool    folded = false)
  {
    std::uniform_real_distribution<double> u(-noise, noise);
    const int                              first = static_cast<int>(s.x.size());
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        {
          double x = double(i) / (n - 1), y = double(j) / (n - 1), h = z;
          if (folded && x > 0.5)
            {
              // fold back over the first half, 0.02 above it
              const double a = (x - 0.5) * M_PI / 0.02 < M_PI ? (x - 0.5) * M_PI / 0.02 : M_PI;
              if (x - 0.5 < 0.02)
                {
                  h = z + 0.01 * (1 - std::cos(a));
                  x = 0.5 + 0.01 * std::sin(a);
                }
              else
                {
                  h = z + 0.02;
                  x = 0.5 - (x - 0.52);
                }
            }
          s.x.emplace_back(x + u(rng), y + u(rng), h + u(rng));
          s.node_body.push_back(body);
        }
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i)
        {
          const int v = first + j * n + i;
          s.triangles.push_back({{v, v + 1, v + n + 1}});
          s.triangles.push_back({{v, v + n + 1, v + n}});
          s.triangle_body.push_back(body);
          s.triangle_body.push_back(body);
        }
  }

  void
  compare(const SurfaceSet &s, const double d, const bool self, const std::string &what)
  {
    DetectionStatistics grid_stats, brute_stats;
    const auto          a     = find_contacts(s, d, self, &grid_stats);
    const auto          b     = find_contacts_brute_force(s, d, self, &brute_stats);
    bool                same  = a.size() == b.size();
    double              worst = 0;
    for (std::size_t i = 0; same && i < a.size(); ++i)
      {
        same  = a[i].node == b[i].node && a[i].triangle == b[i].triangle;
        worst = std::max(worst, std::abs(a[i].distance - b[i].distance));
      }
    dealii::deallog << what << ": " << a.size() << " pairs, control cells "
                    << grid_stats.control_cells << ", exact tests " << grid_stats.exact_tests
                    << " (brute force " << brute_stats.exact_tests << "), same pairs "
                    << (same ? "yes" : "no") << std::endl;
    VALVEFSI_CHECK(same && worst == 0, what << ": control cells and brute force differ");
  }
} // namespace

int
main()
{
  initlog();
  // closest points: interior, edge, vertex
  {
    const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    double                xi, eta;
    const auto            p1  = closest_point_on_triangle({0.2, 0.3, 0.5}, a, b, c, xi, eta);
    const auto            p2  = closest_point_on_triangle({0.7, 0.7, -1}, a, b, c, xi, eta);
    const double          xi2 = xi, eta2 = eta;
    const auto            p3 = closest_point_on_triangle({-1, -2, 0.3}, a, b, c, xi, eta);
    VALVEFSI_CHECK((p1 - Eigen::Vector3d(0.2, 0.3, 0)).norm() < 1e-15, "interior projection");
    VALVEFSI_CHECK((p2 - Eigen::Vector3d(0.5, 0.5, 0)).norm() < 1e-15 &&
                     std::abs(xi2 - 0.5) < 1e-15 && std::abs(eta2 - 0.5) < 1e-15,
                   "closest point on the hypotenuse");
    VALVEFSI_CHECK(p3.norm() < 1e-15 && xi == 0 && eta == 0, "closest point at a vertex");
    dealii::deallog << "closest points: interior, edge and vertex cases exact" << std::endl;
  }

  std::mt19937 rng(7);
  // two flat sheets 0.01 apart: every interior node of the upper sheet lies 0.01 in front of
  // the lower sheet's triangles
  {
    SurfaceSet s;
    add_sheet(s, 21, 0, 0, rng, 0);
    add_sheet(s, 21, 0.01, 1, rng, 0);
    // move the upper sheet's nodes off the lower sheet's vertices and edges
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (s.node_body[i] == 1)
        s.x[i] += Eigen::Vector3d(0.3 / 20, 0.1 / 20, 0);
    const auto c            = find_contacts(s, 0.015, false);
    double     worst        = 0;
    int        upper_inside = 0;
    for (const auto &k : c)
      if (s.node_body[k.node] == 1 && k.inside)
        {
          ++upper_inside;
          worst = std::max(worst, std::abs(k.distance - 0.01));
        }
    dealii::deallog << "flat sheets: " << c.size() << " pairs, " << upper_inside
                    << " with the upper node over a lower triangle, max |distance - gap| " << worst
                    << std::endl;
    VALVEFSI_CHECK(worst < 1e-15 && upper_inside > 0, "normal distance of flat sheets");
  }
  // perturbed sheets and a sphere (three bodies)
  {
    SurfaceSet s;
    add_sheet(s, 30, 0, 0, rng, 0.004);
    add_sheet(s, 30, 0.012, 1, rng, 0.004);
    // a coarse sphere of radius 0.2 touching the upper sheet
    const int first = static_cast<int>(s.x.size()), n = 16;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i < 2 * n; ++i)
        {
          const double th = M_PI * j / n, ph = M_PI * i / n;
          s.x.emplace_back(0.5 + 0.2 * std::sin(th) * std::cos(ph),
                           0.5 + 0.2 * std::sin(th) * std::sin(ph),
                           0.215 + 0.2 * std::cos(th));
          s.node_body.push_back(2);
        }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < 2 * n; ++i)
        {
          const int v = first + j * 2 * n + i, w = first + j * 2 * n + (i + 1) % (2 * n);
          s.triangles.push_back({{v, w, w + 2 * n}});
          s.triangles.push_back({{v, w + 2 * n, v + 2 * n}});
          s.triangle_body.push_back(2);
          s.triangle_body.push_back(2);
        }
    compare(s, 0.02, false, "two perturbed sheets and a sphere");
    compare(s, 0.02, true, "same, with self-contact");
  }
  // a sheet folded over itself: pairs only with self-contact
  {
    SurfaceSet s;
    add_sheet(s, 41, 0, 0, rng, 0, true);
    const auto without = find_contacts(s, 0.025, false);
    const auto with    = find_contacts(s, 0.025, true);
    dealii::deallog << "folded sheet: " << without.size() << " pairs without self-contact, "
                    << with.size() << " with" << std::endl;
    VALVEFSI_CHECK(without.empty() && !with.empty(), "self-contact switch");
    compare(s, 0.025, true, "folded sheet");
  }
}
