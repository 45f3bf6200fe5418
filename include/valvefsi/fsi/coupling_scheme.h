// Fixed-point acceleration of a partitioned coupling, registered by name (subsection
// fsi/<name>). The coupling iterates on the interface state x of the structure (rigid bodies:
// angles and dt times angular velocities; shells: vertex displacements): one pass of the
// fluid with the surfaces at x and of the structure with the fluid's traction gives
// x~ = S(F(x)), the residual is r = x~ - x, and the scheme chooses the next x from the
// history of (x, x~) pairs. doc/theory/fsi.md derives the schemes.
#ifndef valvefsi_fsi_coupling_scheme_h
#define valvefsi_fsi_coupling_scheme_h

#include <valvefsi/core/registry.h>

#include <Eigen/Dense>

#include <iosfwd>

namespace valvefsi
{
  namespace fsi
  {
    class CouplingScheme
    {
    public:
      virtual ~CouplingScheme() = default;
      /// False for the explicit (staggered) scheme: one pass per step, no iteration.
      virtual bool
      iterates() const
      {
        return true;
      }
      /// Start of a time step (the history of the previous step's iterations is closed).
      virtual void
      begin_step()
      {}
      /// The next iterate from the current one @p x and its image @p x_tilde (iteration
      /// counter k = 0, 1, ... of the step, kept by the scheme).
      virtual Eigen::VectorXd
      next(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde) = 0;
      /// The step converged at the iterate @p x with image @p x_tilde (quasi-Newton schemes
      /// keep the step's secant information, the last pair included).
      virtual void
      end_step(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde)
      {
        (void)x;
        (void)x_tilde;
      }
      /// The step ended without converging and was accepted anyway (`stop if not converged =
      /// false`): quasi-Newton schemes drop its secant information and that of the past steps,
      /// which failed to model it (reused, it sent the next step's first update astray).
      virtual void
      discard_step()
      {}
      /// The relaxation factor of the last update (1 for quasi-Newton updates), for the monitor.
      double
      last_relaxation() const
      {
        return omega;
      }
      /// Scheme state that a restart needs (relaxation, secant history).
      virtual void
      save(std::ostream &out) const;
      virtual void
      load(std::istream &in);

    protected:
      double omega = 1;
    };
  } // namespace fsi
} // namespace valvefsi

#endif
