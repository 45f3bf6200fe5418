// Shell postprocessor "free edge gaps": how far the free edges of a valve are from closing
// (analysis::free_edge_gaps), at every monitor row and in the summary.
#include <valvefsi/analysis/shell_postprocessor.h>
#include <valvefsi/analysis/valve_measures.h>

#include <array>
#include <iomanip>
#include <sstream>

namespace valvefsi
{
  namespace analysis
  {
    class FreeEdgeGaps : public ShellPostprocessor
    {
    public:
      static bool
      implied(const ShellPostprocessorSetup &s)
      {
        return s.free_edge_id >= 0;
      }
      void
      initialize(const ShellPostprocessorSetup &s) override
      {
        models        = s.models;
        free_edge_id  = s.free_edge_id;
        limit_surface = s.limit_surface;
        touch         = s.touch_distance;
      }
      std::vector<std::string>
      columns() const override
      {
        return {"free_edge_touching_fraction",
                "free_edge_median_gap",
                "free_edge_max_gap",
                "free_edge_median_opening",
                "free_edge_max_opening"};
      }
      void
      execute(const ShellPostprocessorState &state, std::vector<double> &row) override
      {
        last = free_edge_gaps(models,
                              state.dynamics.solver(),
                              state.dynamics.state().u,
                              free_edge_id,
                              limit_surface,
                              touch);
        row.insert(row.end(), last.begin(), last.end());
      }
      /// The gaps of the last monitor row.
      std::vector<std::string>
      summary(const ShellPostprocessorState &) override
      {
        std::ostringstream l;
        l << "free edges: " << std::setprecision(3) << 100. * last[0]
          << " % of the nodes within the touch distance, median gap " << last[1] << ", max gap "
          << last[2] << "; opening (through-gap) median " << last[3] << ", max " << last[4];
        return {l.str()};
      }

    private:
      std::vector<const shell::ShellModel *> models;
      int                                    free_edge_id  = -1;
      bool                                   limit_surface = false;
      double                                 touch         = 0.;
      std::array<double, 5>                  last          = {{0., 0., 0., 0., 0.}};
    };

    VALVEFSI_REGISTER_SHELL_POSTPROCESSOR(FreeEdgeGaps,
                                          "free edge gaps",
                                          50,
                                          "'contact/free edge' (a boundary id)",
                                          "columns free_edge_touching_fraction, "
                                          "free_edge_median_gap, free_edge_max_gap, "
                                          "free_edge_median_opening, free_edge_max_opening: "
                                          "the gap of every free-edge node to the nearest "
                                          "other leaflet and the through-gap.")
  } // namespace analysis
} // namespace valvefsi
