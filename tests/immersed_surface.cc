// Immersed surfaces: lengths, areas and enclosed volumes of the generators against the exact
// values (linear elements and the Loop limit surface), outward normals, consistent nodal forces
// (their sum is the integral of the traction), and the velocity of a prescribed rigid rotation
// (w = Omega x (x - c) at every quadrature point).
#include <valvefsi/immersed/surface.h>

#include <cmath>

#include "tests.h"

using namespace valvefsi;
using namespace valvefsi::immersed;
using dealii::Point;
using dealii::Tensor;

namespace
{
  template <int dim>
  double
  measure(const Surface<dim> &s)
  {
    double m = 0;
    for (const double w : s.weights())
      m += w;
    return m;
  }

  /// Mean of n . (x - c) / |x - c|: 1 for outward normals of a sphere or circle about c.
  template <int dim>
  double
  outwardness(const Surface<dim> &s, const Point<dim> &c)
  {
    double sum = 0;
    for (unsigned int q = 0; q < s.n_points(); ++q)
      sum +=
        s.normals()[q] * (s.quadrature_points()[q] - c) / (s.quadrature_points()[q] - c).norm();
    return sum / s.n_points();
  }
} // namespace

int
main()
{
  initlog(6);
  {
    SurfaceParameters p;
    p.type     = "circle";
    p.name     = "c";
    p.centre   = {0.3, -0.1};
    p.radius   = 0.5;
    p.elements = 256;
    Surface<2> s("c", make_geometry<2>(p, 0), MotionParameters());
    s.make_quadrature(0.01);
    const double L = measure(s), A = s.enclosed_volume();
    dealii::deallog << "circle: perimeter error " << std::abs(L / (M_PI)-1) << ", area error "
                    << std::abs(A / (M_PI * 0.25) - 1) << ", outward "
                    << outwardness(s, Point<2>(0.3, -0.1)) << std::endl;
    VALVEFSI_CHECK(std::abs(L / M_PI - 1) < 3e-5, "circle perimeter");
    VALVEFSI_CHECK(std::abs(A / (M_PI * 0.25) - 1) < 1.1e-4,
                   "circle area (polygon: (2 pi / n)^2 / 6 = 1.004e-4)");
    // nodal forces of a uniform traction sum to traction * length
    std::vector<Tensor<1, 2>> t(s.n_points(), Tensor<1, 2>({1.0, 2.0}));
    Tensor<1, 2>              F;
    for (const auto &f : s.nodal_forces(t))
      F += f;
    dealii::deallog << "circle: nodal force sum / (t L) - 1: " << (F[0] / L - 1) << ", "
                    << (F[1] / (2 * L) - 1) << std::endl;
    VALVEFSI_CHECK(std::abs(F[0] / L - 1) < 1e-12 && std::abs(F[1] / (2 * L) - 1) < 1e-12,
                   "nodal forces consistent");
    // rigid rotation with Omega = 2 about the centre: w = Omega e_z x (x - c)
    MotionParameters m;
    m.angle  = {"2*t", "", "test/rotation angle"};
    m.centre = {0.3, -0.1};
    Surface<2> r("r", make_geometry<2>(p, 0), m);
    r.make_quadrature(0.01);
    r.move_to(0.7);
    double err = 0;
    for (unsigned int q = 0; q < r.n_points(); ++q)
      {
        const Tensor<1, 2> d = r.quadrature_points()[q] - Point<2>(0.3, -0.1);
        const Tensor<1, 2> w({-2 * d[1], 2 * d[0]});
        err = std::max(err, (r.velocities()[q] - w).norm());
      }
    dealii::deallog << "rotation: max |w - Omega x r| " << (err < 1e-7 ? "< 1e-7" : "too large")
                    << std::endl;
    VALVEFSI_CHECK(err < 1e-7, "rigid rotation velocity " << err);
  }
  for (const bool limit : {false, true})
    {
      SurfaceParameters p;
      p.type          = "sphere";
      p.name          = "s";
      p.centre        = {0, 0, 0};
      p.axis          = {0, 0, 1};
      p.radius        = 0.5;
      p.refinements   = 3;
      p.limit_surface = limit;
      Surface<3> s("s", make_geometry<3>(p, 0), MotionParameters());
      s.make_quadrature(0.02);
      const double area = measure(s);
      dealii::deallog << "sphere (" << (limit ? "limit surface" : "linear triangles")
                      << "): area error " << std::abs(area / M_PI - 1) << ", outward "
                      << outwardness(s, Point<3>()) << ", " << s.n_points() << " points"
                      << std::endl;
      // linear: the polyhedron's deficit; limit surface: within the subdivision surface's
      // deviation from the sphere
      VALVEFSI_CHECK(std::abs(area / M_PI - 1) < (limit ? 2e-2 : 1e-2), "sphere area");
      VALVEFSI_CHECK(outwardness(s, Point<3>()) > 0.998, "outward normals");
      if (!limit)
        {
          const double V = s.enclosed_volume();
          dealii::deallog << "sphere: volume error " << std::abs(V / (M_PI / 6) - 1) << std::endl;
          VALVEFSI_CHECK(std::abs(V / (M_PI / 6) - 1) < 2e-2, "sphere volume");
        }
    }
  {
    SurfaceParameters p;
    p.type        = "disk";
    p.name        = "d";
    p.centre      = {1, 2, 3};
    p.axis        = {1, 0, 0};
    p.radius      = 0.5;
    p.refinements = 4;
    Surface<3> s("d", make_geometry<3>(p, 0), MotionParameters());
    s.make_quadrature(0.02);
    double nx = 0;
    for (const auto &n : s.normals())
      nx = std::max(nx, std::abs(n[0]));
    dealii::deallog << "disk: area error " << std::abs(measure(s) / (M_PI * 0.25) - 1)
                    << ", normal along the axis " << (nx > 1 - 1e-12 ? "yes" : "no") << std::endl;
    VALVEFSI_CHECK(std::abs(measure(s) / (M_PI * 0.25) - 1) < 1e-2, "disk area");
  }
  return 0;
}
