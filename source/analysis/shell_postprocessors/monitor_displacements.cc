// Shell postprocessor "monitor displacements": the displacement of every monitor point of the
// bodies (its limit point, current minus reference).
#include <valvefsi/analysis/shell_postprocessor.h>
#include <valvefsi/shell/newmark.h>
#include <valvefsi/shell/shell_model.h>

namespace valvefsi
{
  namespace analysis
  {
    class MonitorDisplacements : public ShellPostprocessor
    {
    public:
      static bool
      implied(const ShellPostprocessorSetup &s)
      {
        return !s.monitor_points.empty();
      }
      void
      initialize(const ShellPostprocessorSetup &s) override
      {
        models = s.models;
        points = s.monitor_points;
      }
      std::vector<std::string>
      columns() const override
      {
        std::vector<std::string> c;
        for (const auto &m : points)
          for (const char *x : {"_ux", "_uy", "_uz"})
            c.push_back(m.name + x);
        return c;
      }
      void
      execute(const ShellPostprocessorState &state, std::vector<double> &row) override
      {
        const shell::NewmarkSolver &solver = state.dynamics.solver();
        for (const auto &m : points)
          {
            const Eigen::VectorXd ub = solver.body_part(state.dynamics.state().u, m.body);
            const Eigen::Vector3d d  = models[m.body]->limit_point(m.vertex, ub) -
                                      models[m.body]->limit_point(m.vertex, Eigen::VectorXd());
            row.insert(row.end(), {d[0], d[1], d[2]});
          }
      }

    private:
      std::vector<const shell::ShellModel *>             models;
      std::vector<ShellPostprocessorSetup::MonitorPoint> points;
    };

    VALVEFSI_REGISTER_SHELL_POSTPROCESSOR(MonitorDisplacements,
                                          "monitor displacements",
                                          10,
                                          "monitor points ('shell/monitor/points')",
                                          "columns <point>_ux, _uy, _uz: the displacement of "
                                          "the limit point of every monitor point.")
  } // namespace analysis
} // namespace valvefsi
