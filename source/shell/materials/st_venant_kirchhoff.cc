#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/material.h>

namespace valvefsi
{
  namespace shell
  {
    /**
     * St. Venant-Kirchhoff shell: linear relation between second Piola-Kirchhoff stress and
     * Green-Lagrange strain under plane stress, integrated exactly through the thickness:
     * W = h/2 E:C:E + h^3/24 K:C:K.
     */
    class StVenantKirchhoff : public Material
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        prm.declare_entry("Young's modulus",
                          "1",
                          dealii::Patterns::Double(0.),
                          "Young's modulus E (Pa).");
        prm.declare_entry("Poisson's ratio",
                          "0",
                          dealii::Patterns::Double(-1., 0.5),
                          "Poisson's ratio nu (-1 < nu < 1/2).");
      }

      explicit StVenantKirchhoff(dealii::ParameterHandler &prm)
        : young(prm.get_double("Young's modulus"))
        , poisson(prm.get_double("Poisson's ratio"))
      {
        if (!(young > 0.))
          throw InputError("shell/material/st venant-kirchhoff: 'Young's modulus' must be > 0");
        if (!(poisson > -1. && poisson < 0.5))
          throw InputError(
            "shell/material/st venant-kirchhoff: 'Poisson's ratio' must lie in (-1, 0.5)");
        // q(a) = a.C.a with C = lambda (1 1 0)(1 1 0)^T + 2 mu diag(1, 1, 2), plane stress
        const double lambda = young * poisson / (1. - poisson * poisson);
        const double mu     = young / (2. * (1. + poisson));
        C << lambda + 2. * mu, lambda, 0., lambda, lambda + 2. * mu, 0., 0., 0., 4. * mu;
      }

      Number
      energy(const std::array<Number, 6> &s, const double h) const override
      {
        const double lambda = young * poisson / (1. - poisson * poisson); // plane stress
        const double mu     = young / (2. * (1. + poisson));
        auto         q      = [&](const Number &a11, const Number &a22, const Number &a12) {
          const Number trace = a11 + a22;
          return lambda * trace * trace + 2. * mu * (a11 * a11 + a22 * a22 + 2. * a12 * a12);
        };
        return (0.5 * h) * q(s[0], s[1], s[2]) + (h * h * h / 24.) * q(s[3], s[4], s[5]);
      }

      /// The energy is quadratic: W = h/2 E.C.E + h^3/24 K.C.K with the plane-stress C.
      void
      evaluate(const std::array<double, 6> &s, const double h, Values &out) const override
      {
        const Eigen::Vector3d e(s[0], s[1], s[2]), k(s[3], s[4], s[5]);
        const double          fm = 0.5 * h, fb = h * h * h / 24.;
        const Eigen::Vector3d Ce = C * e, Ck = C * k;
        out.value              = fm * e.dot(Ce) + fb * k.dot(Ck);
        out.gradient.head<3>() = (2. * fm) * Ce;
        out.gradient.tail<3>() = (2. * fb) * Ck;
        out.hessian.setZero();
        out.hessian.topLeftCorner<3, 3>()     = (2. * fm) * C;
        out.hessian.bottomRightCorner<3, 3>() = (2. * fb) * C;
      }

      double
      reference_modulus() const override
      {
        return young;
      }

    private:
      const double    young, poisson;
      Eigen::Matrix3d C; ///< of the quadratic form of evaluate()
    };

    VALVEFSI_REGISTER_SHELL_MATERIAL(StVenantKirchhoff,
                                     "st venant-kirchhoff",
                                     "isotropic St. Venant-Kirchhoff (E, nu), exact thickness "
                                     "integration; the linear-elastic shell at small strain.")
  } // namespace shell
} // namespace valvefsi
