// Shear-induced platelet activation in an Eulerian frame: scalar fields carried by the flow
// with a source from the local scalar shear stress (thesis 5.6, 6.7; doc/theory/hemodynamics.md).
#ifndef valvefsi_fluid_activation_transport_h
#define valvefsi_fluid_activation_transport_h

#include <valvefsi/fluid/hemodynamics_parameters.h>

#include <deal.II/base/partitioner.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class NavierStokes;

    /**
     * The activation fields of 'fluid/hemodynamics/platelet activation/models' on the fluid
     * mesh (continuous Q1 or Q2), each solving d phi/dt + u . grad phi - div(D grad phi) = S
     * with the fluid's velocity at the new time level: BDF2 (BDF1 on the first step and after
     * a reset), streamline-upwind Petrov-Galerkin stabilisation, the source explicit in phi,
     * and phi = 0 imposed weakly where blood enters (u.n < 0 on the inflow boundaries).
     * Models:
     *  - linear: S = tau, the scalar shear stress [Pa] (the stress accumulation, Pa s);
     *  - soares: the platelet activity state of Soares et al. (2013) (see the theory page),
     *    with the stress accumulation and the stress history it needs as further fields.
     */
    template <int dim>
    class ActivationTransport
    {
    public:
      ActivationTransport(const HemodynamicsParameters &parameters, double dynamic_viscosity);
      ~ActivationTransport();

      /// Distributes the degrees of freedom on the solver's mesh; the fields start at 0.
      void
      initialize(const NavierStokes<dim> &solver);
      /// Advances the fields from the solver's previous time to its current one (after an
      /// accepted fluid step). Throws SolverError if a linear solve fails, InputError if the
      /// fluid mesh changed (mesh adaptation is not transferred to these fields).
      void
      advance(const NavierStokes<dim> &solver);

      /// Names of the reported fields (one per model).
      const std::vector<std::string> &
      names() const
      {
        return field_names;
      }
      /// All transported scalars (stress_accumulation, soares_psi, age, loading) and their
      /// ghosted fields.
      const std::vector<std::string> &
      scalar_names() const
      {
        return scalar_names_;
      }
      const dealii::TrilinosWrappers::MPI::Vector &
      scalar(const unsigned int i) const
      {
        return phi[i];
      }
      /// int phi dV over the domain and over each region, then min and max of phi, per model.
      std::vector<double>
      statistics(const NavierStokes<dim> &solver) const;
      const dealii::DoFHandler<dim> &
      dof_handler() const
      {
        return dof;
      }
      /// The ghosted field of model @p i (in names() order).
      const dealii::TrilinosWrappers::MPI::Vector &
      field(unsigned int i) const;
      /// Seconds spent in advance() so far (this rank).
      double
      wall_time() const
      {
        return seconds;
      }
      /// Of which the assembly (projection of tau included).
      double
      assembly_time() const
      {
        return assembly_seconds;
      }
      /// 'fct': the mean of the limiter's factors over all nonzero antidiffusive fluxes, fields
      /// and steps (1: the Galerkin scheme, 0: the low-order one); else -1.
      double
      mean_correction_factor() const
      {
        return alpha_cells > 0 ? alpha_sum / alpha_cells : -1.;
      }

    private:
      typename dealii::DoFHandler<dim>::active_cell_iterator
                                                  velocity_at(const NavierStokes<dim>                                      &solver,
                                                              const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                                                              const std::vector<dealii::Point<dim>>                        &x,
                                                              dealii::FEValues<dim>                                        &fu,
                                                              std::vector<dealii::Tensor<1, dim>>                          &u,
                                                              std::vector<double>                                          &tau) const;
      mutable std::vector<dealii::Tensor<2, dim>> grad_scratch;
      // flux-corrected transport: limits the antidiffusive fluxes towards
      // the Galerkin scheme and adds them to the low-order solution @p u (owned layout) of
      // scalar @p k
      void
      correct_low_order(unsigned int k, dealii::TrilinosWrappers::MPI::Vector &u, double dt);
      // per locally owned cell (in iteration order): the discrete diffusion D^e, then the
      // consistent mass M^e (both dofs_per_cell^2, row-major)
      std::vector<double> fct_element_matrices;
      // the ghosted layout of the fields for the limiter's vectors (made per mesh), and the
      // lumped mass (assembled with the low-order matrix, shared by all fields)
      std::shared_ptr<const dealii::Utilities::MPI::Partitioner> fct_partitioner;
      dealii::LinearAlgebra::distributed::Vector<double>         fct_lumped_mass;
      double                                                     alpha_sum = 0, alpha_cells = 0;
      void
                                             project_shear_stress(const NavierStokes<dim>               &solver,
                                                                  dealii::TrilinosWrappers::MPI::Vector &tau_h) const;
      const HemodynamicsParameters           parameters;
      const double                           mu;
      dealii::FE_Q<dim>                      fe;
      dealii::DoFHandler<dim>                dof;
      dealii::AffineConstraints<double>      constraints;
      dealii::IndexSet                       owned, relevant;
      dealii::TrilinosWrappers::SparseMatrix matrix;
      // the weighted mass matrix of the projection of tau (assembled once per mesh)
      mutable dealii::TrilinosWrappers::SparseMatrix       mass;
      mutable dealii::TrilinosWrappers::PreconditionJacobi mass_preconditioner;
      // per transported scalar, then tau_h at t^{n+1} and at t^n: phi^n, phi^{n-1} (ghosted)
      std::vector<dealii::TrilinosWrappers::MPI::Vector> phi, phi_old;
      dealii::TrilinosWrappers::MPI::Vector              pas; // Soares: psi^beta in [0, 1]
      std::vector<std::string>                           scalar_names_; // all transported scalars
      std::vector<std::string>         field_names; // the reported ones (one per model)
      std::vector<unsigned int>        reported;    // their index among the scalars
      unsigned int                     steps_since_reset = 0, total_steps = 0;
      double                           last_time = 0, last_dt = 0;
      dealii::types::global_cell_index mesh_cells = 0;
      double                           seconds = 0, assembly_seconds = 0;
    };
  } // namespace fluid
} // namespace valvefsi

#endif
