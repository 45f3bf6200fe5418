// The contact surfaces of the shells: nodes and triangles of all bodies in one numbering, with
// what the contact responses need of the shell models.
#ifndef valvefsi_contact_contact_bodies_h
#define valvefsi_contact_contact_bodies_h

#include <valvefsi/contact/detection.h>

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace shell
  {
    class ShellModel;
    class NewmarkSolver;
  } // namespace shell

  namespace contact
  {
    /**
     * The contact surfaces of all bodies: the physical control vertices (nodes) and physical
     * triangles of each shell's control net in one numbering, with the global degree of
     * freedom of every node (3 consecutive), its lumped mass and lumped area.
     */
    struct ContactBodies
    {
      SurfaceSet                    surfaces; // positions are set from the state by update()
      std::vector<Eigen::Vector3d>  reference;
      std::vector<int>              dof;    // first global dof of each node
      std::vector<int>              vertex; // its vertex in the body's mesh
      std::vector<char>             fixed;  // displacement strongly prescribed
      std::vector<double>           mass;   // lumped nodal mass
      std::vector<double>           area;   // lumped nodal reference area
      std::vector<std::vector<int>> near;   // per node: nodes within two rings (self-contact)
      std::vector<std::string>      body_name;
      std::vector<double>           body_area;
      /// Strain energy at the global displacement u of the elements of body b whose support
      /// contains any of the mesh vertices given (for energy-consistent projections; may be
      /// empty).
      std::function<double(const Eigen::VectorXd &u, int b, const std::vector<int> &vertices)>
        strain_energy;

      /// One control vertex in the position of a node: global dof, vertex in its mesh, weight.
      struct Weight
      {
        int    dof, vertex;
        double w;
        bool   prescribed; // shift() leaves it alone
      };
      /// Per node the control vertices whose weighted sum is its position: the vertex alone
      /// with weight 1 (contact on the control net) or the Loop limit-point stencil (contact
      /// on the limit surface). weight_norm is the sum of the squared weights of the vertices
      /// that shift() may change.
      std::vector<std::vector<Weight>> stencil;
      std::vector<double>              weight_norm;

      /// Node positions from the global displacement vector.
      void
      update(const Eigen::VectorXd &u);
      /// Value of a nodal field (displacement, velocity, acceleration) at a node.
      Eigen::Vector3d
      value(const Eigen::VectorXd &field, int node) const;
      /// Add a force acting on a node to a global force vector (transposed stencil).
      void
      scatter(Eigen::VectorXd &field, int node, const Eigen::Vector3d &force) const;
      /// Change a nodal field so that its value at the node changes by delta (the smallest
      /// change of the control values that does it: delta w_j / sum w^2 for each vertex j that
      /// is not prescribed).
      void
      shift(Eigen::VectorXd &field, int node, const Eigen::Vector3d &delta) const;
      /// Work of the forces f on the control vertices during shift(u, node, delta).
      double
      shift_work(const Eigen::VectorXd &f, int node, const Eigen::Vector3d &delta) const;
      /// Nodes are limit points rather than control vertices (a move of one node then moves
      /// its neighbours too).
      bool limit_surface = false;
    };

    /**
     * The contact surfaces of @p models, the bodies of @p solver in its global numbering:
     * their physical control vertices (or, with @p limit_surface, the limit points of the
     * vertices with the Loop limit stencil) and physical triangles, lumped masses and areas,
     * the two-ring neighbourhoods for self-contact and the strain energy near given vertices.
     * @p mean_edge receives the mean length of the control-net edges. The models and the
     * solver must outlive the result.
     */
    ContactBodies
    make_contact_bodies(const std::vector<const shell::ShellModel *> &models,
                        const std::vector<std::string>               &body_names,
                        const shell::NewmarkSolver                   &solver,
                        bool                                          limit_surface,
                        double                                       &mean_edge);
  } // namespace contact
} // namespace valvefsi

#endif
