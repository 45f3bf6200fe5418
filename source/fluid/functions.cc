// Scene-defined functions of the fluid: muParser expressions, CSV waveforms, the Womersley
// solution.
#include <valvefsi/core/csv.h>
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/expression.h>
#include <valvefsi/core/parameters.h>

#include <valvefsi/fluid/functions.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <sstream>

namespace valvefsi
{
  namespace fluid
  {
    // ------------------------------------------------------------------ parsed functions
    namespace
    {

      std::map<std::string, double>
      parse_constants(const Expression &e)
      {
        std::map<std::string, double> c;
        c["pi"] = M_PI;
        for (const auto &item : split(e.constants, ','))
          {
            const auto eq = item.find('=');
            if (eq == std::string::npos)
              throw InputError("constants of '" + e.key + "': entry '" + item +
                               "' must read 'name = value'");
            const auto name = split(item.substr(0, eq), ' ');
            if (name.size() != 1)
              throw InputError("constants of '" + e.key + "': bad name in '" + item + "'");
            c[name[0]] = parse_double(item.substr(eq + 1), e.key + " (constant " + name[0] + ")");
          }
        return c;
      }

      template <int dim>
      class ScaledByWaveform : public dealii::Function<dim>
      {
      public:
        ScaledByWaveform(std::unique_ptr<dealii::Function<dim>> f, Waveform w)
          : dealii::Function<dim>(f->n_components)
          , f(std::move(f))
          , w(std::move(w))
        {}
        double
        value(const dealii::Point<dim> &p, const unsigned int c) const override
        {
          f->set_time(this->get_time());
          return w.value(this->get_time()) * f->value(p, c);
        }
        void
        vector_value(const dealii::Point<dim> &p, dealii::Vector<double> &v) const override
        {
          f->set_time(this->get_time());
          f->vector_value(p, v);
          v *= w.value(this->get_time());
        }

      private:
        std::unique_ptr<dealii::Function<dim>> f;
        Waveform                               w;
      };
    } // namespace

    template <int dim>
    std::unique_ptr<dealii::Function<dim>>
    make_function(const Expression &e, const unsigned int n_components)
    {
      if (e.empty())
        return std::make_unique<dealii::Functions::ZeroFunction<dim>>(n_components);
      return parse_function<dim>(e.expression,
                                 n_components,
                                 dim == 2 ? "x,y,t" : "x,y,z,t",
                                 true,
                                 e.key,
                                 parse_constants(e));
    }

    namespace
    {
      /// Bessel J0 of a complex argument by its power series (|z| < 30 keeps the cancellation
      /// below 1e-4 relative; the Womersley numbers of blood vessels are below 25).
      std::complex<double>
      bessel_j0(const std::complex<double> z)
      {
        const std::complex<double> q = -0.25 * z * z;
        std::complex<double>       term(1, 0), sum(1, 0);
        for (int k = 1; k < 200; ++k)
          {
            term *= q / double(k * k);
            sum += term;
            if (std::abs(term) < 1e-17 * std::abs(sum))
              break;
          }
        return sum;
      }

      template <int dim>
      class Womersley : public dealii::Function<dim>
      {
      public:
        Womersley(double R, double A, double omega, double nu, bool axisymmetric)
          : dealii::Function<dim>(dim)
          , R(R)
          , A(A)
          , omega(omega)
          , pipe(dim == 3 || axisymmetric)
        {
          const double               alpha = R * std::sqrt(omega / nu);
          const std::complex<double> i(0, 1);
          // pipe: lambda = i^(3/2) alpha / R, channel: kappa = sqrt(i omega / nu)
          lambda = std::exp(i * (0.75 * M_PI)) * alpha / R;
          kappa  = std::sqrt(i * omega / nu);
          wall   = pipe ? bessel_j0(lambda * R) : std::cosh(kappa * R);
        }
        double
        value(const dealii::Point<dim> &p, const unsigned int c) const override
        {
          if (c != 0)
            return 0;
          const std::complex<double> i(0, 1);
          std::complex<double>       shape;
          if (pipe)
            {
              // the radius: sqrt(y^2 + z^2) in 3D, y in the axisymmetric half plane
              const double r =
                dim == 3 ? std::sqrt(p[1] * p[1] + p[dim - 1] * p[dim - 1]) : std::abs(p[1]);
              shape = bessel_j0(lambda * r) / wall;
            }
          else
            shape = std::cosh(kappa * p[1]) / wall;
          const std::complex<double> U = A / (i * omega) * (1.0 - shape);
          return std::real(U * std::exp(i * omega * this->get_time()));
        }

      private:
        double               R, A, omega;
        bool                 pipe; // a pipe (3D or axisymmetric), else a plane channel
        std::complex<double> lambda, kappa, wall;
      };
    } // namespace

    template <int dim>
    std::unique_ptr<dealii::Function<dim>>
    make_womersley_solution(const double radius,
                            const double amplitude,
                            const double omega,
                            const double nu,
                            const bool   axisymmetric)
    {
      if (radius * std::sqrt(omega / nu) > 30)
        throw InputError("fluid/exact solution: Womersley number R sqrt(omega/nu) = " +
                         std::to_string(radius * std::sqrt(omega / nu)) +
                         " exceeds 30, where the series of J0 loses accuracy");
      return std::make_unique<Womersley<dim>>(radius, amplitude, omega, nu, axisymmetric);
    }

    template <int dim>
    std::unique_ptr<dealii::Function<dim>>
    make_boundary_function(const BoundaryFunction &b, const unsigned int n_components)
    {
      auto f = make_function<dim>(b.function, n_components);
      if (b.waveform_file.empty())
        return f;
      return std::make_unique<ScaledByWaveform<dim>>(std::move(f),
                                                     Waveform(b.waveform_file,
                                                              b.waveform_column,
                                                              b.waveform_periodic));
    }

    template std::unique_ptr<dealii::Function<2>>
    make_function<2>(const Expression &, unsigned int);
    template std::unique_ptr<dealii::Function<3>>
    make_function<3>(const Expression &, unsigned int);
    template std::unique_ptr<dealii::Function<2>>
    make_womersley_solution<2>(double, double, double, double, bool);
    template std::unique_ptr<dealii::Function<3>>
    make_womersley_solution<3>(double, double, double, double, bool);
    template std::unique_ptr<dealii::Function<2>>
    make_boundary_function<2>(const BoundaryFunction &, unsigned int);
    template std::unique_ptr<dealii::Function<3>>
    make_boundary_function<3>(const BoundaryFunction &, unsigned int);
  } // namespace fluid
} // namespace valvefsi
