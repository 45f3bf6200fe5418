// Scheme "explicit": one fluid pass and one structure pass per step (loosely coupled,
// staggered): x_{n+1} = S(F(x_predicted)). Cheap, and unstable once the fluid's added mass
// exceeds the structure's (Causin, Gerbeau & Nobile 2005).
#include <valvefsi/fsi/coupling_scheme.h>

#include <deal.II/base/parameter_handler.h>

namespace valvefsi
{
  namespace fsi
  {
    class ExplicitCoupling : public CouplingScheme
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &)
      {}
      explicit ExplicitCoupling(dealii::ParameterHandler &) {}
      bool
      iterates() const override
      {
        return false;
      }
      Eigen::VectorXd
      next(const Eigen::VectorXd &, const Eigen::VectorXd &x_tilde) override
      {
        return x_tilde;
      }
    };

    VALVEFSI_REGISTER(CouplingScheme,
                      ExplicitCoupling,
                      "explicit",
                      "one fluid and one structure pass per step, no iteration (staggered; "
                      "only for heavy structures).")
  } // namespace fsi
} // namespace valvefsi
