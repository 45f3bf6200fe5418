// The scene driver "shell dynamics" (source/problems/shell_dynamics*.cc).
#ifndef valvefsi_problems_shell_dynamics_h
#define valvefsi_problems_shell_dynamics_h

#include <valvefsi/core/checks.h>
#include <valvefsi/core/problem.h>

#include <valvefsi/contact/contact_parameters.h>
#include <valvefsi/shell/shell_dynamics.h>
#include <valvefsi/shell/shell_scene.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  template <int dim>
  class FunctionParser;
  class ParameterHandler;
} // namespace dealii

namespace valvefsi
{
  namespace problems
  {
    /**
     * Dynamics of one to three shells (thesis 2.2.2): lumped masses and dampers, Newmark's
     * method with Newton iterations, optional contact (detection of 2.3 with a registered
     * response). Writes per body a .pvd series of limit surfaces, monitor.csv (time, step, Newton
     * iterations, load factor, then the columns of the shell postprocessors: monitor
     * displacements, energies, contact statistics, free-edge gaps), the postprocessors' files
     * (regions.csv), summary.txt, and evaluates the checks.
     */
    class ShellDynamicsProblem : public Problem
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &)
      {}

      /// Parses and checks every parameter (shell_dynamics_parameters.cc).
      explicit ShellDynamicsProblem(dealii::ParameterHandler &prm);

      void
      run(const RunContext &context) override;

    private:
      // first and last item of a checkpoint file (a file cut short lacks the last)
      static inline const std::string checkpoint_tag     = "valvefsi shell dynamics checkpoint 4";
      static inline const std::string checkpoint_end_tag = "end of checkpoint";

      /// 'exact displacement' check of a monitor point.
      struct ExactCheck
      {
        std::string                                monitor;
        int                                        component;
        std::string                                expression;
        std::shared_ptr<dealii::FunctionParser<1>> f;
        double                                     start, tolerance;
        double                                     max_error = 0., max_value = 0.;
      };

      /// Unknowns per body (the checkpoint's fingerprint of the nets).
      std::vector<std::uint64_t>
      body_sizes() const
      {
        std::vector<std::uint64_t> n;
        for (const auto &m : models)
          n.push_back(m->n_dofs());
        return n;
      }

      struct Monitor
      {
        unsigned int body;
        std::string  name;
        int          vertex;
      };

      /// The bodies as the analyses take them.
      std::vector<const shell::ShellModel *>
      body_models() const
      {
        std::vector<const shell::ShellModel *> m;
        for (const auto &p : models)
          m.push_back(p.get());
        return m;
      }

      std::vector<std::string>                        body_names;
      std::vector<shell::ShellScene>                  scenes;
      std::vector<std::unique_ptr<shell::ShellModel>> models;
      std::vector<Monitor>                            monitors;
      std::vector<ExactCheck>                         exact;
      std::string                                     exact_text;
      shell::ShellDynamicsSettings                    settings;
      double                                          end_time = 1., dt = 1e-3;
      bool                                            generalized_alpha = false;
      double                                          output_interval   = 0.;
      unsigned int                                    monitor_every = 1, progress_every = 100;
      bool                                            verbose             = false;
      double                                          checkpoint_interval = 0.;
      std::string                                     restart_file, restart_data;
      double                                          checkpoint_time = 0.;
      std::function<double(double)>                   load_curve;
      std::string                                     load_curve_text;
      double energy_tolerance = 0., penetration_tolerance = 0., rest_tolerance = 0.;
      double area_expected = -1., area_tolerance = 0.;
      bool   area_deformed = false;
      contact::ContactParameters contact_setup;
      /// 'time integration/checks/values' on the monitor columns (core/checks.h)
      std::vector<MonitorCheck> value_checks;
      double                    value_check_start = 0.;
      /// 'time integration/postprocessors/list': 'automatic' or names
      /// (analysis/shell_postprocessor.h)
      std::vector<std::string>        postprocessor_list;
      static inline const std::string postprocessor_key = "time integration/postprocessors/list";
    };
  } // namespace problems
} // namespace valvefsi

#endif
