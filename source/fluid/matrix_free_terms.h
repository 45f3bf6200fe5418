// Matrix-free (sum-factorization) evaluation of the fluid's per-step right-hand sides; internal
// to the fluid module. Used for 'fluid/linear solvers/right-hand side evaluation = matrix-free'
// in Cartesian geometries: the volume terms of the explicit (IMEX) momentum right-hand side and
// the divergence right-hand sides of the projection. The face terms and the lifting of
// inhomogeneous Dirichlet values stay with the FEValues loops of the callers.
#ifndef valvefsi_fluid_matrix_free_terms_h
#define valvefsi_fluid_matrix_free_terms_h

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>

namespace valvefsi
{
  namespace fluid
  {
    namespace internal
    {
      /// Coefficients of the explicit momentum right-hand side (see navier_stokes_explicit.cc):
      ///   (f + (-a1 u^n - a2 u^{n-1})/dt - (u*.grad) u*, v) + (p#, div v) - (nu_t grad u*, grad v)
      /// with u* = e0 u^n + e1 u^{n-1}, p# = p^n + b1 phi^n + b2 phi^{n-1} and the Smagorinsky
      /// eddy viscosity nu_t = (C_s Delta)^2 sqrt(2 S(u*):S(u*)) when smagorinsky_constant > 0.
      template <int dim>
      struct ExplicitMomentumCoefficients
      {
        double                       dt = 1, a1 = -1, a2 = 0, b1 = 0, b2 = 0, e0 = 1, e1 = 0;
        double                       smagorinsky_constant = 0;
        const dealii::Function<dim> *body_force           = nullptr; // nullptr: zero
      };

      /// Largest CFL number dt |u*| degree / diameter, diffusion number dt nu_t (degree /
      /// diameter)^2 and eddy viscosity over the quadrature points of the locally owned cells.
      struct ExplicitMomentumBounds
      {
        double cfl = 0, diffusion = 0, eddy_viscosity = 0;
      };

      template <int dim>
      class MatrixFreeTerms
      {
      public:
        /// The MatrixFree data of the velocity (index 0) and the pressure with @p constraints_p
        /// (1) and @p constraints_phi (2), Gauss quadrature with degree + 1 points per direction.
        MatrixFreeTerms(const dealii::Mapping<dim>              &mapping,
                        const dealii::DoFHandler<dim>           &dof_u,
                        const dealii::DoFHandler<dim>           &dof_p,
                        const dealii::AffineConstraints<double> &constraints_u,
                        const dealii::AffineConstraints<double> &constraints_p,
                        const dealii::AffineConstraints<double> &constraints_phi,
                        unsigned int                             velocity_degree);
        ~MatrixFreeTerms();

        /// Whether the constraints still have the lines this object was built with (only the
        /// inhomogeneities of the Dirichlet values may change between steps).
        bool
        matches(const dealii::AffineConstraints<double> &constraints_u,
                const dealii::AffineConstraints<double> &constraints_p,
                const dealii::AffineConstraints<double> &constraints_phi) const;

        /// Adds the volume terms of the explicit momentum right-hand side to the locally owned
        /// entries of @p rhs (no communication needed afterwards). Inputs may be ghosted.
        ExplicitMomentumBounds
        add_explicit_momentum_rhs(const dealii::TrilinosWrappers::MPI::Vector &u_n,
                                  const dealii::TrilinosWrappers::MPI::Vector &u_nm1,
                                  const dealii::TrilinosWrappers::MPI::Vector &p_n,
                                  const dealii::TrilinosWrappers::MPI::Vector &phi_n,
                                  const dealii::TrilinosWrappers::MPI::Vector &phi_nm1,
                                  const ExplicitMomentumCoefficients<dim>     &coefficients,
                                  dealii::TrilinosWrappers::MPI::Vector       &rhs);

        /// Adds (div u, q) to @p rhs_div (constraints_p) and -c (div u, q) to @p rhs_phi
        /// (constraints_phi), locally owned entries.
        void
        add_divergence_rhs(const dealii::TrilinosWrappers::MPI::Vector &u,
                           double                                       c,
                           dealii::TrilinosWrappers::MPI::Vector       &rhs_phi,
                           dealii::TrilinosWrappers::MPI::Vector       &rhs_div);

      private:
        // the MatrixFree data, per-cell geometry and distributed vectors (matrix_free_terms.cc:
        // the deal.II matrix-free headers stay out of the rest of the fluid module)
        struct Data;
        unsigned int          degree;
        std::size_t           n_lines_u, n_lines_p, n_lines_phi;
        std::unique_ptr<Data> d;
      };
    } // namespace internal
  }   // namespace fluid
} // namespace valvefsi

#endif
