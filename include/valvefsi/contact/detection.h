// Contact detection between and within triangulated surfaces (thesis 2.3): node-to-triangle
// pairs closer than a search distance, found through bounding spheres and a grid of control
// cells so that the cost grows linearly with the number of nodes.
#ifndef valvefsi_contact_detection_h
#define valvefsi_contact_detection_h

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <vector>

namespace valvefsi
{
  namespace contact
  {
    /// Nodes and triangles of all bodies in one numbering.
    struct SurfaceSet
    {
      std::vector<Eigen::Vector3d>    x;             // node positions
      std::vector<int>                node_body;     // body of each node
      std::vector<std::array<int, 3>> triangles;     // node indices, counter-clockwise
      std::vector<int>                triangle_body; // body of each triangle
    };

    /// A node near a triangle.
    struct Candidate
    {
      int             node     = -1;
      int             triangle = -1;
      double          distance = 0;    // signed distance along the triangle normal (> 0: in front)
      double          gap      = 0;    // Euclidean distance to the closest point of the triangle
      Eigen::Vector3d closest;         // closest point of the triangle
      double          xi = 0, eta = 0; // its barycentric coordinates (1 - xi - eta, xi, eta)
      bool            inside = false;  // the normal projection falls inside the triangle
    };

    /// Closest point of triangle (a, b, c) to p, with barycentric coordinates (xi, eta) of b and c.
    Eigen::Vector3d
    closest_point_on_triangle(const Eigen::Vector3d &p,
                              const Eigen::Vector3d &a,
                              const Eigen::Vector3d &b,
                              const Eigen::Vector3d &c,
                              double                &xi,
                              double                &eta);

    struct DetectionStatistics
    {
      std::size_t control_cells = 0, sphere_tests = 0, exact_tests = 0;
      /// nodes skipped because they lie outside the bounding boxes of all other bodies
      std::size_t box_rejections = 0;
    };

    /**
     * Finds every (node, triangle) pair with the node within @p search_distance of the
     * triangle (Euclidean distance to its closest point), excluding the triangles that contain
     * the node. Between bodies always; within a body only if @p self_contact. Each triangle
     * gets a bounding sphere (centroid, largest vertex distance) enlarged by the search
     * distance and is listed in the control cells (a hashed uniform grid, cell size the mean
     * enlarged sphere diameter) that the sphere's box overlaps; a node is tested only against
     * the triangles of its own cell, first by the sphere, then exactly. Without self-contact a
     * node outside the bounding boxes (enlarged by the search distance) of all other bodies is
     * skipped before the cell lookup. The result is sorted by (node, triangle). With
     * @p query_nodes only these nodes are tested (all triangles take part).
     */
    std::vector<Candidate>
    find_contacts(const SurfaceSet       &s,
                  double                  search_distance,
                  bool                    self_contact,
                  DetectionStatistics    *statistics  = nullptr,
                  const std::vector<int> *query_nodes = nullptr);

    /// The same pairs by testing every node against every triangle (for tests and benchmarks).
    std::vector<Candidate>
    find_contacts_brute_force(const SurfaceSet    &s,
                              double               search_distance,
                              bool                 self_contact,
                              DetectionStatistics *statistics = nullptr);
  } // namespace contact
} // namespace valvefsi

#endif
