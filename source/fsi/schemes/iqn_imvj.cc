// Scheme "iqn-imvj": interface quasi-Newton with the multi-vector update of an explicit inverse
// Jacobian (Bogaers, Kok, Reddy & Franz 2014; Lindner, Mehl & Uekermann 2015). The scheme keeps
// J, an approximation of the derivative of the image x~ with respect to the residual
// r = x~ - x, from one step to the next. Within a step, with the differences of residuals
// V = [r_k - r_{k-1}, ...] and of images W = [x~_k - x~_{k-1}, ...] of this step only,
//   x_{k+1} = x~_k - J r_k - (W - J V) V^+ r_k,
// i.e. the ILS update of the step's own secant pairs on top of J (V^+ from the QR
// factorisation, columns newest first, filtered as in iqn-ils); at the end of a step
// J <- J + (W - J V) V^+. With J = 0 this is iqn-ils without reuse. Unlike iqn-ils it needs
// no choice of how many past steps to reuse: J carries all of them, the newest secant pairs
// overriding older information only in the directions they span. J is dense (N x N for N
// interface unknowns: 48 MB for the 2457 displacements of the coarse bioprosthetic valve) and
// goes into checkpoints as raw doubles.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fsi/coupling_scheme.h>

#include <deal.II/base/parameter_handler.h>

#include <iomanip>
#include <istream>
#include <iterator>
#include <limits>
#include <ostream>
#include <vector>

namespace valvefsi
{
  namespace fsi
  {
    class InterfaceQuasiNewtonMVJ : public CouplingScheme
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm)
      {
        declare_relaxation(prm,
                           "initial relaxation",
                           "omega_0 in (0, 1] of the first iteration of the first step (no "
                           "Jacobian yet).");
        declare_filter(prm);
      }
      explicit InterfaceQuasiNewtonMVJ(dealii::ParameterHandler &prm)
        : omega_0(get_relaxation(prm, "iqn-imvj", "initial relaxation"))
        , filter(get_filter(prm, "iqn-imvj"))
      {}
      void
      begin_step() override
      {
        step.clear();
      }
      Eigen::VectorXd
      next(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde) override
      {
        if (J.rows() != x.size())
          J.resize(0, 0); // (the interface changed size: start afresh)
        const Eigen::VectorXd r             = step.add(x, x_tilde);
        const bool            have_jacobian = J.rows() > 0;
        if (step.pairs.empty() && !have_jacobian)
          return relaxed(x, r, omega_0);
        Eigen::VectorXd result = x_tilde;
        if (have_jacobian)
          result -= J * r;
        const auto                dr = columns();
        const FilteredQR          qr(dr, filter);
        const std::vector<double> c = qr.solve(r);
        for (std::size_t j = 0; j < c.size(); ++j)
          {
            const Pair     &p      = *std::next(step.pairs.rbegin(), qr.kept()[j]);
            Eigen::VectorXd column = p.dx;
            if (have_jacobian)
              column -= J * p.dr;
            result -= c[j] * column;
          }
        if (stagnates(result, x, r))
          {
            step.clear();
            J.resize(0, 0);
            return relaxed(x, r, omega_0);
          }
        omega = 1;
        return result;
      }
      void
      end_step(const Eigen::VectorXd &x, const Eigen::VectorXd &x_tilde) override
      {
        step.add_last(x, x_tilde);
        const auto       dr = columns();
        const FilteredQR qr(dr, filter);
        if (!qr.kept().empty())
          {
            const Eigen::Index n = x.size();
            if (J.rows() != n)
              J = Eigen::MatrixXd::Zero(n, n);
            // J <- J + (W - J V) V^+
            const std::size_t m = qr.kept().size();
            Eigen::MatrixXd   A(n, m);
            for (std::size_t j = 0; j < m; ++j)
              {
                const Pair &p = *std::next(step.pairs.rbegin(), qr.kept()[j]);
                A.col(j)      = p.dx - J * p.dr;
              }
            J.noalias() += A * qr.pseudo_inverse();
          }
        step.pairs.clear();
      }
      void
      discard_step() override
      {
        step.pairs.clear();
        J.resize(0, 0);
      }
      void
      save(std::ostream &out) const override
      {
        out << std::setprecision(std::numeric_limits<double>::max_digits10) << omega << " "
            << J.rows() << "\n";
        out.write(reinterpret_cast<const char *>(J.data()),
                  static_cast<std::streamsize>(J.size() * sizeof(double)));
        out << "\n";
      }
      void
      load(std::istream &in) override
      {
        Eigen::Index n = 0;
        if (!(in >> omega >> n) || n < 0)
          throw InputError("iqn-imvj state in the checkpoint cannot be read");
        in.get(); // the end of the header line
        J.resize(n, n);
        in.read(reinterpret_cast<char *>(J.data()),
                static_cast<std::streamsize>(J.size() * sizeof(double)));
        if (!in)
          throw InputError("iqn-imvj state in the checkpoint cannot be read");
      }

    private:
      using Pair = SecantPair;
      /// The residual differences of this step, newest first.
      std::vector<const Eigen::VectorXd *>
      columns() const
      {
        std::vector<const Eigen::VectorXd *> dr;
        for (auto it = step.pairs.rbegin(); it != step.pairs.rend(); ++it)
          dr.push_back(&it->dr);
        return dr;
      }

      const double    omega_0;
      const double    filter;
      StepSecants     step;
      Eigen::MatrixXd J; // d x~ / d r, empty before the first step has ended
    };

    VALVEFSI_REGISTER(CouplingScheme,
                      InterfaceQuasiNewtonMVJ,
                      "iqn-imvj",
                      "interface quasi-Newton with the multi-vector update of an inverse "
                      "Jacobian kept across steps (Lindner et al. 2015).")
  } // namespace fsi
} // namespace valvefsi
