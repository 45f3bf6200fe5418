// Postprocessor "flow statistics": kinetic energy, enstrophy, the L2 norm of div u and the
// largest cell CFL number, from the solver's FlowQuantities.
#include <valvefsi/fluid/postprocessor.h>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class FlowStatisticsPostprocessor : public FlowQuantitiesPostprocessor<dim>
    {
    public:
      explicit FlowStatisticsPostprocessor(const FluidParameters &) {}
      static bool
      implied(const FluidParameters &)
      {
        return true;
      }
      std::vector<std::string>
      columns() const override
      {
        return {"kinetic_energy", "enstrophy", "divergence_l2", "max_cfl"};
      }
      void
      add_values(const FlowQuantities<dim> &q, std::vector<double> &row) const override
      {
        row.push_back(q.kinetic_energy);
        row.push_back(q.enstrophy);
        row.push_back(q.divergence_l2);
        row.push_back(q.max_cfl);
      }
    };

    VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(FlowStatisticsPostprocessor,
                                          "flow statistics",
                                          40,
                                          "nothing",
                                          "columns kinetic_energy (1/2 rho int |u|^2), enstrophy "
                                          "(1/2 int |curl u|^2), divergence_l2 (||div u||) and "
                                          "max_cfl (max over cells of dt |u| k / h).")
  } // namespace fluid
} // namespace valvefsi
