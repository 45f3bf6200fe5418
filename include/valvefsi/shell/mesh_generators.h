// Built-in control nets for the shell benchmarks.
#ifndef valvefsi_shell_mesh_generators_h
#define valvefsi_shell_mesh_generators_h

#include <valvefsi/shell/surface_mesh.h>

#include <functional>

namespace valvefsi
{
  namespace shell
  {
    namespace generators
    {
      /**
       * Structured net over the parameter square [0,1]^2 mapped by @p map: (nx+1) x (ny+1)
       * vertices, every quad split along the same diagonal so that interior vertices are regular
       * (valence 6). With @p periodic_x the first parameter wraps around (cylinders). Boundary ids:
       * 0 at s=0, 1 at s=1, 2 at t=0, 3 at t=1.
       */
      SurfaceMesh
      structured(const std::function<SurfaceMesh::Point(double, double)> &map,
                 unsigned int                                             nx,
                 unsigned int                                             ny,
                 bool                                                     periodic_x);

      /// Rectangle [0,lx] x [0,ly] in the plane z = 0. Boundary ids: x=0 -> 0, x=lx -> 1,
      /// y=0 -> 2, y=ly -> 3. Pattern "regular" (valence 6) or "union jack" (valence 4 and 8).
      SurfaceMesh
      rectangle(double             lx,
                double             ly,
                unsigned int       nx,
                unsigned int       ny,
                const std::string &pattern = "regular");

      /// Cylinder of radius r around the z axis, 0 <= z <= length, azimuth from phi0 to phi1
      /// (degrees; a full 360 degrees closes it). Boundary ids: z=0 -> 2, z=length -> 3, and for
      /// a sector phi0 -> 0, phi1 -> 1. Normal points outwards.
      SurfaceMesh
      cylinder(double       r,
               double       length,
               double       phi0,
               double       phi1,
               unsigned int n_circumferential,
               unsigned int n_axial);

      /// Spherical zone of radius r: polar angle theta0..theta1, azimuth phi0..phi1 (degrees).
      /// Boundary ids: theta0 -> 2, theta1 -> 3, phi0 -> 0, phi1 -> 1. Normal points outwards.
      SurfaceMesh
      spherical_zone(double       r,
                     double       theta0,
                     double       theta1,
                     double       phi0,
                     double       phi1,
                     unsigned int n_azimuthal,
                     unsigned int n_polar);

      /// Closed sphere: icosahedron refined @p refinements times and projected (12 vertices of
      /// valence 5, all others regular).
      SurfaceMesh
      sphere(double r, unsigned int refinements);

      /// Disk of radius r in the plane z = 0: a hexagon of 6 triangles refined @p refinements
      /// times, mapped radially onto the circle. Boundary id 0.
      SurfaceMesh
      disk(double r, unsigned int refinements);

      /// Split every triangle into four (midpoint refinement of the net, positions linear).
      SurfaceMesh
      refine_uniformly(const SurfaceMesh &mesh);
    } // namespace generators
  }   // namespace shell
} // namespace valvefsi

#endif
