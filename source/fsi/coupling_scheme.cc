// Default state of a coupling scheme for restarts: the last relaxation factor.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fsi/coupling_scheme.h>

#include <iomanip>
#include <istream>
#include <limits>
#include <ostream>

namespace valvefsi
{
  namespace fsi
  {
    void
    CouplingScheme::save(std::ostream &out) const
    {
      out << std::setprecision(std::numeric_limits<double>::max_digits10) << omega << "\n";
    }

    void
    CouplingScheme::load(std::istream &in)
    {
      if (!(in >> omega))
        throw InputError("coupling scheme state in the checkpoint cannot be read");
    }
  } // namespace fsi
} // namespace valvefsi
