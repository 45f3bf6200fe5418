// Parameters of the blood-damage measures (subsection `fluid/hemodynamics`): the scalar shear
// stress of thesis eq. 5.1 with its histograms, and shear-induced platelet activation as
// transported scalars (thesis 5.5-5.6, 6.6-6.7; doc/theory/hemodynamics.md).
#ifndef valvefsi_fluid_hemodynamics_parameters_h
#define valvefsi_fluid_hemodynamics_parameters_h

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace fluid
  {
    /// A named axis-parallel box of the flow (lower and upper corner, dim coordinates each).
    struct Region
    {
      std::string         name;
      std::vector<double> lower, upper;
      template <typename PointType>
      bool
      contains(const PointType &x, const unsigned int dim) const
      {
        for (unsigned int d = 0; d < dim; ++d)
          if (x[d] < lower[d] || x[d] > upper[d])
            return false;
        return true;
      }
    };

    /**
     * Constants of the platelet activity state model of Soares et al. (2013), for the stress
     * in dyn/cm^2 and time in s (doc/theory/hemodynamics.md):
     * dPAS/dt = (1 - PAS) [S_r PAS SH + C^(1/beta) beta PAS^((beta-1)/beta) tau^(alpha/beta)
     *                      + C_r^(1/delta) delta PAS^((delta-1)/delta) R^(gamma/delta)],
     * SH the stress accumulation, R the mean loading rate |d tau/dt| along the path.
     */
    struct SoaresConstants
    {
      double C = 1.4854e-7, alpha = 1.4854, beta = 1.4401;    // generation (power law)
      double S_r = 1.5701e-7;                                 // sensitization
      double C_r = 1.3889e-4, gamma = 0.5720, delta = 1.5125; // loading rate
    };

    /**
     * d psi/dt of the Soares model for psi = PAS^(1/beta) (doc/theory/hemodynamics.md):
     * (1 - PAS) [C^(1/b) tau^(a/b) + S_r SH psi / b + (d/b) C_r^(1/d) R^(g/d) psi^(1-b/d)] with
     * the stress @p tau [Pa], the stress accumulation @p sh [Pa s], @p psi >= 0 and the mean
     * loading rate @p loading [Pa/s] (negative: the loading-rate term is left out); the
     * stresses are converted to dyn/cm^2 here. The Eulerian transport and the Lagrangian
     * particles share this function.
     */
    inline double
    soares_psi_rate(const SoaresConstants &c,
                    const double           tau,
                    const double           sh,
                    const double           psi,
                    const double           loading)
    {
      constexpr double dyn_per_pa = 10.; // 1 Pa = 10 dyn/cm^2
      const double     pas        = std::min(std::pow(psi, c.beta), 1.);
      double growth = std::pow(c.C, 1. / c.beta) * std::pow(dyn_per_pa * tau, c.alpha / c.beta) +
                      c.S_r * (dyn_per_pa * sh) * psi / c.beta;
      if (loading >= 0)
        growth += c.delta / c.beta * std::pow(c.C_r, 1. / c.delta) *
                  std::pow(dyn_per_pa * loading, c.gamma / c.delta) *
                  std::pow(psi, 1. - c.beta / c.delta);
      return (1. - pas) * growth;
    }

    /// Lagrangian platelets of 'fluid/hemodynamics/platelet activation/particles': seeded on a
    /// segment, carried along path lines, the activation models integrated along each path.
    struct ParticleParameters
    {
      std::vector<double> seed_start, seed_end; // the segment (dim coordinates each)
      unsigned int        seeds            = 0; // 0: no particles
      double              release_interval = 0; // [s]; 0: one release at t = 0
      bool
      enabled() const
      {
        return seeds > 0;
      }
    };

    struct HemodynamicsParameters
    {
      // scalar shear stress (postprocessor 'shear stress')
      std::vector<Region> shear_regions;          // statistics and histograms per box
      std::vector<double> shear_thresholds;       // [Pa] columns of volume fractions above
      double              bin_width       = 0.01; // [Pa] (0.1 dyn/cm^2, thesis fig. 5.9)
      double              bin_limit       = 10;   // [Pa] upper end of the last regular bin
      double              histogram_start = 0, histogram_end = 1e300;

      // platelet activation (postprocessor 'platelet activation')
      std::vector<std::string>  activation_models;  // linear, soares
      std::vector<unsigned int> inflow_boundaries;  // activation 0 where u.n < 0 there
      std::vector<Region>       activation_regions; // integrals in the monitor
      double                    diffusivity  = 0;   // [m^2/s]
      double                    reset_period = 0;   // 0: never reset
      unsigned int              degree       = 1;
      bool                      fct          = false; // flux-corrected transport (else SUPG)
      SoaresConstants           soares;
      ParticleParameters        particles;
      bool
      activation_enabled() const
      {
        return !activation_models.empty();
      }
    };
  } // namespace fluid
} // namespace valvefsi

#endif
