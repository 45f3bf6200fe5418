// Postprocessor "errors": L2 and maximum errors of the velocity and the L2 error of the pressure
// (mean removed) against the exact solution of subsection 'exact solution'.
#include <valvefsi/fluid/postprocessor.h>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class ErrorsPostprocessor : public FlowQuantitiesPostprocessor<dim>
    {
    public:
      explicit ErrorsPostprocessor(const FluidParameters &p)
        : with_velocity(!p.exact_velocity.empty() || p.exact_builtin != "none")
        , with_pressure(!p.exact_pressure.empty() || p.exact_builtin != "none")
      {}
      static bool
      implied(const FluidParameters &p)
      {
        return !p.exact_velocity.empty() || !p.exact_pressure.empty() || p.exact_builtin != "none";
      }
      std::vector<std::string>
      columns() const override
      {
        std::vector<std::string> c;
        if (with_velocity)
          c = {"velocity_error", "relative_velocity_error", "max_velocity_error"};
        if (with_pressure)
          c.push_back("pressure_error");
        return c;
      }
      void
      add_values(const FlowQuantities<dim> &q, std::vector<double> &row) const override
      {
        if (with_velocity)
          {
            row.push_back(q.velocity_error);
            row.push_back(q.exact_velocity_norm > 0 ? q.velocity_error / q.exact_velocity_norm
                                                    : q.velocity_error);
            row.push_back(q.max_velocity_error);
          }
        if (with_pressure)
          row.push_back(q.pressure_error);
      }

    private:
      const bool with_velocity, with_pressure;
    };

    VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(ErrorsPostprocessor,
                                          "errors",
                                          50,
                                          "an exact velocity or pressure ('fluid/exact solution')",
                                          "columns velocity_error (L2), relative_velocity_error, "
                                          "max_velocity_error (at quadrature points) and, with an "
                                          "exact pressure, pressure_error (L2, mean removed).")
  } // namespace fluid
} // namespace valvefsi
