// A Kirchhoff-Love shell moved by the flow: the shell module's model and time stepper
// (shell::ShellDynamics) on the control net of an immersed surface of type shell.
#ifndef valvefsi_fsi_shell_structure_h
#define valvefsi_fsi_shell_structure_h

#include <valvefsi/fsi/fsi_parameters.h>
#include <valvefsi/fsi/structure.h>

#include <functional>
#include <memory>

namespace valvefsi
{
  namespace shell
  {
    class ShellDynamics;
    class ShellModel;
    class ShellOutput;
    struct ShellScene;
  } // namespace shell

  namespace analysis
  {
    class ShellPostprocessor;
    struct ShellPostprocessorState;
  } // namespace analysis

  namespace contact
  {
    struct ContactParameters;
    struct ContactBodies;
    class RigidWalls;
  } // namespace contact

  namespace fsi
  {
    /**
     * The interface state is the displacement u^{n+1} of every control vertex (ghosts
     * included). apply() sets it as the trial displacement of the prepared Newmark step (the
     * velocity follows from Newmark's formulas) and moves the immersed net to X + u with that
     * velocity; solve() turns the fluid's point tractions into consistent nodal forces
     * F_a = sum_q N_a(x_q) t_q w_q on the limit surface and solves the step with them.
     * Every rank solves the (small, serial) shell with the same, replicated tractions.
     */
    class ShellStructure : public Structure<3>
    {
    public:
      /// @p contact: subsection contact of the scene (response none: no contact search).
      ShellStructure(const ShellCouplingParameters &parameters,
                     const shell::ShellScene       &scene,
                     contact::ContactParameters     contact);
      ~ShellStructure() override;

      void
      set_output_directory(const std::string &directory) override;
      void
      initialize(immersed::ImmersedBoundaries<3> &surfaces, double t0) override;
      void
      prepare_step(double dt) override;
      Eigen::VectorXd
      predictor() const override;
      void
      apply(const Eigen::VectorXd &x, immersed::ImmersedBoundaries<3> &surfaces) override;
      Eigen::VectorXd
      solve(const immersed::ImmersedBoundaries<3> &surfaces) override;
      void
      accept_step() override;
      void
      abandon_step() override;
      void
      place(immersed::ImmersedBoundaries<3> &surfaces) const override;
      std::string
      description() const override;
      std::vector<std::string>
      summary() const override;
      std::vector<std::string>
      columns() const override;
      void
      add_values(std::vector<double> &row) const override;
      StructureEnergy
      energy() const override;
      void
      save(std::ostream &out) const override;
      void
      load(std::istream &in) override;
      std::vector<std::pair<std::string, std::string>>
      write_output(const std::string &directory, unsigned int index, bool is_root) const override;
      std::vector<std::string>
      output_series() const override;

    private:
      void
      set_surface(const Eigen::VectorXd           &u,
                  const Eigen::VectorXd           &v,
                  immersed::ImmersedBoundaries<3> &surfaces) const;
      /// The postprocessors of fsi/shell/postprocessors, for a run that starts at @p t0.
      void
      create_postprocessors(double t0);
      /// Calls @p f with the postprocessors' view of the accepted state.
      void
      with_state(const std::function<void(const analysis::ShellPostprocessorState &)> &f) const;

      ShellCouplingParameters            parameters;
      std::unique_ptr<shell::ShellScene> scene;
      std::unique_ptr<shell::ShellModel> model;
      // the response (in contact_setup) refers to contact_bodies, dynamics to the response:
      // declared in this order, destroyed in the reverse one
      std::unique_ptr<contact::ContactParameters> contact_setup;
      std::unique_ptr<contact::ContactBodies>     contact_bodies;
      std::unique_ptr<contact::RigidWalls>        walls; // wraps the response (may be none)
      std::unique_ptr<shell::ShellDynamics>       dynamics;
      std::unique_ptr<shell::ShellOutput>         writer;
      std::string                                 output_directory;
      bool                                        postprocessors_created = false;
      std::vector<std::pair<std::string, std::unique_ptr<analysis::ShellPostprocessor>>>
                   postprocessors;
      unsigned int surface_index = 0;
      double       mass = 0, initial_energy = 0;
    };
  } // namespace fsi
} // namespace valvefsi

#endif
