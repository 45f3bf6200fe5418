// Postprocessor "boundary fluxes": the volume flux int u.n dA through each of the flux boundaries
// (leakage through a closed immersed surface, flow rates of inlets and outlets).
#include <valvefsi/fluid/postprocessor.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    template <int dim>
    class BoundaryFluxesPostprocessor : public Postprocessor<dim>
    {
    public:
      explicit BoundaryFluxesPostprocessor(const FluidParameters &p)
        : ids(p.monitors.flux_boundaries)
      {}
      static bool
      implied(const FluidParameters &p)
      {
        return !p.monitors.flux_boundaries.empty();
      }
      std::vector<std::string>
      columns() const override
      {
        std::vector<std::string> c;
        for (const auto id : ids)
          c.push_back("flux_" + std::to_string(id));
        return c;
      }
      void
      execute(const NavierStokes<dim> &s,
              const FlowQuantities<dim> &,
              std::vector<double> &row) override
      {
        const auto                      &dof = s.velocity_dof_handler();
        const QGauss<dim - 1>            quadrature(dof.get_fe().degree + 1);
        FEFaceValues<dim>                face(s.get_mapping(),
                               dof.get_fe(),
                               quadrature,
                               update_values | update_normal_vectors | update_JxW_values |
                                 update_quadrature_points);
        const FEValuesExtractors::Vector velocity(0);
        std::vector<Tensor<1, dim>>      u(quadrature.size());
        std::vector<double>              flux(ids.size(), 0.0);
        for (const auto &cell : dof.active_cell_iterators())
          if (cell->is_locally_owned() && cell->at_boundary())
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary())
                {
                  const auto it = std::find(ids.begin(), ids.end(), cell->face(f)->boundary_id());
                  if (it == ids.end())
                    continue;
                  face.reinit(cell, f);
                  face[velocity].get_function_values(s.velocity(), u);
                  double sum = 0;
                  for (unsigned int q = 0; q < quadrature.size(); ++q)
                    sum += u[q] * face.normal_vector(q) * face.JxW(q) *
                           s.volume_weight(face.quadrature_point(q));
                  flux[it - ids.begin()] += sum;
                }
        Utilities::MPI::sum(flux, s.get_communicator(), flux);
        for (const double v : flux)
          row.push_back(v);
      }

    private:
      std::vector<unsigned int> ids;
    };

    VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(BoundaryFluxesPostprocessor,
                                          "boundary fluxes",
                                          45,
                                          "'fluid/monitors/flux boundaries'",
                                          "columns flux_<id>: the volume flux int u.n dA out of "
                                          "each flux boundary (outward normal).")
  } // namespace fluid
} // namespace valvefsi
