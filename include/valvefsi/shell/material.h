// Constitutive models of thin shells, written as strain energies per unit reference area.
#ifndef valvefsi_shell_material_h
#define valvefsi_shell_material_h

#include <valvefsi/core/registry.h>

#include <valvefsi/shell/hyper_dual.h>

#include <array>

namespace valvefsi
{
  namespace shell
  {
    /**
     * A thin-shell material. Kirchhoff-Love kinematics give, at each point of the mid-surface, the
     * membrane Green-Lagrange strain E (thesis eq. 2.16) and the bending strain K (eq. 2.17); the
     * strain through the thickness is E + zeta K. A material returns the strain energy per unit
     * reference area W(E, K), thickness integration included. Its derivatives are the stress
     * resultants (membrane force n = dW/dE, moment m = dW/dK) and the exact material tangent;
     * they come from automatic differentiation, so a model is fully defined by its energy.
     *
     * Strain components are Cartesian in the local material frame (e1 = preferred fiber direction
     * for anisotropic models): {E11, E22, E12, K11, K22, K12}, E12 the tensor (not engineering)
     * shear component.
     */
    class Material
    {
    public:
      using Number = HyperDual<6>;

      /// The energy with its gradient and Hessian in the six strains.
      struct Values
      {
        double                      value = 0.;
        Eigen::Matrix<double, 6, 1> gradient;
        Eigen::Matrix<double, 6, 6> hessian;
      };

      virtual ~Material() = default;

      /**
       * Energy, gradient and Hessian at @p strain: by default energy() in hyper-dual
       * arithmetic; a model with a closed form overrides it (the element loop calls this at
       * every quadrature point of every Newton iteration).
       */
      virtual void
      evaluate(const std::array<double, 6> &strain, double thickness, Values &out) const;

      /// Strain energy per unit reference area for shell thickness @p thickness.
      virtual Number
      energy(const std::array<Number, 6> &strain, double thickness) const = 0;

      /// A modulus (Pa) that sets the scale of boundary penalties and stability checks.
      virtual double
      reference_modulus() const = 0;

      /// True if the model needs a fiber direction.
      virtual bool
      is_anisotropic() const
      {
        return false;
      }
    };

    using MaterialRegistry = Registry<Material>;

    /// Gauss-Legendre points and weights on [-1/2, 1/2] for thickness integration.
    void
    thickness_rule(unsigned int n, std::vector<double> &points, std::vector<double> &weights);
  } // namespace shell
} // namespace valvefsi

#define VALVEFSI_REGISTER_SHELL_MATERIAL(classname, name, description) \
  VALVEFSI_REGISTER(::valvefsi::shell::Material, classname, name, description)

#endif
