#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/sparse_direct.h>

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>

#include <dlfcn.h>
#include <omp.h>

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
    }

    void
    SparseDirectSolver::factorize(const Eigen::SparseMatrix<double> &K,
                                  const bool                         symmetric,
                                  const std::string                 &context)
    {
      const SerialOpenMP serial;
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
      const SerialOpenMP serial;
      if (data->use_llt)
        return data->llt.solve(b);
      return data->lu.solve(b);
    }
  } // namespace shell
} // namespace valvefsi
