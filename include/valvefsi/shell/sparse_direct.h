// Sparse direct solves of shell tangents: CHOLMOD Cholesky when symmetric positive definite,
// MUMPS LDL^T when symmetric indefinite, UMFPACK's LU otherwise.
#ifndef valvefsi_shell_sparse_direct_h
#define valvefsi_shell_sparse_direct_h

#include <Eigen/Sparse>

#include <memory>
#include <string>

namespace valvefsi
{
  namespace shell
  {
    /**
     * Factorises a sparse matrix and solves with it. Symmetric matrices go to CHOLMOD's
     * supernodal Cholesky (SuiteSparse) first; if that fails (not positive definite, e.g. past
     * a limit point or at a Newton iterate far from equilibrium), to MUMPS' LDL^T with 1x1 and
     * 2x2 pivots on MPI_COMM_SELF (when MPI is initialised). Matrices that are not symmetric
     * (follower pressure), and those the others fail on, go to UMFPACK's multifrontal LU. The
     * sparsity pattern is analysed once unless reanalyse() is called (contact terms change it).
     * Measured on the pinched hemisphere (3669 unknowns, 273 of 409 tangents indefinite):
     * factorisations 21.9 s with UMFPACK for the indefinite ones, 10.0 s with MUMPS.
     */
    class SparseDirectSolver
    {
    public:
      SparseDirectSolver();
      ~SparseDirectSolver();

      /// Throws SolverError with @p context when the matrix is singular.
      void
      factorize(const Eigen::SparseMatrix<double> &K, bool symmetric, const std::string &context);

      Eigen::VectorXd
      solve(const Eigen::VectorXd &b) const;

      /// Symmetric matrices whose Cholesky factorisation failed (then factorised by LU).
      unsigned long
      n_cholesky_refused() const;

      /// Forget the analysed pattern: the next factorisation analyses again.
      void
      reanalyse();

    private:
      struct Data;
      std::unique_ptr<Data> data;
    };
  } // namespace shell
} // namespace valvefsi

#endif
