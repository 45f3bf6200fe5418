// Triangle surface mesh of a thin shell: control net of a Loop subdivision surface.
#ifndef valvefsi_shell_surface_mesh_h
#define valvefsi_shell_surface_mesh_h

#include <Eigen/Dense>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace shell
  {
    /**
     * Control net of a Loop subdivision surface.
     *
     * Triangles are oriented counter-clockwise seen from the side the normal points to. Physical
     * triangles carry the shell; ghost triangles (thesis §2.2.5, Cirak et al. 2000) only complete
     * the one-rings of boundary vertices so that every physical element has a full subdivision
     * patch. Boundary edges of the physical mesh carry a boundary id (like deal.II's boundary ids)
     * that boundary conditions and loads refer to.
     */
    class SurfaceMesh
    {
    public:
      using Point = Eigen::Vector3d;

      std::vector<Point>              vertices;
      std::vector<std::array<int, 3>> triangles;
      /// One flag per triangle: true for ghost triangles.
      std::vector<bool> ghost_triangle;
      /// One flag per vertex: true for ghost vertices (created by add_ghost_layer()).
      std::vector<bool> ghost_vertex;

      /// A boundary edge of the physical mesh: vertices (a,b) in the orientation of the physical
      /// triangle that owns it, that triangle, and the boundary id.
      struct BoundaryEdge
      {
        int a, b, triangle;
        int boundary_id;
      };
      std::vector<BoundaryEdge> boundary_edges;

      /// Per ghost vertex (empty for physical ones): its position as a linear combination of
      /// other vertices, (vertex, weight), as add_ghost_layer() placed it, and the boundary ids
      /// of the edges it was made for (one for an edge ghost, two for a corner's fan ghosts).
      std::vector<std::vector<std::pair<int, double>>> ghost_stencil;
      std::vector<std::vector<int>>                    ghost_boundary_ids;

      /// Optional per-triangle in-plane fiber direction (reference configuration, unit vector).
      std::vector<Point> fiber_direction;

      /// Optional per-triangle tag (like a deal.II material id): regions for averaged outputs.
      /// Ghost triangles get -1.
      std::vector<int> triangle_tag;

      unsigned int
      n_vertices() const
      {
        return vertices.size();
      }
      unsigned int
      n_triangles() const
      {
        return triangles.size();
      }
      unsigned int
      n_physical_triangles() const;
      unsigned int
      n_physical_vertices() const;

      /// Boundary id given to edges by importers and generators that know no better.
      static constexpr int default_boundary_id = 0;

      /**
       * Build the boundary-edge list of a mesh that has only physical triangles (and reset the
       * ghost flags). Edge ids are taken from @p id_of_edge(midpoint) if given, otherwise
       * default_boundary_id.
       */
      void
      find_boundary_edges(const std::function<int(const Point &edge_midpoint)> &id_of_edge = {});

      /**
       * Check that the mesh is a valid, consistently oriented, manifold triangle mesh without
       * duplicate, unused or degenerate entities. Throws valvefsi::InputError naming the entity.
       * @p source names the mesh (a file name or a generator) in the message.
       */
      void
      validate(const std::string &source) const;

      /**
       * Add one layer of ghost vertices and triangles around the physical boundary so that every
       * boundary vertex gets a closed one-ring (valence 6 where the boundary is straight). Ghost
       * vertices are placed by parallelogram completion x4 = x2 + x3 - x1 (thesis Fig. 2.1).
       */
      void
      add_ghost_layer();

      /// Bounding box diagonal length.
      double
      diameter() const;
    };
  } // namespace shell
} // namespace valvefsi

#endif
