// Scheme "iqn-ils": interface quasi-Newton with an approximation of the inverse Jacobian from a
// least-squares model (Degroote, Bathe & Vierendeels 2009). With the differences of residuals
// V = [r_k - r_{k-1}, ...] and of images W = [x~_k - x~_{k-1}, ...] of this step and of the last
// q accepted steps, the next iterate is x_{k+1} = x~_k + W c with c minimising |V c + r_k|; the
// columns are orthogonalised newest first (modified Gram-Schmidt) and a column whose remaining
// part is below 'filter' times its norm is dropped (QR filtering, Haelterman et al. 2016). With
// no columns yet, x_{k+1} = x_k + omega_0 r_k.
//
// The part (I - V V^+) r_k of the residual that the model does not span gets the plain
// fixed-point update in the standard method (the x~_k in the formula above). Where that
// iteration is unstable (added mass: Aitken's factors of 0.1-0.3), the 'complement relaxation'
// omega_c < 1 takes instead
//   x_{k+1} = x_k - (W - V) c + omega_c (r_k - V c),   c = V^+ r_k,
// the quasi-Newton step with the initial inverse Jacobian -omega_c I of the residual; with
// omega_c = 1 this is x~_k - W c again.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fsi/coupling_scheme.h>

#include <deal.II/base/parameter_handler.h>

#include <deque>
#include <iomanip>
#include <istream>
#include <limits>
#include <ostream>
#include <vector>

namespace valvefsi
{
  namespace fsi
  {
    class InterfaceQuasiNewton : public CouplingScheme
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        declare_relaxation(prm,
                           "initial relaxation",
                           "omega_0 in (0, 1] of an iteration without secant information.");
        prm.declare_entry("reused steps",
                          "8",
                          dealii::Patterns::Integer(0, 100),
                          "q: the secant pairs of this many past steps enter the model.");
        declare_relaxation(prm,
                           "complement relaxation",
                           "omega_c in (0, 1]: relaxation of the part of the residual outside "
                           "the span of the secant model (1: the standard method).",
                           "1");
        declare_filter(prm);
      }
      explicit InterfaceQuasiNewton(dealii::ParameterHandler &prm)
        : omega_0(get_relaxation(prm, "iqn-ils", "initial relaxation"))
        , omega_c(get_relaxation(prm, "iqn-ils", "complement relaxation"))
        , reused(prm.get_integer("reused steps"))
        , filter(get_filter(prm, "iqn-ils"))
      {}
      void
      begin_step() override
      {
        step.clear();
      }
      Eigen::VectorXd
      next(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde) override
      {
        const Eigen::VectorXd r = step.add(x, x_tilde);
        // columns newest first: this step's, then the past steps' newest first
        std::vector<const Pair *> columns;
        for (auto it = step.pairs.rbegin(); it != step.pairs.rend(); ++it)
          columns.push_back(&*it);
        for (auto old = past.rbegin(); old != past.rend(); ++old)
          for (auto it = old->rbegin(); it != old->rend(); ++it)
            if (it->dr.size() == r.size())
              columns.push_back(&*it);
        std::vector<const Eigen::VectorXd *> dr;
        for (const Pair *p : columns)
          dr.push_back(&p->dr);
        const FilteredQR qr(dr, filter);
        if (qr.kept().empty())
          return relaxed(x, r, omega_0);
        // x_{k+1} = x~_k + W c with c = -V^+ r minimising |V c + r|
        const std::vector<double> c      = qr.solve(r);
        Eigen::VectorXd           result = x_tilde;
        for (std::size_t j = 0; j < c.size(); ++j)
          result -= c[j] * columns[qr.kept()[j]]->dx;
        if (omega_c < 1)
          {
            // x~ - W c - (1 - omega_c)(r - V c) = x + (V - W) c + omega_c (r - V c)
            Eigen::VectorXd complement = r;
            for (std::size_t j = 0; j < c.size(); ++j)
              complement -= c[j] * columns[qr.kept()[j]]->dr;
            result -= (1 - omega_c) * complement;
          }
        if (stagnates(result, x, r))
          {
            step.clear();
            past.clear();
            return relaxed(x, r, omega_0);
          }
        omega = 1;
        return result;
      }
      void
      end_step(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde) override
      {
        // the pair of the converged iteration, which next() did not see
        step.add_last(x, x_tilde);
        if (reused == 0)
          past.clear(); // (pairs read from a checkpoint of a run that reused them)
        if (reused == 0 || step.pairs.empty())
          return; // a step converged in its first iteration adds no information
        past.push_back(std::move(step.pairs));
        step.pairs.clear();
        while (past.size() > reused)
          past.pop_front();
      }
      void
      discard_step() override
      {
        step.pairs.clear();
        past.clear();
      }
      void
      save(std::ostream &out) const override
      {
        out << std::setprecision(std::numeric_limits<double>::max_digits10) << omega << " "
            << past.size() << "\n";
        for (const auto &step : past)
          {
            out << step.size() << "\n";
            for (const auto &p : step)
              {
                out << p.dr.size();
                for (Eigen::Index i = 0; i < p.dr.size(); ++i)
                  out << " " << p.dr[i] << " " << p.dx[i];
                out << "\n";
              }
          }
      }
      void
      load(std::istream &in) override
      {
        std::size_t n_steps = 0;
        if (!(in >> omega >> n_steps))
          throw InputError("iqn-ils state in the checkpoint cannot be read");
        past.assign(n_steps, {});
        for (auto &step : past)
          {
            std::size_t n = 0;
            in >> n;
            step.resize(n);
            for (auto &p : step)
              {
                Eigen::Index size = 0;
                in >> size;
                p.dr.resize(size);
                p.dx.resize(size);
                for (Eigen::Index i = 0; i < size; ++i)
                  in >> p.dr[i] >> p.dx[i];
              }
          }
        if (!in)
          throw InputError("iqn-ils state in the checkpoint cannot be read");
      }

    private:
      using Pair = SecantPair;
      const double                  omega_0;
      const double                  omega_c;
      const unsigned int            reused;
      const double                  filter;
      StepSecants                   step;
      std::deque<std::vector<Pair>> past;
    };

    VALVEFSI_REGISTER(CouplingScheme,
                      InterfaceQuasiNewton,
                      "iqn-ils",
                      "interface quasi-Newton with inverse least squares (Degroote et al. "
                      "2009), reusing the secant pairs of past steps.")
  } // namespace fsi
} // namespace valvefsi
