// The vortex-identification fields of the postprocessor 'vortex fields' on velocity gradients
// whose criteria are known in closed form:
// - solid-body rotation u = Omega (-y, x): vorticity 2 Omega, Q = Omega^2, lambda2 = -Omega^2,
//   swirling strength Omega (eigenvalues +- i Omega);
// - pure strain u = (x, -y): vorticity 0, Q = -1, lambda2 = +1, swirling strength 0;
// - axisymmetric uniform expansion u_r = r, u_z = -2 z (solenoidal: du_z/dz + du_r/dr + u_r/r =
//   -2 + 1 + 1): the hoop strain u_r/r = 1 enters, Q = -3, lambda2 = 1, no swirl;
// - a 3D Burgers-like vortex grad u = [[-a/2, -Omega, 0], [Omega, -a/2, 0], [0, 0, a]] with
//   u = (1, 2, 3): vorticity (0, 0, 2 Omega), Q = Omega^2 - 3 a^2/4, swirling strength Omega
//   (eigenvalues a and -a/2 +- i Omega), helicity 6 Omega, lambda2 the middle eigenvalue of
//   S^2 + W^2 = diag(a^2/4 - Omega^2, a^2/4 - Omega^2, a^2) = a^2/4 - Omega^2.
#include <valvefsi/fluid/postprocessor.h>

#include <deal.II/base/mpi.h>

#include <cmath>

#include "tests.h"

using namespace valvefsi;

namespace
{
  template <int dim>
  std::vector<double>
  fields(const dealii::Tensor<2, dim> &G,
         const dealii::Tensor<1, dim> &u,
         const dealii::Point<dim>     &x,
         const bool                    axisymmetric)
  {
    fluid::FluidParameters p;
    p.dimension       = dim;
    p.geometry        = axisymmetric ? "axisymmetric" : "cartesian";
    const auto  list  = fluid::PostprocessorRegistry<dim>::instance().create({"vortex fields"}, p);
    const auto *field = list.at(0)->velocity_field();
    dealii::DataPostprocessorInputs::Vector<dim> in;
    in.solution_values.assign(1, dealii::Vector<double>(dim));
    in.solution_gradients.assign(1, std::vector<dealii::Tensor<1, dim>>(dim));
    for (unsigned int i = 0; i < dim; ++i)
      {
        in.solution_values[0][i] = u[i];
        for (unsigned int j = 0; j < dim; ++j)
          in.solution_gradients[0][i][j] = G[i][j];
      }
    in.evaluation_points                      = {x};
    const auto                          names = field->get_names();
    std::vector<dealii::Vector<double>> out(1, dealii::Vector<double>(names.size()));
    field->evaluate_vector_field(in, out);
    return std::vector<double>(out[0].begin(), out[0].end());
  }

  void
  compare(const std::string &what, const std::vector<double> &got, const std::vector<double> &exact)
  {
    dealii::deallog << what << ":";
    double error = 0;
    for (unsigned int i = 0; i < got.size(); ++i)
      {
        dealii::deallog << " " << got[i];
        error = std::max(error, std::abs(got[i] - exact[i]));
      }
    dealii::deallog << "  (max deviation from the exact values " << (error < 1e-12 ? 0 : error)
                    << ")" << std::endl;
    VALVEFSI_CHECK(got.size() == exact.size() && error < 1e-12, what.c_str());
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  const double Omega = 1.5, a = 0.4;
  dealii::deallog << "2D fields: vorticity, q_criterion, lambda2, swirling_strength" << std::endl;
  {
    dealii::Tensor<2, 2> G;
    G[0][1] = -Omega;
    G[1][0] = Omega;
    compare("solid-body rotation",
            fields<2>(G, dealii::Tensor<1, 2>(), dealii::Point<2>(0.3, 0.4), false),
            {2 * Omega, Omega * Omega, -Omega * Omega, Omega});
  }
  {
    dealii::Tensor<2, 2> G;
    G[0][0] = 1;
    G[1][1] = -1;
    compare("pure strain",
            fields<2>(G, dealii::Tensor<1, 2>(), dealii::Point<2>(0.3, 0.4), false),
            {0, -1, 1, 0});
  }
  {
    // u_z = -2 z, u_r = r at (z, r) = (0.5, 0.8)
    dealii::Tensor<2, 2> G;
    G[0][0] = -2;
    G[1][1] = 1;
    dealii::Tensor<1, 2> u;
    u[0] = -1;
    u[1] = 0.8;
    compare("axisymmetric expansion",
            fields<2>(G, u, dealii::Point<2>(0.5, 0.8), true),
            {0, -3, 1, 0});
  }
  dealii::deallog << "3D fields: vorticity (3), q_criterion, lambda2, swirling_strength, helicity"
                  << std::endl;
  {
    dealii::Tensor<2, 3> G;
    G[0][0] = G[1][1] = -a / 2;
    G[2][2]           = a;
    G[0][1]           = -Omega;
    G[1][0]           = Omega;
    dealii::Tensor<1, 3> u({1., 2., 3.});
    compare("Burgers-like vortex",
            fields<3>(G, u, dealii::Point<3>(0.1, 0.2, 0.3), false),
            {0,
             0,
             2 * Omega,
             Omega * Omega - 0.75 * a * a,
             0.25 * a * a - Omega * Omega,
             Omega,
             6 * Omega});
  }
}
