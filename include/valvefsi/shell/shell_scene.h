// Everything `subsection shell` of a scene describes, parsed and checked.
#ifndef valvefsi_shell_shell_scene_h
#define valvefsi_shell_shell_scene_h

#include <valvefsi/core/checks.h>

#include <valvefsi/shell/mesh_generators.h>
#include <valvefsi/shell/shell_model.h>
#include <valvefsi/shell/static_solver.h>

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
    /// A named point whose limit-surface displacement goes into the CSV monitor.
    struct MonitorPoint
    {
      std::string     name;
      Eigen::Vector3d position;
    };

    struct ShellScene
    {
      std::string name; // its subsection: shell, shell 2, shell 3
      SurfaceMesh mesh; // with ghost layer
      std::string mesh_description;
      /// Set when the net is a generated valve (generator = valve).
      generators::ValveFrame          valve;
      std::shared_ptr<const Material> material;
      std::string                     material_name;
      ShellSettings                   settings;
      StaticSolverSettings            solver;
      bool                            verbose_iterations = true;
      std::vector<MonitorPoint>       monitors;
      /// 'shell/checks/values' on the monitor columns of the static problem (core/checks.h)
      std::vector<MonitorCheck> checks;
      unsigned int              output_every        = 1;
      unsigned int              output_subdivisions = 1;
      // dynamics
      double          density = 0., damping = 0., nodal_damping = 0.;
      Eigen::Vector3d initial_velocity = Eigen::Vector3d::Zero();
      /// A velocity field instead of the uniform initial_velocity (L2-projected like the
      /// initial displacement), if 'initial velocity' gives three expressions.
      std::function<Eigen::Vector3d(const Eigen::Vector3d &)> initial_velocity_field;
      std::function<Eigen::Vector3d(const Eigen::Vector3d &)> initial_displacement;
    };

    /// Lumped masses rho h A_v and dampers c A_v of every control vertex of @p model (A_v: its
    /// lumped limit-surface area, zero for ghosts), plus the nodal damper on physical vertices.
    void
    lumped_mass_and_damping(const ShellScene &scene,
                            const ShellModel &model,
                            Eigen::VectorXd  &mass,
                            Eigen::VectorXd  &damping);

    /// Declare `subsection shell` (mesh, material, boundary conditions, loads, monitor,
    /// static solver, output, checks).
    void
    declare_shell_parameters(dealii::ParameterHandler &prm);

    /// Parse and check `subsection shell`; relative mesh file names are taken relative to
    /// @p base_directory (the directory of the parameter file).
    ShellScene
    parse_shell_scene(dealii::ParameterHandler &prm, const std::string &base_directory);

    /// One body of a multi-body scene: subsection @p section ("shell", "shell 2", "shell 3");
    /// checks, static solver and output are read only for "shell".
    ShellScene
    parse_shell_body(dealii::ParameterHandler &prm,
                     const std::string        &base_directory,
                     const std::string        &section);
  } // namespace shell
} // namespace valvefsi

#endif
