// Forcing terms: contributions of other components (immersed boundaries, volume forces) to the
// momentum system of a NavierStokes step, by composition: the solver asks each attached term to
// add to its matrix and right-hand side after its own cell loop and before the solve.
#ifndef valvefsi_fluid_forcing_h
#define valvefsi_fluid_forcing_h

#include <deal.II/base/function.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class NavierStokes;

    /// What a forcing term needs to know of the step being solved.
    struct StepContext
    {
      double       time            = 0; ///< t^{n+1}
      double       time_step       = 0; ///< dt
      double       bdf_coefficient = 1; ///< a0: the matrix holds (a0 / dt) M for du/dt
      bool         bdf2            = false;
      unsigned int step            = 0; ///< n + 1
      unsigned int solve_index     = 0; ///< 0 for the first solve_step() of the step, 1, ...
      /// false: the solver keeps the matrix of the previous solve (constant operator of the
      /// explicit convection, and no term reported matrix_entries_changed()); the term adds
      /// to the right-hand side only, resolving inhomogeneous Dirichlet values with its local
      /// matrix (the four-argument distribute_local_to_global with a local matrix).
      bool assemble_matrix = true;
    };

    /**
     * A term of the momentum equation supplied from outside the solver. The momentum equation is
     * in kinematic form (divided by the density): a force density g (N/m^3) enters as g / rho.
     * A term adds its cell or point contributions through solver.velocity_constraints()
     * (distribute_local_to_global), so that hanging nodes and Dirichlet rows stay consistent;
     * matrix entries go in together with the right-hand side (the five-argument form, with a
     * zero local vector if need be), so that inhomogeneous Dirichlet values are accounted for;
     * entries must lie in the cell-coupling sparsity of the velocity DoFs: between DoFs of one
     * cell and of the same velocity component, or of any two components once the solver was
     * told so by set_velocity_component_coupling(true). The solver compresses matrix and vector
     * after all terms have added. Terms that add to the matrix should keep it symmetric where they
     * can, so that the momentum preconditioners keep working.
     */
    template <int dim>
    class ForcingTerm
    {
    public:
      virtual ~ForcingTerm() = default;

      /// Adds to the momentum matrix and right-hand side of the step described by @p context.
      virtual void
      add_to_momentum(const NavierStokes<dim>                &solver,
                      const StepContext                      &context,
                      dealii::TrilinosWrappers::SparseMatrix &matrix,
                      dealii::TrilinosWrappers::MPI::Vector  &rhs) = 0;

      /// Whether the matrix entries this term adds changed since the previous step (e.g. a
      /// moving immersed surface): the solver then rebuilds its momentum preconditioner instead
      /// of reusing it for 'preconditioner rebuild interval' steps. Default: no.
      virtual bool
      matrix_changed() const
      {
        return false;
      }

      /// Whether the matrix entries this term would add differ from those it added at its last
      /// call with context.assemble_matrix (any motion of a surface through the cells counts).
      /// With a constant momentum operator the solver reassembles the system matrix only then.
      /// Default: yes (always reassembled).
      virtual bool
      matrix_entries_changed() const
      {
        return true;
      }

      /// Optionally adds to the right-hand side of the pressure-increment Poisson problem
      /// (the solver's rhs is -(a0 / dt) (div u~, q)); entries through the constraints of the
      /// pressure increment are the term's business. Default: nothing.
      virtual void
      add_to_projection(const NavierStokes<dim> &,
                        const StepContext &,
                        dealii::TrilinosWrappers::MPI::Vector &)
      {}
    };

    /**
     * A volume force density given as a function of (x, t) in kinematic units (m/s^2), added as
     * (f(t^{n+1}), v) to the right-hand side; the same term as the parsed 'body force' of the
     * fluid subsection, for drivers that set a force at run time.
     */
    template <int dim>
    class VolumeForcing : public ForcingTerm<dim>
    {
    public:
      /// @p force has dim components; it is not copied and must outlive this object.
      explicit VolumeForcing(dealii::Function<dim> &force);

      void
      add_to_momentum(const NavierStokes<dim>                &solver,
                      const StepContext                      &context,
                      dealii::TrilinosWrappers::SparseMatrix &matrix,
                      dealii::TrilinosWrappers::MPI::Vector  &rhs) override;
      /// Adds to the right-hand side only.
      bool
      matrix_entries_changed() const override
      {
        return false;
      }

    private:
      dealii::Function<dim> &force;
    };
  } // namespace fluid
} // namespace valvefsi

#endif
