// Convergence of the axisymmetric mode (fluid/geometry = axisymmetric) on a manufactured,
// swirl-free, steady solution in the pipe 0 <= r <= 1, periodic over 0 <= z <= 2 pi (x = z,
// y = r): the Stokes stream function psi = r^2 (1 - r^2)^2 sin z gives
//   u_z = (1/r) dpsi/dr = 2 (1 - r^2)(1 - 3 r^2) sin z,  u_r = -(1/r) dpsi/dz = -r (1 - r^2)^2 cos
//   z,
// solenoidal in the axisymmetric sense (du_z/dz + du_r/dr + u_r/r = 0), zero on the wall, u_r = 0
// on the axis; p = r^2 cos z. The body force f = (u.grad)u - nu (lap u - u_r/r^2 e_r) + grad p
// (nu = 0.1, derived with sympy) makes it a steady solution of the Navier-Stokes equations. Each
// run starts on the exact field and is marched to t = 20 (about 13 decay times of the slowest
// mode), so the errors are those of the discrete steady state. Velocity L2 error (weighted by
// 2 pi r) of Q2: order >= 2.8 required; Q1 pressure order >= 1.8.
#include <valvefsi/core/problem.h>

#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <sstream>

#include "tests.h"

using namespace valvefsi;

namespace
{
  const char *velocity = "2*(1 - y^2)*(1 - 3*y^2)*sin(x) ; -y*(1 - y^2)^2*cos(x)";
  const char *force =
    "12*y^8*sin(x)*cos(x) - 32*y^6*sin(x)*cos(x) + 32*y^4*sin(x)*cos(x) + 3*y^4*sin(x)/5 - "
    "16*y^2*sin(x)*cos(x) - 57*y^2*sin(x)/5 + 4*sin(x)*cos(x) + 17*sin(x)/5 ; "
    "6*y^9*sin(x)^2 + 5*y^9*cos(x)^2 - 20*y^7*sin(x)^2 - 16*y^7*cos(x)^2 + 24*y^5*sin(x)^2 + "
    "18*y^5*cos(x)^2 - y^5*cos(x)/10 - 12*y^3*sin(x)^2 - 8*y^3*cos(x)^2 + 13*y^3*cos(x)/5 + "
    "2*y*sin(x)^2 + y*cos(x)^2 + 3*y*cos(x)/10";

  fluid::FlowQuantities<2>
  run(const unsigned int n)
  {
    dealii::ParameterHandler prm;
    declare_global_parameters(prm);
    ModuleParameters::declare_all(prm);
    std::ostringstream s;
    s << "set dimension = 2\nset problem = fluid\nsubsection fluid\n"
      << "set kinematic viscosity = 0.1\nset geometry = axisymmetric\n"
      << "subsection mesh\n set lower corner = 0, 0\n set upper corner = 6.283185307179586, 1\n"
      << " set subdivisions = " << 3 * n << ", " << n << "\nend\n"
      << "subsection time stepping\n set time step = 0.05\n set end time = 20\nend\n"
      << "subsection boundary conditions\n set periodic = 0 : 1 : x\n set axis = 2\n"
      << " set no slip = 3\nend\n"
      << "subsection body force\n set function = " << force << "\nend\n"
      << "subsection initial condition\n set velocity = " << velocity << "\nend\n"
      << "subsection exact solution\n set velocity = " << velocity
      << "\n set pressure = y^2*cos(x)\nend\nend\n";
    prm.parse_input_from_string(s.str());
    const auto             parameters = fluid::parse_fluid_parameters(prm, 2);
    fluid::NavierStokes<2> solver(parameters, MPI_COMM_WORLD);
    solver.make_grid();
    solver.setup_and_initialize();
    while (solver.time() < 20 - 1e-9)
      solver.advance();
    return solver.compute_quantities();
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  double previous_u = 0, previous_p = 0;
  for (const unsigned int n : {4u, 8u, 16u})
    {
      const auto q = run(n);
      dealii::deallog << 3 * n << " x " << n << " cells: velocity L2 error " << std::setprecision(4)
                      << q.velocity_error << ", pressure " << q.pressure_error << ", divergence "
                      << q.divergence_l2;
      if (previous_u > 0)
        {
          const double order_u = std::log2(previous_u / q.velocity_error);
          const double order_p = std::log2(previous_p / q.pressure_error);
          dealii::deallog << ", orders " << std::setprecision(3) << order_u << " / " << order_p;
          VALVEFSI_CHECK(order_u >= 2.8, "spatial order of the Q2 velocity, axisymmetric");
          VALVEFSI_CHECK(order_p >= 1.8, "spatial order of the Q1 pressure, axisymmetric");
        }
      dealii::deallog << std::endl;
      previous_u = q.velocity_error;
      previous_p = q.pressure_error;
    }
}
