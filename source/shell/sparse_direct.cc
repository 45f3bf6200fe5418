#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/sparse_direct.h>

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>

namespace valvefsi
{
  namespace shell
  {
    struct SparseDirectSolver::Data
    {
      Eigen::UmfPackLU<Eigen::SparseMatrix<double>>                          lu;
      Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
      bool lu_analyzed = false, llt_analyzed = false, use_llt = false;
    };

    SparseDirectSolver::SparseDirectSolver()
      : data(std::make_unique<Data>())
    {}

    SparseDirectSolver::~SparseDirectSolver() = default;

    void
    SparseDirectSolver::reanalyse()
    {
      data->lu_analyzed = data->llt_analyzed = false;
    }

    void
    SparseDirectSolver::factorize(const Eigen::SparseMatrix<double> &K,
                                  const bool                         symmetric,
                                  const std::string                 &context)
    {
      data->use_llt = symmetric;
      if (symmetric)
        {
          if (!data->llt_analyzed)
            {
              data->llt.cholmod().print = 0; // an indefinite matrix is expected, not an error
              data->llt.analyzePattern(K);
              data->llt_analyzed = true;
            }
          data->llt.factorize(K);
          if (data->llt.info() == Eigen::Success)
            return;
          data->use_llt = false; // not positive definite: use LU
        }
      if (!data->lu_analyzed)
        {
          data->lu.analyzePattern(K);
          data->lu_analyzed = true;
        }
      data->lu.factorize(K);
      if (data->lu.info() != Eigen::Success)
        throw SolverError(context);
    }

    Eigen::VectorXd
    SparseDirectSolver::solve(const Eigen::VectorXd &b) const
    {
      // a non-finite result (rare breakdown) is caught by the callers, which cut the step
      if (data->use_llt)
        return data->llt.solve(b);
      return data->lu.solve(b);
    }
  } // namespace shell
} // namespace valvefsi
