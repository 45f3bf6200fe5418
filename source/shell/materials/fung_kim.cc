#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/material.h>

#include <cmath>

namespace valvefsi
{
  namespace shell
  {
    /**
     * Anisotropic pericardial-tissue shell of Kim et al. (2006, 2007), thesis eqs. 2.26-2.28.
     * Membrane: Fung-type W_m = h c/2 (exp(Q) - 1),
     *   Q = A1 E11^2 + A2 E22^2 + 2 A3 E11 E22 + A4 E12^2 + 2 A5 E11 E12 + 2 A6 E22 E12,
     * so that S11 = c exp(Q)(A1 E11 + A3 E22 + A5 E12) etc. as in eq. 2.26.
     * Bending (quadratic moment-curvature law from three-point bending tests, eq. 2.28):
     *   W_b = h^3/12 [a1/2 K11^2 + b1/3 |K11|^3 + a2/2 K22^2 + b2/3 |K22|^3
     *                 + (a1+a2)/4 K11 K22 + (a1+a2)/8 K12^2].
     * Index 1 is the preferred fiber direction, 2 the cross-fiber direction.
     */
    class FungKim : public Material
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        prm.declare_entry("c",
                          "14.42e3",
                          dealii::Patterns::Double(0.),
                          "Fung constant c (Pa); Kim et al.: 14.42 kPa.");
        const char *defaults[6] = {"61.27", "70.37", "5.11", "14.20", "3.10", "2.01"};
        for (int i = 0; i < 6; ++i)
          prm.declare_entry("A" + std::to_string(i + 1),
                            defaults[i],
                            dealii::Patterns::Double(),
                            "Fung constant A" + std::to_string(i + 1) +
                              " (dimensionless); Kim et al. value by default.");
        prm.declare_entry("a1",
                          "0.443e6",
                          dealii::Patterns::Double(0.),
                          "Bending modulus a1 along the fibers (Pa); Kim et al.: 0.443 N/mm^2.");
        prm.declare_entry("a2",
                          "0.620e6",
                          dealii::Patterns::Double(0.),
                          "Bending modulus a2 across the fibers (Pa); Kim et al.: 0.620 N/mm^2.");
        prm.declare_entry("b1",
                          "4302",
                          dealii::Patterns::Double(0.),
                          "Quadratic bending coefficient b1 (N/m); Kim et al.: 4.302 N/mm.");
        prm.declare_entry("b2",
                          "6023",
                          dealii::Patterns::Double(0.),
                          "Quadratic bending coefficient b2 (N/m); Kim et al.: 6.023 N/mm.");
      }

      explicit FungKim(dealii::ParameterHandler &prm)
        : c(prm.get_double("c"))
        , a1(prm.get_double("a1"))
        , a2(prm.get_double("a2"))
        , b1(prm.get_double("b1"))
        , b2(prm.get_double("b2"))
      {
        for (int i = 0; i < 6; ++i)
          A[i] = prm.get_double("A" + std::to_string(i + 1));
        // Q must be a positive definite form for a stable (convex at the origin) material
        form << A[0], A[2], A[4], A[2], A[1], A[5], A[4], A[5], A[3];
        if (form.llt().info() != Eigen::Success)
          throw InputError("shell/material/fung kim: the quadratic form Q with A1..A6 is not "
                           "positive definite (unstable material); check A1..A6");
      }

      Number
      energy(const std::array<Number, 6> &s, const double h) const override
      {
        const Number &E11 = s[0], &E22 = s[1], &E12 = s[2];
        const Number  Q = A[0] * E11 * E11 + A[1] * E22 * E22 + 2. * A[2] * E11 * E22 +
                         A[3] * E12 * E12 + 2. * A[4] * E11 * E12 + 2. * A[5] * E22 * E12;
        if (Q.v > 700.)
          throw SolverError("fung kim: exponent Q > 700 (strains far outside the fitted range)");
        const Number  membrane = (0.5 * c * h) * (exp(Q) - 1.);
        const Number &K11 = s[3], &K22 = s[4], &K12 = s[5];
        const Number  bending = (0.5 * a1) * K11 * K11 + (b1 / 3.) * abs(K11) * K11 * K11 +
                               (0.5 * a2) * K22 * K22 + (b2 / 3.) * abs(K22) * K22 * K22 +
                               (0.25 * (a1 + a2)) * K11 * K22 + (0.125 * (a1 + a2)) * K12 * K12;
        return membrane + (h * h * h / 12.) * bending;
      }

      /// Closed form of energy(): the same expressions differentiated by hand.
      void
      evaluate(const std::array<double, 6> &s, const double h, Values &out) const override
      {
        const Eigen::Matrix3d &F = form;
        const Eigen::Vector3d  E(s[0], s[1], s[2]);
        const Eigen::Vector3d  FE = F * E;
        const double           Q  = E.dot(FE);
        if (Q > 700.)
          throw SolverError("fung kim: exponent Q > 700 (strains far outside the fitted range)");
        const double m = 0.5 * c * h * std::exp(Q);
        // membrane (c h/2)(e^Q - 1): gradient m dQ, Hessian m (dQ dQ^T + d2Q), dQ = 2 F E
        out.hessian.setZero();
        out.gradient.head<3>()            = (2. * m) * FE;
        out.hessian.topLeftCorner<3, 3>() = m * (4. * FE * FE.transpose() + 2. * F);
        const double K11 = s[3], K22 = s[4], K12 = s[5], f = h * h * h / 12.,
                     mix     = 0.25 * (a1 + a2);
        const double bending = (0.5 * a1) * K11 * K11 + (b1 / 3.) * std::abs(K11) * K11 * K11 +
                               (0.5 * a2) * K22 * K22 + (b2 / 3.) * std::abs(K22) * K22 * K22 +
                               mix * K11 * K22 + (0.5 * mix) * K12 * K12;
        out.value         = (0.5 * c * h) * (std::exp(Q) - 1.) + f * bending;
        out.gradient[3]   = f * (a1 * K11 + b1 * std::abs(K11) * K11 + mix * K22);
        out.gradient[4]   = f * (a2 * K22 + b2 * std::abs(K22) * K22 + mix * K11);
        out.gradient[5]   = f * mix * K12;
        out.hessian(3, 3) = f * (a1 + 2. * b1 * std::abs(K11));
        out.hessian(4, 4) = f * (a2 + 2. * b2 * std::abs(K22));
        out.hessian(3, 4) = out.hessian(4, 3) = f * mix;
        out.hessian(5, 5)                     = f * mix;
      }

      double
      reference_modulus() const override
      {
        return std::max(c * A[0], a1);
      }

      bool
      is_anisotropic() const override
      {
        return true;
      }

    private:
      const double    c, a1, a2, b1, b2;
      double          A[6];
      Eigen::Matrix3d form; ///< Q = E.form.E, E = (E11, E22, E12)
    };

    VALVEFSI_REGISTER_SHELL_MATERIAL(
      FungKim,
      "fung kim",
      "anisotropic Fung-type pericardium (Kim et al.; thesis eqs. "
      "2.26-2.28) with a quadratic moment-curvature bending law; needs "
      "a fiber direction.")
  } // namespace shell
} // namespace valvefsi
