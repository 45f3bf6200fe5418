#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/material.h>

#include <cmath>

namespace valvefsi
{
  namespace shell
  {
    /**
     * Neo-Hookean thin shell under plane stress, integrated through the thickness with Gauss
     * points (strain E + zeta K at each). Incompressible: psi = mu/2 (I1 - 3) with C33 = 1/det C.
     * Compressible: psi = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2 with C33 from S33 = 0,
     * solved by Newton's method inside the automatic differentiation so that the tangent stays
     * exact (Kiendl et al. 2015 use the same condensation).
     */
    class NeoHookean : public Material
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        prm.declare_entry("Young's modulus",
                          "1",
                          dealii::Patterns::Double(0.),
                          "Small-strain Young's modulus E (Pa); shear modulus mu = E/(2(1+nu)).");
        prm.declare_entry("Poisson's ratio",
                          "0.3",
                          dealii::Patterns::Double(-1., 0.5),
                          "Small-strain Poisson's ratio; ignored when incompressible.");
        prm.declare_entry("incompressible",
                          "false",
                          dealii::Patterns::Bool(),
                          "Incompressible model (mu = E/3, thickness change from det F = 1).");
        prm.declare_entry("thickness points",
                          "3",
                          dealii::Patterns::Integer(1, 8),
                          "Gauss points through the thickness.");
      }

      explicit NeoHookean(dealii::ParameterHandler &prm)
        : young(prm.get_double("Young's modulus"))
        , poisson(prm.get_double("Poisson's ratio"))
        , incompressible(prm.get_bool("incompressible"))
      {
        if (!(young > 0.))
          throw InputError("shell/material/neo-hookean: 'Young's modulus' must be > 0");
        if (!incompressible && !(poisson > -1. && poisson < 0.5))
          throw InputError("shell/material/neo-hookean: 'Poisson's ratio' must lie in (-1, 0.5) "
                           "for the compressible model (set 'incompressible = true' for 0.5)");
        mu     = incompressible ? young / 3. : young / (2. * (1. + poisson));
        lambda = incompressible ? 0. : young * poisson / ((1. + poisson) * (1. - 2. * poisson));
        thickness_rule(prm.get_integer("thickness points"), z, w);
      }

      Number
      energy(const std::array<Number, 6> &s, const double h) const override
      {
        Number total(0.);
        for (unsigned int q = 0; q < z.size(); ++q)
          {
            const double zeta = z[q] * h;
            const Number c11  = 1. + 2. * (s[0] + zeta * s[3]);
            const Number c22  = 1. + 2. * (s[1] + zeta * s[4]);
            const Number c12  = 2. * (s[2] + zeta * s[5]);
            const Number det  = c11 * c22 - c12 * c12;
            if (!(det.v > 0.))
              throw SolverError("neo-hookean: in-plane stretch det C <= 0 (element inverted)");
            Number psi;
            if (incompressible)
              psi = (0.5 * mu) * (c11 + c22 + 1. / det - 3.);
            else
              {
                const Number c33  = transverse_stretch(det);
                const Number logj = 0.5 * log(det * c33);
                psi =
                  (0.5 * mu) * (c11 + c22 + c33 - 3.) - mu * logj + (0.5 * lambda) * logj * logj;
              }
            total += (w[q] * h) * psi;
          }
        return total;
      }

      double
      reference_modulus() const override
      {
        return young;
      }

    private:
      // C33 from S33 = 0: mu (C33 - 1) + lambda ln J = 0, ln J = ln(det C33)/2
      Number
      transverse_stretch(const Number &det) const
      {
        // Newton on y = ln C33: g(y) = mu (e^y - 1) + lambda (ln det + y)/2 is increasing and
        // convex, so the iteration cannot leave C33 > 0 (Newton on C33 itself can overshoot)
        if (!(det.v > 0.))
          throw SolverError("neo-hookean: no positive thickness stretch (element inverted)");
        const double log_det = std::log(det.v);
        double       y       = 0.;
        for (int it = 0; it < 100; ++it)
          {
            const double g  = mu * (std::exp(y) - 1.) + 0.5 * lambda * (log_det + y);
            const double dg = mu * std::exp(y) + 0.5 * lambda;
            const double dy = g / dg;
            y -= dy;
            if (std::abs(dy) < 1e-15 * std::max(1., std::abs(y)))
              break;
          }
        const double c = std::exp(y);
        // Newton steps in AD arithmetic carry the exact derivatives of the implicit solution
        Number cad(c);
        for (int it = 0; it < 2; ++it)
          {
            const Number f  = mu * (cad - 1.) + (0.5 * lambda) * log(det * cad);
            const Number df = mu + (0.5 * lambda) / cad;
            cad             = cad - f / df;
          }
        return cad;
      }

      const double        young, poisson;
      const bool          incompressible;
      double              mu, lambda;
      std::vector<double> z, w;
    };

    VALVEFSI_REGISTER_SHELL_MATERIAL(
      NeoHookean,
      "neo-hookean",
      "compressible or incompressible Neo-Hookean under plane stress, "
      "Gauss integration through the thickness.")
  } // namespace shell
} // namespace valvefsi
