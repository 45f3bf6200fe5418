// Scheme "constant relaxation": x_{k+1} = x_k + omega (x~_k - x_k) with a fixed omega.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fsi/coupling_scheme.h>

#include <deal.II/base/parameter_handler.h>

namespace valvefsi
{
  namespace fsi
  {
    class ConstantRelaxation : public CouplingScheme
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        prm.declare_entry("relaxation",
                          "0.5",
                          dealii::Patterns::Double(),
                          "omega in (0, 1]: x_{k+1} = x_k + omega (x~_k - x_k).");
      }
      explicit ConstantRelaxation(dealii::ParameterHandler &prm)
      {
        omega = prm.get_double("relaxation");
        if (!(omega > 0 && omega <= 1))
          throw InputError("fsi/constant relaxation/relaxation = " + prm.get("relaxation") +
                           " is out of range: it must lie in (0, 1]");
      }
      Eigen::VectorXd
      next(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde) override
      {
        return x + omega * (x_tilde - x);
      }
      void
      load(std::istream &) override
      {} // omega is a parameter
      void
      save(std::ostream &) const override
      {}
    };

    VALVEFSI_REGISTER(CouplingScheme,
                      ConstantRelaxation,
                      "constant relaxation",
                      "fixed-point iteration with a constant under-relaxation factor omega.")
  } // namespace fsi
} // namespace valvefsi
