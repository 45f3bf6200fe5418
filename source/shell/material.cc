#include <valvefsi/shell/material.h>

#include <Eigen/Eigenvalues>

namespace valvefsi
{
  namespace shell
  {
    void
    Material::evaluate(const std::array<double, 6> &strain,
                       const double                 thickness,
                       Values                      &out) const
    {
      std::array<Number, 6> m;
      for (int i = 0; i < 6; ++i)
        m[i] = Number::variable(i, strain[i]);
      const Number W = energy(m, thickness);
      out.value      = W.v;
      out.gradient   = W.g;
      out.hessian    = W.h;
    }

    void
    thickness_rule(const unsigned int n, std::vector<double> &points, std::vector<double> &weights)
    {
      // Golub-Welsch: nodes are eigenvalues of the Jacobi matrix of the Legendre recurrence
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
      for (unsigned int k = 1; k < n; ++k)
        J(k, k - 1) = J(k - 1, k) = k / std::sqrt(4. * k * k - 1.);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(J);
      points.resize(n);
      weights.resize(n);
      for (unsigned int k = 0; k < n; ++k)
        {
          points[k]      = 0.5 * eig.eigenvalues()[k];
          const double v = eig.eigenvectors()(0, k);
          weights[k]     = v * v; // weights on [-1,1] are 2 v^2; on [-1/2,1/2] half of that
        }
    }
  } // namespace shell
} // namespace valvefsi
