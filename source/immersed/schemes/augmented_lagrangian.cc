// Scheme "augmented lagrangian": the dynamic augmented Lagrangian of Kamensky et al. (CMAME 284,
// 2015) for thin two-sided surfaces. The velocity penalty beta (u - w) acts implicitly in all
// directions; the normal multiplier, a pressure jump across the surface, is updated once per
// accepted step, lambda <- (lambda + beta (u - w).n) / (1 + r); grad-div on the cut cells.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/immersed/forcing_scheme.h>

#include <deal.II/base/parameter_handler.h>

namespace valvefsi
{
  namespace immersed
  {
    class AugmentedLagrangian : public ForcingScheme
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        declare_penalty(prm);
        prm.declare_entry("stabilisation",
                          "0",
                          dealii::Patterns::Double(0),
                          "r >= 0 of the multiplier update lambda <- (lambda + beta (u-w).n) / "
                          "(1 + r); 0 integrates the normal slip exactly.");
        prm.declare_entry("grad-div",
                          "0",
                          dealii::Patterns::Double(),
                          "gamma [m^2/s] of gamma (div u, div v) on the cells the surfaces cut "
                          "(0: off).");
      }

      explicit AugmentedLagrangian(dealii::ParameterHandler &prm)
        : beta(read_penalty(prm, "augmented lagrangian"))
        , r(prm.get_double("stabilisation"))
        , gamma(prm.get_double("grad-div"))
      {
        if (!(gamma >= 0))
          throw InputError("immersed/augmented lagrangian/grad-div must be >= 0");
      }

      double
      penalty() const override
      {
        return beta;
      }
      double
      grad_div() const override
      {
        return gamma;
      }
      void
      accept_step(const std::vector<std::vector<double>> &normal_slip) override
      {
        for (std::size_t s = 0; s < lambda.size(); ++s)
          for (std::size_t q = 0; q < lambda[s].size(); ++q)
            lambda[s][q] = (lambda[s][q] + beta * normal_slip[s][q]) / (1.0 + r);
      }

    private:
      const double beta, r, gamma;
    };

    VALVEFSI_REGISTER(ForcingScheme,
                      AugmentedLagrangian,
                      "augmented lagrangian",
                      "implicit velocity penalty beta (u - w) plus a normal multiplier lambda n "
                      "updated every step (Kamensky et al. 2015): thin two-sided and closed "
                      "surfaces.")
  } // namespace immersed
} // namespace valvefsi
