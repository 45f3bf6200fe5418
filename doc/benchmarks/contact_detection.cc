// Contact detection cost against the number of nodes (issue: linear growth). Two parallel
// square sheets of n x n nodes each (bodies 0 and 1), 0.4 mesh widths apart with a random
// perturbation of 0.05 mesh widths, search distance 0.6 mesh widths: wall time of the
// control-cell search (including building the cells) and of the brute-force search (up to
// 2 x 10^4 nodes, it is quadratic), per node.
//
//   build/contact_detection [largest n (default 708: 10^6 nodes)]
#include <valvefsi/contact/detection.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <random>
#include <set>
#include <sstream>

using namespace valvefsi::contact;

int
main(int argc, char **argv)
{
  const int    largest = argc > 1 ? std::atoi(argv[1]) : 708;
  std::mt19937 rng(3);
  std::cout << "| nodes | triangles | pairs | control cells | control cells [s] | per node [us] | "
               "brute force [s] | per node [us] |\n|---|---|---|---|---|---|---|---|\n";
  for (const int n : std::set<int>{23, 71, 224, 400, largest})
    {
      if (n > largest)
        continue;
      const double                           h = 1.0 / (n - 1);
      std::uniform_real_distribution<double> u(-0.05 * h, 0.05 * h);
      SurfaceSet                             s;
      for (int body = 0; body < 2; ++body)
        {
          const int first = static_cast<int>(s.x.size());
          for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
              {
                s.x.emplace_back(i * h + u(rng), j * h + u(rng), body * 0.4 * h + u(rng));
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
      const auto          t0 = std::chrono::steady_clock::now();
      DetectionStatistics stats;
      const auto          pairs = find_contacts(s, 0.6 * h, false, &stats);
      const double        tc =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::string brute = "-", brute_per = "-";
      if (s.x.size() <= 20000)
        {
          const auto   t1 = std::chrono::steady_clock::now();
          const auto   b  = find_contacts_brute_force(s, 0.6 * h, false);
          const double tb =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
          if (b.size() != pairs.size())
            {
              std::cerr << "brute force found " << b.size() << " pairs, control cells "
                        << pairs.size() << std::endl;
              return 1;
            }
          std::ostringstream a, c;
          a << std::setprecision(3) << tb;
          c << std::setprecision(3) << 1e6 * tb / s.x.size();
          brute     = a.str();
          brute_per = c.str();
        }
      std::cout << "| " << s.x.size() << " | " << s.triangles.size() << " | " << pairs.size()
                << " | " << stats.control_cells << " | " << std::setprecision(3) << tc << " | "
                << 1e6 * tc / s.x.size() << " | " << brute << " | " << brute_per << " |"
                << std::endl;
    }
}
