// Problem "fluid": incompressible flow on a body-fitted deal.II mesh, optionally with immersed
// surfaces of prescribed motion. The time loop is the fluid driver (problems/fluid_driver.h).
#include <valvefsi/core/problem.h>

#include <valvefsi/fluid/fluid_parameters.h>
#include <valvefsi/immersed/immersed_parameters.h>
#include <valvefsi/problems/fluid_driver.h>

namespace valvefsi
{
  namespace problems
  {
    /**
     * Incompressible Navier-Stokes: Taylor-Hood elements on a distributed mesh, rotational
     * incremental pressure correction with BDF2, Trilinos solvers, and immersed surfaces if
     * the scene has a subsection 'immersed/surface i' of a type other than none. Writes
     * fluid.pvd (+ .pvtu/.vtu), monitor.csv (time first) and summary.txt.
     */
    class FluidProblem : public Problem
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &)
      {}

      explicit FluidProblem(dealii::ParameterHandler &prm)
      {
        const unsigned int dim = prm.get_integer("dimension");
        auto               p   = fluid::parse_fluid_parameters(prm, dim);
        // the immersed layer only when the scene has surfaces
        const auto ip     = immersed::parse_immersed_parameters(prm, dim);
        auto       scheme = make_forcing_scheme(prm, ip);
        if (dim == 2)
          driver = make_fluid_driver<2>("fluid", std::move(p), ip, std::move(scheme));
        else
          driver = make_fluid_driver<3>("fluid", std::move(p), ip, std::move(scheme));
      }

      void
      run(const RunContext &context) override
      {
        driver->run(context);
      }

    private:
      std::unique_ptr<FluidDriverBase> driver;
    };

    VALVEFSI_REGISTER_PROBLEM(FluidProblem,
                              "fluid",
                              "Incompressible Navier-Stokes (subsection fluid), on a body-fitted "
                              "mesh or with immersed surfaces (subsection immersed).")
  } // namespace problems
} // namespace valvefsi
