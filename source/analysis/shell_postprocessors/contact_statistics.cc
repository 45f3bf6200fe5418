// Shell postprocessor "contact statistics": the statistics of the contact response after the
// last step with its coaptation area (analysis/coaptation.h), and the contact line of the
// summary.
#include <valvefsi/analysis/shell_postprocessor.h>

#include <iomanip>
#include <sstream>

namespace valvefsi
{
  namespace analysis
  {
    class ContactStatisticsColumns : public ShellPostprocessor
    {
    public:
      static bool
      implied(const ShellPostprocessorSetup &s)
      {
        return s.has_contact;
      }
      void
      initialize(const ShellPostprocessorSetup &s) override
      {
        body_names    = s.body_names;
        min_thickness = s.min_thickness;
      }
      std::vector<std::string>
      columns() const override
      {
        return {"contact_candidates",
                "active_contacts",
                "predicted_impacts",
                "corrected_nodes",
                "coaptation_area",
                "contact_area_current",
                "max_penetration",
                "max_penetration_after",
                "contact_work"};
      }
      void
      execute(const ShellPostprocessorState &state, std::vector<double> &row) override
      {
        const contact::ContactStatistics &stats = *state.contact;
        row.insert(row.end(),
                   {double(stats.candidates),
                    double(stats.active),
                    double(stats.predicted),
                    double(stats.corrected),
                    state.coaptation->reference,
                    state.coaptation->current,
                    stats.max_penetration,
                    stats.max_penetration_after,
                    state.energy->coupling_work});
      }
      std::vector<std::string>
      summary(const ShellPostprocessorState &state) override
      {
        const contact::ContactStatistics &stats = *state.contact;
        const CoaptationArea             &area  = *state.coaptation;
        std::ostringstream                l;
        l << "contact: final active nodes " << stats.active << ", coaptation area "
          << std::setprecision(6) << area.reference;
        for (unsigned int b = 0; b < body_names.size(); ++b)
          l << ", " << body_names[b] << " " << (area.body.size() > b ? area.body[b] : 0.);
        l << " (reference); deformed " << area.current;
        l << "; deepest penetration before the response " << std::setprecision(3)
          << state.max_penetration_before / min_thickness << ", after it "
          << state.max_penetration_after / min_thickness << " of the thickness";
        return {l.str()};
      }

    private:
      std::vector<std::string> body_names;
      double                   min_thickness = 1.;
    };

    VALVEFSI_REGISTER_SHELL_POSTPROCESSOR(ContactStatisticsColumns,
                                          "contact statistics",
                                          30,
                                          "a contact response (subsection contact)",
                                          "columns contact_candidates, active_contacts, "
                                          "predicted_impacts, corrected_nodes, "
                                          "coaptation_area, contact_area_current, "
                                          "max_penetration, max_penetration_after, "
                                          "contact_work: the contact response after the last "
                                          "step; the summary gives the final contact areas "
                                          "and the deepest penetrations.")
  } // namespace analysis
} // namespace valvefsi
