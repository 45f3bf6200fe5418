// Where a shell solver spends its time: assembly of residuals and tangents, factorisations of
// the tangent, and triangular solves (wall-clock seconds and counts).
#ifndef valvefsi_shell_solver_statistics_h
#define valvefsi_shell_solver_statistics_h

#include <valvefsi/core/stopwatch.h>

#include <ostream>

namespace valvefsi
{
  namespace shell
  {
    struct SolverStatistics
    {
      double        assembly = 0., factorization = 0., solve = 0.;
      unsigned long n_assemblies = 0, n_factorizations = 0, n_solves = 0;
      /// symmetric tangents that were not positive definite (LU after a failed Cholesky)
      unsigned long n_indefinite = 0;

      /// Lines "assembly: <s> s (<n>)" etc. for summary.txt and the screen.
      void
      print(std::ostream &out) const
      {
        out << "assembly: " << assembly << " s (" << n_assemblies << ")\n"
            << "factorisation: " << factorization << " s (" << n_factorizations << ", "
            << n_indefinite << " indefinite)\n"
            << "solves: " << solve << " s (" << n_solves << ")\n";
      }
    };

    /// A Stopwatch on @p seconds that also counts one call in @p count.
    class ScopedTimer : public Stopwatch
    {
    public:
      ScopedTimer(double &seconds, unsigned long &count)
        : Stopwatch(seconds)
      {
        ++count;
      }
    };
  } // namespace shell
} // namespace valvefsi

#endif
