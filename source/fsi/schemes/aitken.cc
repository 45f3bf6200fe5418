// Scheme "aitken": under-relaxation with Aitken's dynamic factor (Irons & Tuck 1969, in the form
// of Kuettler & Wall 2008): omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2,
// x_{k+1} = x_k + omega_k r_k; every step starts from the initial factor.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fsi/coupling_scheme.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>

namespace valvefsi
{
  namespace fsi
  {
    class AitkenRelaxation : public CouplingScheme
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        declare_relaxation(prm,
                           "initial relaxation",
                           "omega_0 in (0, 1] of the first iteration of every step.");
        prm.declare_entry("maximum relaxation",
                          "2",
                          dealii::Patterns::Double(),
                          "Bound on |omega_k| (Aitken's factor can exceed 1 when the fixed "
                          "point map contracts).");
      }
      explicit AitkenRelaxation(dealii::ParameterHandler &prm)
        : omega_0(get_relaxation(prm, "aitken", "initial relaxation"))
        , omega_max(prm.get_double("maximum relaxation"))
      {
        if (!(omega_max >= omega_0))
          throw InputError("fsi/aitken/maximum relaxation must be >= the initial relaxation");
        omega = omega_0;
      }
      void
      begin_step() override
      {
        k = 0;
      }
      Eigen::VectorXd
      next(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde) override
      {
        const Eigen::VectorXd r = x_tilde - x;
        if (k == 0)
          omega = omega_0;
        else
          {
            const Eigen::VectorXd dr = r - r_old;
            const double          d2 = dr.squaredNorm();
            if (d2 > 0)
              omega = std::clamp(-omega * r_old.dot(dr) / d2, -omega_max, omega_max);
          }
        r_old = r;
        ++k;
        return x + omega * r;
      }

    private:
      const double    omega_0, omega_max;
      unsigned int    k = 0;
      Eigen::VectorXd r_old;
    };

    VALVEFSI_REGISTER(CouplingScheme,
                      AitkenRelaxation,
                      "aitken",
                      "under-relaxation with Aitken's dynamic factor (Kuettler & Wall 2008), "
                      "as in the thesis.")
  } // namespace fsi
} // namespace valvefsi
