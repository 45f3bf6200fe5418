// Sparse direct solves of shell tangents: CHOLMOD Cholesky when symmetric positive definite,
// UMFPACK's LU otherwise.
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
     * a limit point) or the matrix is not symmetric (follower pressure), to UMFPACK's multifrontal
     * LU. The sparsity pattern is analysed once unless reanalyse() is called (contact terms change
     * it).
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
