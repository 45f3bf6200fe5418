// Lagrangian platelets: particles seeded on a segment, carried along path lines of the fluid,
// each integrating the activation models along its own path (thesis 5.6 frames activation as
// a path integral; the transported fields of activation_transport.h are the Eulerian form).
// A cross-check of those fields: at a particle's position the field must equal the particle's
// value, since d phi/dt + u . grad phi = S is the particle's ODE seen from a fixed point.
#ifndef valvefsi_fluid_platelet_particles_h
#define valvefsi_fluid_platelet_particles_h

#include <valvefsi/fluid/hemodynamics_parameters.h>
#include <valvefsi/fluid/point_evaluation.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/grid/tria.h>

#include <string>
#include <vector>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class NavierStokes;
    template <int dim>
    class ActivationTransport;

    /**
     * The particle set is replicated: every rank holds every particle and takes part in one
     * point search per stage (Utilities::MPI::RemotePointEvaluation), so the states agree on
     * all ranks without an exchange of particles. That suits the 10^2-10^4 platelets of a
     * cross-check; deal.II's Particles::ParticleHandler, which distributes them with the
     * cells, would be the choice for 10^6.
     *
     * Per step t^n -> t^{n+1} (after the fluid's step): Heun's method for the path,
     * x* = x + dt u^n(x), x^{n+1} = x + dt/2 [u^n(x) + u^{n+1}(x*)], with u^n(x) kept from the
     * last step; tau^{n+1} from grad u^{n+1} at x^{n+1}; the stress accumulation by the
     * trapezoidal rule, the Soares psi by Heun's method, the loading integral
     * Q += |tau^{n+1} - tau^n| (exact for tau linear in time). A particle whose x* or x^{n+1}
     * lies outside the mesh has left: it is counted with its last values.
     */
    template <int dim>
    class PlateletParticles
    {
    public:
      PlateletParticles(const HemodynamicsParameters &parameters, double dynamic_viscosity);

      /// Throws InputError unless a seed lies in a cell of @p mesh (straight-sided cells: the
      /// mapping does not exist yet). Collective.
      void
      check_seeds(const dealii::Triangulation<dim> &mesh) const;
      /// The first release (at the solver's current time). Collective.
      void
      initialize(const NavierStokes<dim> &solver);
      /// Moves the particles over the step the solver has just accepted, integrates their
      /// models, releases new ones when a release time has passed. Collective.
      void
      advance(const NavierStokes<dim> &solver);

      /// Column names for the transported fields' names @p models (activation_linear, ...).
      static std::vector<std::string>
      columns(const std::vector<std::string> &models);
      /// The values of columns(): counts, then per model the particles' mean, the field's
      /// mean at their positions and the mean of those that left. Collective.
      std::vector<double>
      statistics(const ActivationTransport<dim> &transport) const;
      /// particles.csv-style table of the particles in the flow (rank 0 writes).
      void
      write_csv(const std::string &file, bool is_root) const;

    private:
      struct Particle
      {
        dealii::Point<dim>     x;
        dealii::Tensor<1, dim> u;            // velocity at x, at the last time level
        double                 tau      = 0; // scalar shear stress there [Pa]
        double                 sh       = 0; // stress accumulation [Pa s]
        double                 psi      = 0; // PAS^(1/beta) of the Soares model
        double                 age      = 0; // [s] since the release (or the reset)
        double                 loading  = 0; // int |d tau/dt| dt [Pa]
        double                 released = 0; // time of release
        unsigned int           id       = 0;
      };
      /// u (and, unless @p tau is null, tau) at @p points from the solver's current velocity;
      /// found[i] false outside. The search then holds these points.
      void
      evaluate(const NavierStokes<dim>               &solver,
               const std::vector<dealii::Point<dim>> &points,
               std::vector<dealii::Tensor<1, dim>>   &u,
               std::vector<double>                   *tau,
               std::vector<bool>                     &found);
      /// The release points: midpoints of the seed segment's pieces.
      std::vector<dealii::Point<dim>>
      seed_points() const;
      /// Appends the seeds found in the mesh, their values at index first + j of the arrays.
      void
      add_released(const std::vector<dealii::Point<dim>>     &seeds,
                   unsigned int                               first,
                   const std::vector<dealii::Tensor<1, dim>> &u,
                   const std::vector<double>                 &tau,
                   const std::vector<bool>                   &found,
                   double                                     time);
      double
      pas(double psi) const;

      const HemodynamicsParameters parameters;
      const double                 mu;
      const bool                   soares, loading_rate;
      std::vector<Particle>        particles;
      PointEvaluation<dim>         search;       // holds the particles' positions
      std::vector<unsigned int>    search_index; // particle i is point search_index[i] there
      double                       last_time = 0, next_release = 0;
      unsigned int                 next_id = 0;
      // those that left: count and the sums of their values per model
      unsigned int exited    = 0;
      double       exited_sh = 0, exited_pas = 0;
    };
  } // namespace fluid
} // namespace valvefsi

#endif
