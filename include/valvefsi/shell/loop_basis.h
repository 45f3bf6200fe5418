// Loop subdivision shape functions of a triangle, regular or next to extraordinary vertices.
#ifndef valvefsi_shell_loop_basis_h
#define valvefsi_shell_loop_basis_h

#include <valvefsi/shell/surface_mesh.h>

#include <Eigen/Dense>

#include <vector>

namespace valvefsi
{
  namespace shell
  {
    /**
     * Values and first/second parametric derivatives of the shape functions of one element at one
     * point, with the global indices of the control vertices they belong to. The element
     * parametrisation is x(xi) = p0 + xi_1 (p1 - p0) + xi_2 (p2 - p0) for triangle (p0, p1, p2).
     */
    struct ShapeValues
    {
      std::vector<int>             vertices;
      std::vector<double>          value;
      std::vector<Eigen::Vector2d> gradient;
      /// (d2/dxi1^2, d2/dxi2^2, d2/dxi1 dxi2)
      std::vector<Eigen::Vector3d> hessian;

      unsigned int
      size() const
      {
        return vertices.size();
      }
    };

    /// Vertex-to-triangle incidence of a mesh, needed to collect subdivision patches.
    std::vector<std::vector<int>>
    vertex_triangles(const SurfaceMesh &mesh);

    /**
     * Loop subdivision basis of triangle @p triangle at parametric point @p xi.
     *
     * Elements whose three vertices are regular (valence 6) use the 12 quartic box-spline
     * functions. Elements that touch extraordinary vertices (any number of them) are evaluated
     * exactly by subdividing the local patch until the point falls into a regular sub-patch
     * (Stam 1998, Cirak et al. 2000 App. A.2); the subdivision weights are carried as a matrix, so
     * the result is expressed in the original control vertices. All vertices of the triangle must
     * have closed one-rings (add_ghost_layer() provides them on the boundary).
     */
    ShapeValues
    loop_shape_functions(const SurfaceMesh                   &mesh,
                         const std::vector<std::vector<int>> &vertex_to_triangles,
                         const int                            triangle,
                         const Eigen::Vector2d               &xi);

    /**
     * The 12 box-spline functions of the regular patch in our local numbering (see loop_basis.cc)
     * at barycentric-type parameter @p s: value, gradient and Hessian. Exposed for the unit tests.
     */
    void
    box_spline_basis(const Eigen::Vector2d &s,
                     double                 values[12],
                     Eigen::Vector2d        gradients[12],
                     Eigen::Vector3d        hessians[12]);

    /// Lattice coordinates (i, j) of the 12 regular-patch vertices in our numbering.
    const std::array<std::array<int, 2>, 12> &
    regular_patch_lattice();

    /// Weights of the limit position of a vertex of valence n: centre weight and ring weight.
    std::pair<double, double>
    loop_limit_weights(const unsigned int valence);

    /**
     * One step of Loop subdivision of a whole net (positions only). child[t] lists the four
     * children of triangle t: (p0,m01,m02), (m01,p1,m12), (m02,m12,p2), (m12,m02,m01), where
     * m_ij is the new vertex on edge (p_i, p_j). Vertices whose stencil is incomplete (open
     * boundary without ghosts) are averaged linearly; the result has no boundary information.
     */
    SurfaceMesh
    loop_subdivide(const SurfaceMesh &mesh, std::vector<std::array<int, 4>> &child);

    /**
     * Limit-surface position of every vertex with a closed one-ring as a linear combination of
     * control vertices: rows[v] = {(vertex, weight), ...}. Vertices without a closed ring (ghost
     * vertices on the outside) get their own position with weight 1.
     */
    std::vector<std::vector<std::pair<int, double>>>
    limit_position_stencils(const SurfaceMesh &mesh, const std::vector<std::vector<int>> &v2t);
  } // namespace shell
} // namespace valvefsi

#endif
