// Default state of a coupling scheme for restarts (the last relaxation factor), the parameters
// the schemes share, and the filtered QR factorisation of the quasi-Newton schemes.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fsi/coupling_scheme.h>

#include <deal.II/base/parameter_handler.h>

#include <iomanip>
#include <istream>
#include <limits>
#include <ostream>

namespace valvefsi
{
  namespace fsi
  {
    void
    CouplingScheme::save(std::ostream &out) const
    {
      out << std::setprecision(std::numeric_limits<double>::max_digits10) << omega << "\n";
    }

    void
    CouplingScheme::load(std::istream &in)
    {
      if (!(in >> omega))
        throw InputError("coupling scheme state in the checkpoint cannot be read");
    }

    void
    declare_relaxation(dealii::ParameterHandler &prm,
                       const std::string        &name,
                       const std::string        &documentation,
                       const std::string        &default_value)
    {
      prm.declare_entry(name, default_value, dealii::Patterns::Double(), documentation);
    }

    double
    get_relaxation(const dealii::ParameterHandler &prm,
                   const std::string              &scheme,
                   const std::string              &name)
    {
      const double omega = prm.get_double(name);
      if (!(omega > 0 && omega <= 1))
        throw InputError("fsi/" + scheme + "/" + name + " = " + prm.get(name) +
                         " is out of range: it must lie in (0, 1]");
      return omega;
    }

    void
    declare_filter(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("filter",
                        "1e-3",
                        dealii::Patterns::Double(0, 1),
                        "A column of V is dropped if the part of it orthogonal to the newer "
                        "ones is below this fraction of its norm.");
    }

    double
    get_filter(const dealii::ParameterHandler &prm, const std::string &scheme)
    {
      const double filter = prm.get_double("filter");
      if (!(filter > 0))
        throw InputError("fsi/" + scheme +
                         "/filter must be > 0 (a column with nothing left after the "
                         "orthogonalisation cannot be kept)");
      return filter;
    }

    FilteredQR::FilteredQR(const std::vector<const Eigen::VectorXd *> &columns, const double filter)
    {
      for (std::size_t c = 0; c < columns.size(); ++c)
        {
          Eigen::VectorXd     v    = *columns[c];
          const double        norm = v.norm();
          std::vector<double> rj(Q.size() + 1, 0.0);
          for (std::size_t i = 0; i < Q.size(); ++i)
            {
              rj[i] = Q[i].dot(v);
              v -= rj[i] * Q[i];
            }
          const double rest = v.norm();
          if (!(norm > 0) || rest < filter * norm)
            continue;
          rj.back() = rest;
          Q.push_back(v / rest);
          R.push_back(std::move(rj));
          kept_columns.push_back(c);
        }
    }

    std::vector<double>
    FilteredQR::solve(const Eigen::VectorXd &r) const
    {
      // R c = Q^T r by back substitution
      const std::size_t   m = kept_columns.size();
      std::vector<double> c(m);
      for (std::size_t i = 0; i < m; ++i)
        c[i] = Q[i].dot(r);
      for (std::size_t ii = m; ii-- > 0;)
        {
          for (std::size_t j = ii + 1; j < m; ++j)
            c[ii] -= R[j][ii] * c[j];
          c[ii] /= R[ii][ii];
        }
      return c;
    }

    Eigen::MatrixXd
    FilteredQR::pseudo_inverse() const
    {
      const std::size_t m = kept_columns.size();
      if (m == 0)
        return Eigen::MatrixXd();
      Eigen::MatrixXd Qm(Q[0].size(), m), Rm = Eigen::MatrixXd::Zero(m, m);
      for (std::size_t j = 0; j < m; ++j)
        {
          Qm.col(j) = Q[j];
          for (std::size_t i = 0; i <= j; ++i)
            Rm(i, j) = R[j][i];
        }
      return Rm.triangularView<Eigen::Upper>().solve(Qm.transpose());
    }
  } // namespace fsi
} // namespace valvefsi
