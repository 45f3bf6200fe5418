// Second-order forward-mode automatic differentiation with a fixed number of variables.
#ifndef valvefsi_shell_hyper_dual_h
#define valvefsi_shell_hyper_dual_h

#include <Eigen/Dense>

#include <cmath>

namespace valvefsi
{
  namespace shell
  {
    /**
     * A number that carries its value, gradient and Hessian with respect to N independent
     * variables. The shell energies depend on few variables at a quadrature point (15 surface
     * derivatives of the position, or 6 strain components), so a dense N x N Hessian is cheap and
     * gives the exact (consistent) tangent of any energy written with these numbers.
     */
    template <int N>
    struct HyperDual
    {
      using Vector = Eigen::Matrix<double, N, 1>;
      using Matrix = Eigen::Matrix<double, N, N>;

      double v = 0;
      Vector g = Vector::Zero();
      Matrix h = Matrix::Zero();

      HyperDual() = default;
      HyperDual(const double value)
        : v(value)
      {}

      /// The i-th independent variable with value @p value.
      static HyperDual
      variable(const unsigned int i, const double value)
      {
        HyperDual x(value);
        x.g[i] = 1.;
        return x;
      }

      HyperDual &
      operator+=(const HyperDual &b)
      {
        v += b.v;
        g += b.g;
        h += b.h;
        return *this;
      }
      HyperDual &
      operator-=(const HyperDual &b)
      {
        v -= b.v;
        g -= b.g;
        h -= b.h;
        return *this;
      }
      HyperDual &
      operator*=(const double s)
      {
        v *= s;
        g *= s;
        h *= s;
        return *this;
      }
    };

    /// f(a) given f, f', f'' at a.v
    template <int N>
    inline HyperDual<N>
    chain(const HyperDual<N> &a, const double f, const double df, const double d2f)
    {
      HyperDual<N> r(f);
      r.g = df * a.g;
      r.h = df * a.h + d2f * (a.g * a.g.transpose());
      return r;
    }

    template <int N>
    inline HyperDual<N>
    operator+(HyperDual<N> a, const HyperDual<N> &b)
    {
      return a += b;
    }
    template <int N>
    inline HyperDual<N>
    operator-(HyperDual<N> a, const HyperDual<N> &b)
    {
      return a -= b;
    }
    template <int N>
    inline HyperDual<N>
    operator-(HyperDual<N> a)
    {
      return a *= -1.;
    }
    template <int N>
    inline HyperDual<N>
    operator+(HyperDual<N> a, const double b)
    {
      a.v += b;
      return a;
    }
    template <int N>
    inline HyperDual<N>
    operator+(const double b, HyperDual<N> a)
    {
      a.v += b;
      return a;
    }
    template <int N>
    inline HyperDual<N>
    operator-(HyperDual<N> a, const double b)
    {
      a.v -= b;
      return a;
    }
    template <int N>
    inline HyperDual<N>
    operator-(const double b, const HyperDual<N> &a)
    {
      return (-a) + b;
    }
    template <int N>
    inline HyperDual<N>
    operator*(HyperDual<N> a, const double s)
    {
      return a *= s;
    }
    template <int N>
    inline HyperDual<N>
    operator*(const double s, HyperDual<N> a)
    {
      return a *= s;
    }
    template <int N>
    inline HyperDual<N>
    operator*(const HyperDual<N> &a, const HyperDual<N> &b)
    {
      HyperDual<N> r(a.v * b.v);
      r.g = a.v * b.g + b.v * a.g;
      r.h = a.v * b.h + b.v * a.h + a.g * b.g.transpose() + b.g * a.g.transpose();
      return r;
    }
    template <int N>
    inline HyperDual<N>
    operator/(const HyperDual<N> &a, const double s)
    {
      return a * (1. / s);
    }
    template <int N>
    inline HyperDual<N>
    inverse(const HyperDual<N> &a)
    {
      const double i = 1. / a.v;
      return chain(a, i, -i * i, 2. * i * i * i);
    }
    template <int N>
    inline HyperDual<N>
    operator/(const HyperDual<N> &a, const HyperDual<N> &b)
    {
      return a * inverse(b);
    }
    template <int N>
    inline HyperDual<N>
    operator/(const double s, const HyperDual<N> &b)
    {
      return s * inverse(b);
    }
    template <int N>
    inline HyperDual<N>
    sqrt(const HyperDual<N> &a)
    {
      const double s = std::sqrt(a.v);
      return chain(a, s, 0.5 / s, -0.25 / (s * a.v));
    }
    template <int N>
    inline HyperDual<N>
    exp(const HyperDual<N> &a)
    {
      const double e = std::exp(a.v);
      return chain(a, e, e, e);
    }
    template <int N>
    inline HyperDual<N>
    log(const HyperDual<N> &a)
    {
      return chain(a, std::log(a.v), 1. / a.v, -1. / (a.v * a.v));
    }
    template <int N>
    inline HyperDual<N>
    abs(const HyperDual<N> &a)
    {
      return a.v < 0 ? -a : a;
    }
    /// atan2 with exact second derivatives (used for rotation angles of edge normals).
    template <int N>
    inline HyperDual<N>
    atan2(const HyperDual<N> &y, const HyperDual<N> &x)
    {
      const double r2 = x.v * x.v + y.v * y.v, r4 = r2 * r2;
      const double fx = -y.v / r2, fy = x.v / r2;
      const double fxx = 2 * x.v * y.v / r4, fyy = -fxx, fxy = (y.v * y.v - x.v * x.v) / r4;
      HyperDual<N> r(std::atan2(y.v, x.v));
      r.g = fx * x.g + fy * y.g;
      r.h = fx * x.h + fy * y.h + fxx * (x.g * x.g.transpose()) + fyy * (y.g * y.g.transpose()) +
            fxy * (x.g * y.g.transpose() + y.g * x.g.transpose());
      return r;
    }

    inline double
    value(const double a)
    {
      return a;
    }
    template <int N>
    inline double
    value(const HyperDual<N> &a)
    {
      return a.v;
    }

    /// A small 3-vector of any number type, enough for the shell kinematics.
    template <typename Number>
    struct Vec3
    {
      Number x[3];
      Number &
      operator[](const int i)
      {
        return x[i];
      }
      const Number &
      operator[](const int i) const
      {
        return x[i];
      }
    };
    template <typename Number>
    inline Number
    dot(const Vec3<Number> &a, const Vec3<Number> &b)
    {
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    }
    template <typename Number>
    inline Number
    dot(const Vec3<Number> &a, const Eigen::Vector3d &b)
    {
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    }
    template <typename Number>
    inline Vec3<Number>
    cross(const Vec3<Number> &a, const Vec3<Number> &b)
    {
      return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
    }
  } // namespace shell
} // namespace valvefsi

#endif
