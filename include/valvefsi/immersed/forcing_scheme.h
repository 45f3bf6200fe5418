// Forcing schemes of the immersed surfaces, registered by name (subsection immersed/<name>).
//
// Every scheme forces the fluid at the surface quadrature points x_q (weights w_q) with the
// kinematic line/surface force density
//     f_q = -beta (u(x_q) - w_q) - lambda_q n_q,
// the first term implicit in the momentum matrix (beta N_i N_j w_q: symmetric, component-wise),
// the second explicit. Schemes differ in the penalty beta, in how lambda evolves, and in the
// extra volume terms near the surface. doc/theory/immersed.md derives them.
#ifndef valvefsi_immersed_forcing_scheme_h
#define valvefsi_immersed_forcing_scheme_h

#include <valvefsi/core/registry.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace immersed
  {
    class ForcingScheme
    {
    public:
      /// Declares 'penalty' (beta) in a scheme's subsection, and reads it (> 0, else an
      /// InputError naming @p scheme).
      static void
      declare_penalty(dealii::ParameterHandler &prm);
      static double
      read_penalty(dealii::ParameterHandler &prm, const std::string &scheme);

      virtual ~ForcingScheme() = default;

      /// Sizes the multipliers: one per quadrature point of each surface (zero initially).
      void
      initialize(const std::vector<unsigned int> &points_per_surface)
      {
        lambda.resize(points_per_surface.size());
        for (std::size_t s = 0; s < lambda.size(); ++s)
          lambda[s].assign(points_per_surface[s], 0.0);
      }
      /// beta [m/s]: force density per unit slip velocity, divided by the density.
      virtual double
      penalty() const = 0;
      /// gamma [m^2/s] of the grad-div term gamma (div u, div v) on the cells the surfaces cut.
      virtual double
      grad_div() const
      {
        return 0;
      }
      /// Normal multiplier lambda_q (kinematic pressure jump, m^2/s^2) of the step being solved.
      double
      multiplier(const unsigned int surface, const unsigned int q) const
      {
        return lambda[surface][q];
      }
      /// After an accepted step: update the multipliers from the normal slip (u - w).n at the
      /// points of each surface. Default: none (lambda stays zero).
      virtual void
      accept_step(const std::vector<std::vector<double>> &normal_slip)
      {
        (void)normal_slip;
      }
      void
      save(std::ostream &out) const;
      void
      load(std::istream &in);

    protected:
      std::vector<std::vector<double>> lambda;
    };
  } // namespace immersed
} // namespace valvefsi

#endif
