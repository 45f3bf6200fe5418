// Scheme "penalty": the implicit velocity penalty beta (u - w) alone (step-70's coupling without
// the Lagrange multiplier); the reference the augmented Lagrangian is measured against.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/immersed/forcing_scheme.h>

#include <deal.II/base/parameter_handler.h>

namespace valvefsi
{
  namespace immersed
  {
    class Penalty : public ForcingScheme
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        declare_penalty(prm);
      }

      explicit Penalty(dealii::ParameterHandler &prm)
        : beta(read_penalty(prm, "penalty"))
      {}

      double
      penalty() const override
      {
        return beta;
      }

    private:
      const double beta;
    };

    VALVEFSI_REGISTER(ForcingScheme,
                      Penalty,
                      "penalty",
                      "implicit velocity penalty beta (u - w) at the surface points, no "
                      "multiplier (the simpler reference).")
  } // namespace immersed
} // namespace valvefsi
