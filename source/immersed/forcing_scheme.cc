// Multiplier storage of the forcing schemes (save/load for restarts).
#include <valvefsi/core/exceptions.h>

#include <valvefsi/immersed/forcing_scheme.h>

#include <deal.II/base/parameter_handler.h>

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
    ForcingScheme::declare_penalty(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("penalty",
                        "100",
                        dealii::Patterns::Double(),
                        "beta [m/s] (kinematic: force per area and slip velocity over the "
                        "density); a slip u - w of t / beta remains under a traction t.");
    }

    double
    ForcingScheme::read_penalty(dealii::ParameterHandler &prm, const std::string &scheme)
    {
      const double beta = prm.get_double("penalty");
      if (!(beta > 0))
        throw InputError("immersed/" + scheme + "/penalty must be > 0 (is " + prm.get("penalty") +
                         ")");
      return beta;
    }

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
