// Multiplier storage of the forcing schemes (save/load for restarts).
#include <valvefsi/core/exceptions.h>

#include <valvefsi/immersed/forcing_scheme.h>

#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>
#include <string>

namespace valvefsi
{
  namespace immersed
  {
    void
    ForcingScheme::save(std::ostream &out) const
    {
      out << lambda.size() << "\n";
      for (const auto &l : lambda)
        {
          out << l.size();
          char buffer[40];
          for (const double v : l)
            {
              std::snprintf(buffer, sizeof(buffer), " %a", v);
              out << buffer;
            }
          out << "\n";
        }
    }

    void
    ForcingScheme::load(std::istream &in)
    {
      std::size_t n = 0;
      in >> n;
      if (!in || n != lambda.size())
        throw InputError("the checkpoint's multipliers belong to another set of surfaces");
      for (auto &l : lambda)
        {
          std::size_t m = 0;
          in >> m;
          if (!in || m != l.size())
            throw InputError("the checkpoint's multipliers belong to another surface quadrature");
          for (auto &v : l)
            {
              std::string text;
              in >> text;
              v = std::strtod(text.c_str(), nullptr);
            }
        }
    }
  } // namespace immersed
} // namespace valvefsi
