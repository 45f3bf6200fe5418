// Scene-defined functions of the fluid: muParser expressions, CSV waveforms, Womersley flow.
#ifndef valvefsi_fluid_functions_h
#define valvefsi_fluid_functions_h

#include <valvefsi/core/csv.h>

#include <valvefsi/fluid/fluid_parameters.h>

#include <deal.II/base/function.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace fluid
  {
    /// A muParser function of x, y, (z), t with @p n_components components; the expression is
    /// checked here (syntax, number of components, one evaluation), errors name the parameter.
    /// An empty expression gives the zero function.
    template <int dim>
    std::unique_ptr<dealii::Function<dim>>
    make_function(const Expression &e, unsigned int n_components);

    /// Womersley's pulsatile flow (see 'fluid/exact solution/built-in'): a pipe around the x
    /// axis in 3D (and in the axisymmetric half plane, r = y), a channel |y| < R in 2D; velocity
    /// components only.
    template <int dim>
    std::unique_ptr<dealii::Function<dim>>
    make_womersley_solution(double radius,
                            double amplitude,
                            double omega,
                            double nu,
                            bool   axisymmetric = false);

    /// The function of a boundary (@p n_components: dim for a velocity, 1 for a pressure) times
    /// its waveform (if any).
    template <int dim>
    std::unique_ptr<dealii::Function<dim>>
    make_boundary_function(const BoundaryFunction &b, unsigned int n_components);

  } // namespace fluid
} // namespace valvefsi

#endif
