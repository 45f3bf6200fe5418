// Field output of the fluid: velocity, pressure (physical units), vorticity, Q criterion and the
// MPI subdomain, as .pvtu + one .vtu per rank, on curved (MappingQ) patches.
#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    namespace
    {
      /// Vorticity (scalar in 2D, vector in 3D) and Q = 1/2 (|W|^2 - |S|^2) from grad u.
      template <int dim>
      class VortexFields : public DataPostprocessor<dim>
      {
      public:
        void
        evaluate_vector_field(const DataPostprocessorInputs::Vector<dim> &in,
                              std::vector<Vector<double>> &out) const override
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
              out[q](k) = 0.5 * (scalar_product(W, W) - scalar_product(S, S));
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
            dim == 2 ? DataComponentInterpretation::component_is_scalar :
                       DataComponentInterpretation::component_is_part_of_vector);
          i.push_back(DataComponentInterpretation::component_is_scalar);
          return i;
        }
        UpdateFlags
        get_needed_update_flags() const override
        {
          return update_gradients;
        }
      };
    } // namespace

    template <int dim>
    std::string
    NavierStokes<dim>::write_output(const std::string &directory,
                                    const std::string &base,
                                    const unsigned int index) const
    {
      TimerOutput::Scope scope(timer_output, "output");
      DataOut<dim> out;
      out.attach_dof_handler(dof_u);
      const std::vector<std::string> names(dim, "velocity");
      const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector_part(
        dim, DataComponentInterpretation::component_is_part_of_vector);
      out.add_data_vector(u_n, names, DataOut<dim>::type_dof_data, vector_part);
      const VortexFields<dim> vortex;
      out.add_data_vector(u_n, vortex);
      TrilinosWrappers::MPI::Vector pressure(owned_p, relevant_p, communicator);
      {
        TrilinosWrappers::MPI::Vector p(owned_p, communicator);
        p = p_n;
        p *= parameters.density;
        pressure = p;
      }
      out.add_data_vector(dof_p, pressure, "pressure");
      Vector<float> subdomain(triangulation.n_active_cells());
      for (auto &s : subdomain)
        s = triangulation.locally_owned_subdomain();
      out.add_data_vector(subdomain, "subdomain");
      const unsigned int subdivisions =
        parameters.output.subdivisions > 0 ? parameters.output.subdivisions :
                                             parameters.velocity_degree;
      out.build_patches(mapping, subdivisions, DataOut<dim>::curved_inner_cells);
      DataOutBase::VtkFlags flags;
      flags.time          = current_time;
      flags.cycle         = step;
      flags.compression_level = DataOutBase::VtkFlags::best_speed;
      out.set_flags(flags);
      return out.write_vtu_with_pvtu_record(directory + "/", base, index, communicator, 5, 0);
    }

    template std::string
    NavierStokes<2>::write_output(const std::string &, const std::string &, unsigned int) const;
    template std::string
    NavierStokes<3>::write_output(const std::string &, const std::string &, unsigned int) const;
  } // namespace fluid
} // namespace valvefsi
