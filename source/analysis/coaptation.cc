#include <valvefsi/analysis/coaptation.h>

namespace valvefsi
{
  namespace analysis
  {
    CoaptationArea
    coaptation_area(const contact::ContactBodies &b, const contact::ContactStatistics &stats)
    {
      CoaptationArea     c;
      const auto        &touching = stats.touching;
      const unsigned int n        = touching.size();
      c.body.assign(b.body_name.size(), 0.);
      bool any = false;
      for (unsigned int i = 0; i < n; ++i)
        if (touching[i])
          {
            any = true;
            c.body[b.surfaces.node_body[i]] += b.area[i];
          }
      for (const double a : c.body)
        c.reference += 0.5 * a;
      // deformed area: the node's reference area stretched as its control-net triangles are
      if (any)
        {
          std::vector<double> current(n, 0.), reference(n, 0.);
          const auto         &x = stats.positions;
          const auto         &X = b.reference;
          for (const auto &t : b.surfaces.triangles)
            if (touching[t[0]] || touching[t[1]] || touching[t[2]])
              {
                const double a = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
                const double A = (X[t[1]] - X[t[0]]).cross(X[t[2]] - X[t[0]]).norm();
                for (const int k : t)
                  {
                    current[k] += a;
                    reference[k] += A;
                  }
              }
          for (unsigned int i = 0; i < n; ++i)
            if (touching[i] && reference[i] > 0.)
              c.current += 0.5 * b.area[i] * current[i] / reference[i];
        }
      return c;
    }
  } // namespace analysis
} // namespace valvefsi
