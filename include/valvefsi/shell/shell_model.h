// Discrete Kirchhoff-Love shell on a Loop subdivision surface: residual, tangent, loads, supports.
#ifndef valvefsi_shell_shell_model_h
#define valvefsi_shell_shell_model_h

#include <valvefsi/shell/loop_basis.h>
#include <valvefsi/shell/material.h>
#include <valvefsi/shell/surface_mesh.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <array>
#include <functional>
#include <memory>
#include <vector>

namespace valvefsi
{
  namespace shell
  {
    /// What a shell scene applies; all loads and prescribed displacements scale with the load
    /// factor lambda of the solver.
    struct ShellSettings
    {
      double       thickness         = 1.;
      unsigned int quadrature_points = 3; // 1, 3 or 6 per triangle
      double       penalty_factor    = 1e6;
      /// Follower pressure: force per unit current area along the current normal a3.
      double          pressure   = 0.;
      Eigen::Vector3d body_force = Eigen::Vector3d::Zero(); // per unit reference volume
      /// Dead load per unit reference area as a function of the reference position (empty: none).
      std::function<Eigen::Vector3d(const Eigen::Vector3d &)> surface_load;
      /// Factor on the material's moduli as a function of the reference position (empty: 1),
      /// e.g. E(x) = E0 (1 + x^2) of the dynamic cantilever (thesis 3.2.5).
      std::function<double(const Eigen::Vector3d &)> modulus_scale;
      /// Geometrically linear strains (small displacements and rotations) instead of the
      /// Green-Lagrange membrane strain and the exact change of curvature.
      bool linear_kinematics = false;
      /// Ghost vertices beyond free (unsupported) boundary edges follow the boundary by the
      /// extrapolation that placed them, u_g = u_a + u_b - u_r (Cirak & Ortiz), instead of being
      /// free unknowns held only by the boundary elements' stiffness.
      bool extrapolate_free_ghosts = false;
      /// Preferred material direction (projected on the tangent plane) and a rotation of it about
      /// the normal, in degrees; used by anisotropic materials when the mesh has no fibers.
      Eigen::Vector3d fiber_direction = Eigen::Vector3d::UnitX();
      double          fiber_angle     = 0.;

      struct Support
      {
        enum Kind
        {
          clamped,
          pinned,
          symmetry,
          prescribed
        };
        int             boundary_id;
        Kind            kind;
        Eigen::Vector3d plane_normal = Eigen::Vector3d::Zero();
        /// Displacement components held by a pinned support (all by default); e.g. x and y
        /// only for a rigid diaphragm normal to z.
        std::array<bool, 3> components = {{true, true, true}};
        /// Prescribed displacement at lambda = 1 as a function of the reference position.
        std::function<Eigen::Vector3d(const Eigen::Vector3d &)> displacement;
      };
      std::vector<Support> supports;

      struct EdgeLoad
      {
        int             boundary_id;
        Eigen::Vector3d force_per_length  = Eigen::Vector3d::Zero(); // dead load, per ref length
        double          moment_per_length = 0.; // about the edge tangent (counter-clockwise)
      };
      std::vector<EdgeLoad> edge_loads;

      struct PointLoad
      {
        Eigen::Vector3d position; // applied at the limit point of the nearest vertex
        Eigen::Vector3d force;
      };
      std::vector<PointLoad> point_loads;

      /// Point supports: the limit points of the vertices nearest to these reference points
      /// keep their position (penalty spring alpha E h in every direction).
      std::vector<Eigen::Vector3d> point_supports;
      /// The components each point support holds (all three when empty or shorter).
      std::vector<std::array<bool, 3>> point_support_components;
    };

    /**
     * Rotation-free Kirchhoff-Love shell (Cirak, Ortiz & Schröder 2000) with the membrane and
     * bending strains of thesis eqs. 2.15-2.17 at large deformation. The unknowns are the
     * displacements of all control vertices, ghost vertices included. Supports act on the limit
     * surface along boundary edges, weakly by a penalty scaled with the material modulus
     * (displacement: alpha E h / l, rotation: alpha E h^3 / (12 l)), so that clamping holds at the
     * physical boundary for any mesh, curved or irregular.
     *
     * The energy at a quadrature point depends on the 15 components of a_1, a_2, a_11, a_22, a_12;
     * its gradient and Hessian w.r.t. them follow from the material's energy in the six strains
     * (hyper-dual numbers) and the strains' derivatives (written out, the unit normal by
     * hyper-dual numbers), which makes the tangent exact (quadratic Newton convergence) for
     * every material.
     */
    class ShellModel
    {
    public:
      ShellModel(const SurfaceMesh              &mesh_with_ghosts,
                 std::shared_ptr<const Material> material,
                 const ShellSettings            &settings);

      unsigned int
      n_dofs() const
      {
        return 3 * mesh.n_vertices();
      }
      const SurfaceMesh &
      get_mesh() const
      {
        return mesh;
      }
      const ShellSettings &
      get_settings() const
      {
        return settings;
      }

      /**
       * Residual R(u, lambda) = F_int + F_penalty - lambda F_ext; optionally the tangent dR/du,
       * dR/dlambda, and a force scale max(|F_int|, |lambda F_ext|) for convergence tests
       * (penalty forces excluded: they can be orders of magnitude larger than the physics).
       */
      void
      assemble(const Eigen::VectorXd       &u,
               double                       lambda,
               Eigen::VectorXd             &residual,
               Eigen::SparseMatrix<double> *tangent,
               Eigen::VectorXd             *residual_lambda,
               double                      *force_scale = nullptr) const;

      /// True unless a follower pressure makes the tangent non-symmetric.
      bool
      has_symmetric_tangent() const
      {
        return settings.pressure == 0.;
      }

      /// Strongly prescribed degrees of freedom: (dof, value at load factor 1).
      const std::vector<std::pair<int, double>> &
      constrained_dofs() const
      {
        return constraints;
      }

      /// Linear constraints u_dof = sum c u_master of the extrapolated ghost vertices (see
      /// ShellSettings::extrapolate_free_ghosts), masters free or strongly prescribed dofs.
      const std::vector<std::pair<int, std::vector<std::pair<int, double>>>> &
      linear_constraints() const
      {
        return ghost_constraints;
      }

      /// Record a converged state (the reference for unwrapping edge rotation angles).
      void
      accept_state(const Eigen::VectorXd &u);

      /// Elastic strain energy of the shell (penalties and loads excluded).
      double
      strain_energy(const Eigen::VectorXd &u) const;

      /// Strain energy of the elements whose support contains any of @p vertices (the part of
      /// strain_energy() that moving these vertices changes).
      double
      strain_energy_near(const Eigen::VectorXd &u, const std::vector<int> &vertices) const;

      /// Reference area of the physical surface.
      double
      reference_area() const;

      /**
       * Control-vertex displacements whose limit surface is the L2 projection of the field
       * f(X) over the reference surface (ghost vertices included). Fields that the Loop space
       * contains (polynomials up to degree 2 on regular nets) are reproduced exactly, so that an
       * initial state given by a formula satisfies the boundary conditions it satisfies.
       */
      Eigen::VectorXd
      l2_projection(const std::function<Eigen::Vector3d(const Eigen::Vector3d &)> &f) const;

      /// Reference area of each physical element, in the order of element_states().
      std::vector<double>
      element_areas() const;

      /// Lumped reference area of every control vertex: each physical triangle gives a third of
      /// its limit-surface area to each of its three corners (ghost vertices get none). Lumped
      /// masses and dampers of the dynamic solver are these areas times rho h and c.
      Eigen::VectorXd
      lumped_vertex_areas() const;

      /// Limit-surface point of control vertex v with displacement u (u may be empty).
      Eigen::Vector3d
      limit_point(int v, const Eigen::VectorXd &u) const;

      /// Control vertices (ghosts included) and weights whose sum is the limit point of v.
      const std::vector<std::pair<int, double>> &
      limit_point_stencil(const int v) const
      {
        return limit_stencil[v];
      }

      /// Physical vertex whose reference limit point is closest to x.
      int
      nearest_vertex(const Eigen::Vector3d &x) const;

      /// Strains and stress resultants at element centroids, Cartesian in the material frame.
      struct ElementState
      {
        std::array<double, 3> membrane_strain;            // E11, E22, E12
        std::array<double, 3> bending_strain;             // K11, K22, K12
        double                major_strain, minor_strain; // principal in-plane Green-Lagrange
        std::array<double, 3> membrane_force;             // dW/dE (per unit reference length)
        std::array<double, 3> bending_moment;             // dW/dK
        Eigen::Vector3d       normal;                     // current unit normal
      };
      std::vector<ElementState>
      element_states(const Eigen::VectorXd &u) const;

      /// Indices of physical triangles in the order element_states() returns them.
      const std::vector<int> &
      physical_triangles() const
      {
        return element_triangle;
      }

      /// Shape functions of a physical triangle at parameter xi (for output and monitors).
      ShapeValues
      shape_functions(int triangle, const Eigen::Vector2d &xi) const;

    private:
      struct QuadraturePoint
      {
        // per element vertex: N, N_1, N_2, N_11, N_22, N_12
        std::vector<std::array<double, 6>> shape;
        double                             weight;       // parametric weight
        double                             jxw;          // weight * |A1 x A2|
        double                             metric[3];    // A11, A22, A12 (A_a . A_b)
        double                             curvature[3]; // B11, B22, B12
        double                             T[2][2];      // Cartesian from covariant
        Eigen::Vector3d                    A[5];         // A_1, A_2, A_11, A_22, A_12
        Eigen::Vector3d                    A3;
        Eigen::Vector3d                    X;                                 // reference position
        double                             modulus = 1.;                      // modulus scale
        Eigen::Vector3d                    load    = Eigen::Vector3d::Zero(); // surface load
      };
      struct Element
      {
        int                          triangle;
        std::vector<int>             vertices;
        std::vector<QuadraturePoint> qp;
        QuadraturePoint              centroid;     // for element_states(): output, strains
        std::vector<int>             block_offset; // see setup_pattern()
      };
      struct EdgePoint
      {
        std::vector<int>                   vertices;
        std::vector<std::array<double, 3>> shape;  // N, N_1, N_2
        double                             weight; // ds of the reference boundary
        Eigen::Vector3d                    X, A1, A2, A3, tangent;
        double                             length_scale;
        int                                support = -1, load = -1;
        int                                terms = 0; // support: 1 displacement, 2 rotation
        Eigen::Vector3d                    a3_accepted;
        double                             theta_accepted = 0.;
        std::vector<int>                   block_offset; // see setup_pattern()
      };

      template <typename Number>
      void
      support_gaps(const EdgePoint     &p,
                   const Vec3<Number>  &U,
                   const Vec3<Number>  &da3,
                   std::vector<Number> &g,
                   double              &beta) const;
      void
      setup_elements();
      void
      setup_constraints();
      void
      setup_edges();
      void
      setup_pattern();
      /// Add the 3 x 3 blocks of a dense stencil matrix into the values of #pattern.
      void
      add_block_matrix(const std::vector<int> &vertices,
                       const std::vector<int> &block_offset,
                       const Eigen::MatrixXd  &k,
                       double                 *values) const;
      QuadraturePoint
      make_quadrature_point(const Element &e, const ShapeValues &s, double w) const;

      SurfaceMesh                     mesh;
      std::shared_ptr<const Material> material;
      ShellSettings                   settings;
      std::vector<std::vector<int>>   v2t;
      std::vector<Element>            elements;
      std::vector<std::vector<int>>   elements_of_vertex; // support of each
      std::vector<int>                element_triangle;
      std::vector<EdgePoint>          edge_points;
      /// Sparsity of the stiffness (all 3 x 3 vertex blocks that an element or edge point
      /// couples), values zero; assemble() fills a copy in place instead of sorting triplets.
      Eigen::SparseMatrix<double>                      pattern;
      std::vector<std::vector<std::pair<int, double>>> limit_stencil;
      std::vector<std::pair<int, Eigen::Vector3d>>     point_forces; // dof-vertex, force
      struct PointSupport
      {
        std::vector<int>    vertices; // limit stencil of the supported vertex
        std::vector<double> weights;
        std::vector<int>    block_offset;
        Eigen::Vector3d     held = Eigen::Vector3d::Ones(); ///< 1 for a held component
      };
      std::vector<PointSupport>                                        point_supports;
      std::vector<std::pair<int, double>>                              constraints;
      std::vector<std::pair<int, std::vector<std::pair<int, double>>>> ghost_constraints;
    };
  } // namespace shell
} // namespace valvefsi

#endif
