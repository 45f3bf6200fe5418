// Parameters of the immersed-boundary layer (subsection `immersed`): the surfaces, their motion,
// the forcing scheme, the surface quadrature and the refinement band.
#ifndef valvefsi_immersed_immersed_parameters_h
#define valvefsi_immersed_immersed_parameters_h

#include <valvefsi/fluid/fluid_parameters.h>

#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace valvefsi
{
  namespace shell
  {
    class SurfaceMesh;
  }
} // namespace valvefsi

namespace valvefsi
{
  namespace immersed
  {
    /// Prescribed motion: x = c + T(t) + R(theta(t)) (X + d(X, t) - c), X the reference position.
    struct MotionParameters
    {
      fluid::Expression   translation;  // T, dim components, functions of t
      fluid::Expression   angle;        // theta [rad], function of t
      std::vector<double> axis;         // rotation axis (3D), unit after parsing
      std::vector<double> centre;       // c; empty: the surface's centre parameter
      fluid::Expression   displacement; // d(X, t), dim components
      bool
      empty() const
      {
        return translation.empty() && angle.empty() && displacement.empty();
      }
    };

    struct SurfaceParameters
    {
      std::string name;
      std::string type =
        "none"; // circle | line | polyline | sphere | disk | cylinder | valve | leaflet | file
      std::vector<double>              centre;
      double                           radius = 0.05, length = 1;
      std::vector<double>              axis;   // disk normal, cylinder axis (3D)
      std::vector<std::vector<double>> points; // line: start and end; polyline: vertices
      bool                             closed      = false; // polyline
      unsigned int                     elements    = 0;     // circle segments (0: from the spacing)
      unsigned int                     refinements = 3;     // sphere, disk, valve, file
      std::string                      file;
      bool   limit_surface = false; // 3D nets: quadrature on the Loop limit surface
      double scale         = 1;     // file: coordinates times scale, then + centre
      // valve (shell module's three-leaflet generator): radius, height
      double       valve_height    = 10.9e-3;
      double       free_edge_reach = 0.6, commissure_gap = 1.5, coaptation_height = 0;
      unsigned int n_across = 20, n_along = 12;
      // leaflet (a rigid mechanical-valve leaflet, flat): the part |eta| >= tip gap, |s| <= the
      // half chord at the hinge line, on the hinge's side, of the disk of this radius about
      // centre normal to axis, lifted onto the plane through the hinge line (centre + hinge
      // offset n, direction hinge direction e, n = e x axis) whose outer arm makes leaflet
      // angle (signed, about e) with the axis
      std::vector<double> hinge_direction;
      double              hinge_offset = 0, leaflet_angle = 0, tip_gap = 0;
      // two points: column dp_<name> = difference of the one-sided pressures on the normal side
      // at the surface points nearest to them (the DFG dp of an immersed cylinder)
      std::vector<std::vector<double>> pressure_probes;
      MotionParameters                 motion;
      // shell: the control net (with its ghost layer) of the shell body 'shell body', in the
      // vertex order of the shell model that moves it
      std::string                               shell_body;
      std::shared_ptr<const shell::SurfaceMesh> shell_net;
    };

    struct RefinementParameters
    {
      unsigned int level    = 0; // refine cells in the band to this level (0: off)
      double       band     = 2; // half width in cells of the local size
      unsigned int interval = 0; // steps between re-marking for moving surfaces (0: never)
    };

    struct ImmersedParameters
    {
      std::vector<SurfaceParameters> surfaces; // those with a type other than 'none'
      std::string                    scheme = "augmented lagrangian";
      double point_spacing = 0.5; // surface quadrature sub-element / smallest cell near it
      // a moving surface asks for a new momentum preconditioner once a point moved this
      // fraction of the cell size near the surfaces since the last one (0: at every move)
      double               preconditioner_distance = 0;
      RefinementParameters refinement;
      bool                 inertia_correction = true; // closed moving bodies: + rho V a
      bool
      active() const
      {
        return !surfaces.empty();
      }
    };

    constexpr unsigned int max_surfaces = 6;

    void
    declare_immersed_parameters(dealii::ParameterHandler &prm);

    /// Reads and checks subsection `immersed` (an empty list of surfaces when none is given).
    ImmersedParameters
    parse_immersed_parameters(dealii::ParameterHandler &prm, unsigned int dimension);
  } // namespace immersed
} // namespace valvefsi

#endif
