// Postprocessor "point values": the pressure difference between the two pressure points (dp)
// and the velocity at the velocity points, through the solver's cached point search.
#include <valvefsi/fluid/postprocessor.h>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class PointValuesPostprocessor : public Postprocessor<dim>
    {
    public:
      explicit PointValuesPostprocessor(const FluidParameters &p)
      {
        for (const auto &x : p.monitors.pressure_points)
          pressure_points.emplace_back(to_point<dim>(x));
        for (const auto &x : p.monitors.velocity_points)
          velocity_points.emplace_back(to_point<dim>(x));
      }
      static bool
      implied(const FluidParameters &p)
      {
        return !p.monitors.pressure_points.empty() || !p.monitors.velocity_points.empty();
      }
      std::vector<std::string>
      columns() const override
      {
        const char              *axis[] = {"x", "y", "z"};
        std::vector<std::string> c;
        if (!pressure_points.empty())
          c.push_back("dp");
        for (unsigned int i = 0; i < velocity_points.size(); ++i)
          for (unsigned int d = 0; d < dim; ++d)
            c.push_back("u" + std::string(axis[d]) + "_" + std::to_string(i + 1));
        return c;
      }
      void
      execute(const NavierStokes<dim> &s,
              const FlowQuantities<dim> &,
              std::vector<double> &row) override
      {
        if (!pressure_points.empty())
          {
            const auto v = s.point_values(pressure_points);
            row.push_back(v[0][dim] - v[1][dim]);
          }
        if (!velocity_points.empty())
          for (const auto &v : s.point_values(velocity_points))
            for (unsigned int d = 0; d < dim; ++d)
              row.push_back(v[d]);
      }

    private:
      std::vector<dealii::Point<dim>> pressure_points, velocity_points;
    };

    VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(PointValuesPostprocessor,
                                          "point values",
                                          20,
                                          "'fluid/monitors/pressure points' or 'velocity points'",
                                          "column dp = p(a) - p(b) of the two pressure points "
                                          "(physical units) and columns ux_i, uy_i (, uz_i) of "
                                          "the velocity points (NaN outside the mesh).")
  } // namespace fluid
} // namespace valvefsi
