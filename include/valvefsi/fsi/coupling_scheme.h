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
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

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
      /// The relaxation step x + w r, with w recorded as the last relaxation factor.
      Eigen::VectorXd
      relaxed(const Eigen::VectorXd &x, const Eigen::VectorXd &r, const double w)
      {
        omega = w;
        return x + w * r;
      }
      /// A quasi-Newton update that proposes (almost) the input @p x again while the residual
      /// @p r is not small: the next secant pair would be zero and filtered out, so the same
      /// input would come back forever (seen when a rigid body sits on its stop and the reused
      /// secant information describes its free motion). The scheme then drops its history and
      /// relaxes.
      static bool
      stagnates(const Eigen::VectorXd &proposal, const Eigen::VectorXd &x, const Eigen::VectorXd &r)
      {
        return (proposal - x).norm() <= 1e-8 * r.norm();
      }

      double omega = 1;
    };

    /// Parameter 'name' (a relaxation factor in (0, 1]) of the schemes' subsections: declared
    /// with default 0.5, read with a range check naming fsi/<scheme>/<name>.
    void
    declare_relaxation(dealii::ParameterHandler &prm,
                       const std::string        &name,
                       const std::string        &documentation,
                       const std::string        &default_value = "0.5");
    double
    get_relaxation(const dealii::ParameterHandler &prm,
                   const std::string              &scheme,
                   const std::string              &name);
    /// Parameter 'filter' of the quasi-Newton schemes (QR filtering of the secant columns).
    void
    declare_filter(dealii::ParameterHandler &prm);
    double
    get_filter(const dealii::ParameterHandler &prm, const std::string &scheme);

    /// A secant pair of a quasi-Newton scheme: differences of residuals and of images.
    struct SecantPair
    {
      Eigen::VectorXd dr, dx;
    };

    /// The secant pairs of the current step of a quasi-Newton scheme, from the iterates in the
    /// order they come.
    class StepSecants
    {
    public:
      void
      clear()
      {
        pairs.clear();
        r_old.resize(0);
        xt_old.resize(0);
      }
      /// The residual x~ - x of an iterate; records the pair it forms with the previous one.
      Eigen::VectorXd
      add(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde)
      {
        Eigen::VectorXd r = x_tilde - x;
        if (r_old.size() == r.size())
          pairs.push_back({r - r_old, x_tilde - xt_old});
        r_old  = r;
        xt_old = x_tilde;
        return r;
      }
      /// The pair of the converged iterate (which the scheme's next() did not see).
      void
      add_last(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde)
      {
        if (r_old.size() == x.size())
          pairs.push_back({(x_tilde - x) - r_old, x_tilde - xt_old});
      }
      std::vector<SecantPair> pairs;

    private:
      Eigen::VectorXd r_old, xt_old;
    };

    /// QR factorisation of secant columns by modified Gram-Schmidt, in the order given (the
    /// newest first), with the filter of Haelterman et al. (2016): a column whose part
    /// orthogonal to the kept ones is below @p filter times its norm is dropped.
    class FilteredQR
    {
    public:
      FilteredQR(const std::vector<const Eigen::VectorXd *> &columns, double filter);
      /// Indices (into the columns given) of the kept columns V.
      const std::vector<std::size_t> &
      kept() const
      {
        return kept_columns;
      }
      /// The least-squares coefficients c = V^+ r.
      std::vector<double>
      solve(const Eigen::VectorXd &r) const;
      /// V^+ = R^{-1} Q^T as a dense matrix (kept columns x rows).
      Eigen::MatrixXd
      pseudo_inverse() const;

    private:
      std::vector<Eigen::VectorXd>     Q;
      std::vector<std::vector<double>> R; // R[j][i], i <= j
      std::vector<std::size_t>         kept_columns;
    };
  } // namespace fsi
} // namespace valvefsi

#endif
