// Postprocessor "forces": drag and lift on the force boundaries (volume-integral form of the
// solver's FlowQuantities) and their coefficients c = 2 F / (rho U^2 A).
#include <valvefsi/fluid/postprocessor.h>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class ForcesPostprocessor : public FlowQuantitiesPostprocessor<dim>
    {
    public:
      explicit ForcesPostprocessor(const FluidParameters &p)
        : scale(2.0 / (p.density * p.monitors.reference_velocity * p.monitors.reference_velocity *
                       p.monitors.reference_length))
      {}
      static bool
      implied(const FluidParameters &p)
      {
        return !p.monitors.force_boundaries.empty();
      }
      std::vector<std::string>
      columns() const override
      {
        const char              *axis[] = {"x", "y", "z"};
        std::vector<std::string> c;
        for (unsigned int d = 0; d < dim; ++d)
          c.push_back(std::string("F") + axis[d]);
        c.push_back("c_D");
        c.push_back("c_L");
        return c;
      }
      void
      add_values(const FlowQuantities<dim> &q, std::vector<double> &row) const override
      {
        for (unsigned int d = 0; d < dim; ++d)
          row.push_back(q.force[d]);
        row.push_back(scale * q.force[0]);
        row.push_back(scale * q.force[1]);
      }

    private:
      const double scale;
    };

    VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(ForcesPostprocessor,
                                          "forces",
                                          10,
                                          "'fluid/monitors/force boundaries'",
                                          "columns Fx, Fy (, Fz), c_D, c_L: the force of the "
                                          "fluid on the force boundaries and its coefficients "
                                          "(reference velocity and length of subsection "
                                          "monitors).")
  } // namespace fluid
} // namespace valvefsi
