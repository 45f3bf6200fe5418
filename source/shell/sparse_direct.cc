#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/sparse_direct.h>

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>

#include <limits>
#include <vector>

#include <dlfcn.h>
#include <dmumps_c.h>
#include <mpi.h>
#include <omp.h>

namespace valvefsi
{
  namespace shell
  {
    namespace
    {
      /**
       * MUMPS' multifrontal LDL^T of a symmetric matrix with 1x1 and 2x2 pivots (SYM = 2),
       * on MPI_COMM_SELF: it factorises indefinite matrices at about the cost of a Cholesky
       * factorisation, where UMFPACK's LU costs several times more. The lower triangle is
       * handed over in coordinates (1-based); the analysis (ordering, symbolic factorisation)
       * is done once per pattern.
       */
      class SymmetricIndefinite
      {
      public:
        /// False when MPI is not initialised (MUMPS needs it): use another solver.
        static bool
        available()
        {
          int initialized = 0, finalized = 0;
          MPI_Initialized(&initialized);
          MPI_Finalized(&finalized);
          return initialized && !finalized;
        }

        ~SymmetricIndefinite()
        {
          if (started)
            {
              id.job = -2;
              dmumps_c(&id);
            }
        }

        void
        forget_pattern()
        {
          analysed = false;
        }

        /// False if MUMPS reports an error (singular matrix, out of memory).
        bool
        factorize(const Eigen::SparseMatrix<double> &K)
        {
          if (!started)
            {
              id.comm_fortran = static_cast<MUMPS_INT>(MPI_Comm_c2f(MPI_COMM_SELF));
              id.par          = 1;
              id.sym          = 2;
              id.job          = -1;
              dmumps_c(&id);
              started = true;
              // no output; more working space than the estimate (delayed pivots)
              id.icntl[0]  = -1;
              id.icntl[1]  = -1;
              id.icntl[2]  = -1;
              id.icntl[3]  = 0;
              id.icntl[13] = 60;
            }
          values.clear();
          if (!analysed)
            {
              rows.clear();
              cols.clear();
            }
          for (int c = 0; c < K.outerSize(); ++c)
            for (Eigen::SparseMatrix<double>::InnerIterator e(K, c); e; ++e)
              if (e.row() >= e.col())
                {
                  values.push_back(e.value());
                  if (!analysed)
                    {
                      rows.push_back(e.row() + 1);
                      cols.push_back(e.col() + 1);
                    }
                }
          if (!analysed || Eigen::Index(rows.size()) != Eigen::Index(values.size()) ||
              id.n != K.rows())
            {
              if (analysed)
                {
                  // the pattern changed without reanalyse(): analyse again
                  analysed = false;
                  return factorize(K);
                }
              id.n   = K.rows();
              id.nnz = rows.size();
              id.irn = rows.data();
              id.jcn = cols.data();
              id.a   = values.data();
              id.job = 1;
              dmumps_c(&id);
              if (id.infog[0] < 0)
                return false;
              analysed = true;
            }
          id.irn = rows.data();
          id.jcn = cols.data();
          id.a   = values.data();
          id.job = 2;
          dmumps_c(&id);
          return id.infog[0] >= 0;
        }

        Eigen::VectorXd
        solve(const Eigen::VectorXd &b)
        {
          Eigen::VectorXd x = b;
          id.rhs            = x.data();
          id.nrhs           = 1;
          id.lrhs           = x.size();
          id.job            = 3;
          dmumps_c(&id);
          if (id.infog[0] < 0)
            x.setConstant(std::numeric_limits<double>::quiet_NaN());
          return x;
        }

      private:
        DMUMPS_STRUC_C      id{};
        bool                started = false, analysed = false;
        std::vector<int>    rows, cols;
        std::vector<double> values;
      };
    } // namespace

    struct SparseDirectSolver::Data
    {
      Eigen::UmfPackLU<Eigen::SparseMatrix<double>>                          lu;
      Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
      SymmetricIndefinite                                                    ldlt;
      bool          lu_analyzed = false, llt_analyzed = false, use_llt = false, use_ldlt = false;
      unsigned long n_refused = 0; ///< symmetric matrices the Cholesky factorisation refused
    };

    namespace
    {
      /**
       * CHOLMOD's supernodal factorisation calls BLAS; the threaded OpenBLAS splits its sums by
       * the thread count, so a shell solved on 1 and on 2 threads differed in the last digits,
       * which a chaotic motion (a buckling collapse with contact) amplifies into another
       * state. The shell's matrices are small (supernodes of tens of columns), where BLAS
       * threads gain little: run BLAS on one thread when OpenBLAS is the BLAS in use, so
       * that results do not depend on the machine's core count. (The element assembly runs
       * on OpenMP threads in fixed lanes, see ShellModel.)
       */
      void
      serial_blas()
      {
        static const bool done = []() {
          using SetThreads = void (*)(int);
          if (auto f =
                reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
            f(1);
          return true;
        }();
        (void)done;
      }

      /**
       * CHOLMOD's supernodal kernels open OpenMP regions with a fixed num_threads(4) clause
       * (CHOLMOD_OMP_NUM_THREADS at its build), whatever OMP_NUM_THREADS says. On a 2-core
       * machine those threads wait on each other in futex calls: the pull-out cylinder's
       * 2181-unknown tangent took 23 ms per factorisation with them and 9 ms without
       * (OMP_THREAD_LIMIT=1). While an object of this class lives, no OpenMP region becomes
       * active; the shell's own element loop, outside it, keeps its threads.
       */
      class SerialOpenMP
      {
      public:
        SerialOpenMP()
          : levels(omp_get_max_active_levels())
        {
          omp_set_max_active_levels(0);
        }
        ~SerialOpenMP() { omp_set_max_active_levels(levels); }

      private:
        const int levels;
      };
    } // namespace

    SparseDirectSolver::SparseDirectSolver()
      : data(std::make_unique<Data>())
    {
      serial_blas();
    }

    SparseDirectSolver::~SparseDirectSolver() = default;

    void
    SparseDirectSolver::reanalyse()
    {
      data->lu_analyzed = data->llt_analyzed = false;
      data->ldlt.forget_pattern();
    }

    void
    SparseDirectSolver::factorize(const Eigen::SparseMatrix<double> &K,
                                  const bool                         symmetric,
                                  const std::string                 &context)
    {
      const SerialOpenMP serial;
      data->use_llt  = symmetric;
      data->use_ldlt = false;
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
          data->use_llt = false; // not positive definite: LDL^T with pivoting, else LU
          ++data->n_refused;
          if (SymmetricIndefinite::available() && data->ldlt.factorize(K))
            {
              data->use_ldlt = true;
              return;
            }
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

    unsigned long
    SparseDirectSolver::n_cholesky_refused() const
    {
      return data->n_refused;
    }

    Eigen::VectorXd
    SparseDirectSolver::solve(const Eigen::VectorXd &b) const
    {
      // a non-finite result (rare breakdown) is caught by the callers, which cut the step
      const SerialOpenMP serial;
      if (data->use_llt)
        return data->llt.solve(b);
      if (data->use_ldlt)
        return data->ldlt.solve(b);
      return data->lu.solve(b);
    }
  } // namespace shell
} // namespace valvefsi
