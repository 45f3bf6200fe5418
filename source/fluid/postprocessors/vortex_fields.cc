// Postprocessor "vortex fields": vorticity (scalar in 2D, vector in 3D) and the Q criterion
// Q = 1/2 (|W|^2 - |S|^2) of the velocity gradient as fields of the .pvtu output.
#include <valvefsi/fluid/postprocessor.h>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    /// Vorticity (scalar in 2D, vector in 3D) and Q = 1/2 (|W|^2 - |S|^2) from grad u.
    template <int dim>
    class VortexFields : public DataPostprocessor<dim>
    {
    public:
      // axisymmetric: the hoop strain u_r / r enters |S|^2 (the vorticity is azimuthal,
      // du_r/dz - du_z/dr, the 2D formula)
      explicit VortexFields(const bool axisymmetric)
        : axisymmetric(axisymmetric)
      {}
      void
      evaluate_vector_field(const DataPostprocessorInputs::Vector<dim> &in,
                            std::vector<Vector<double>>                &out) const override
      {
        for (unsigned int q = 0; q < in.solution_gradients.size(); ++q)
          {
            Tensor<2, dim> G;
            for (unsigned int i = 0; i < dim; ++i)
              G[i] = in.solution_gradients[q][i];
            const Tensor<2, dim> S = 0.5 * (G + transpose(G));
            const Tensor<2, dim> W = 0.5 * (G - transpose(G));
            unsigned int         k = 0;
            if (dim == 2)
              out[q](k++) = G[1][0] - G[0][1];
            else
              {
                out[q](k++) = G[2][1] - G[1][2];
                out[q](k++) = G[0][2] - G[2][0];
                out[q](k++) = G[1][0] - G[0][1];
              }
            double hoop = 0;
            if (axisymmetric && in.evaluation_points[q][1] > 0)
              hoop = in.solution_values[q][1] / in.evaluation_points[q][1];
            out[q](k) = 0.5 * (scalar_product(W, W) - scalar_product(S, S) - hoop * hoop);
          }
      }
      std::vector<std::string>
      get_names() const override
      {
        std::vector<std::string> n(dim == 2 ? 1 : 3, "vorticity");
        n.push_back("q_criterion");
        return n;
      }
      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        std::vector<DataComponentInterpretation::DataComponentInterpretation> i(
          dim == 2 ? 1 : 3,
          dim == 2 ? DataComponentInterpretation::component_is_scalar
                   : DataComponentInterpretation::component_is_part_of_vector);
        i.push_back(DataComponentInterpretation::component_is_scalar);
        return i;
      }
      UpdateFlags
      get_needed_update_flags() const override
      {
        return axisymmetric ? update_values | update_gradients | update_quadrature_points
                            : update_gradients;
      }

    private:
      bool axisymmetric;
    };

    template <int dim>
    class VortexFieldsPostprocessor : public Postprocessor<dim>
    {
    public:
      explicit VortexFieldsPostprocessor(const FluidParameters &p)
        : fields(p.axisymmetric())
      {}
      static bool
      implied(const FluidParameters &)
      {
        return true;
      }
      const DataPostprocessor<dim> *
      velocity_field() const override
      {
        return &fields;
      }

    private:
      VortexFields<dim> fields;
    };

    VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(VortexFieldsPostprocessor,
                                          "vortex fields",
                                          60,
                                          "nothing",
                                          "fields vorticity and q_criterion in the .pvtu output.")
  } // namespace fluid
} // namespace valvefsi
