// The coaptation measure of the shell scenes with contact: the area of the shells that touches
// another shell (or, with self-contact, the same one), in the reference and in the deformed
// configuration, from the touching nodes of a contact step.
#ifndef valvefsi_analysis_coaptation_h
#define valvefsi_analysis_coaptation_h

#include <valvefsi/contact/contact_bodies.h>
#include <valvefsi/contact/response.h>

#include <vector>

namespace valvefsi
{
  namespace analysis
  {
    struct CoaptationArea
    {
      /// Half the lumped reference area of the touching nodes (two sides touch each other).
      double reference = 0.;
      /// The same with each node's area stretched as its control-net triangles are.
      double current = 0.;
      /// Lumped reference area of the touching nodes per body (not halved).
      std::vector<double> body;
    };

    /**
     * The coaptation area of the nodes that touch after the contact response of a step
     * (contact::ContactStatistics::touching, at the positions of that step) on the contact
     * surfaces @p bodies (their lumped nodal areas, triangles and reference positions).
     */
    CoaptationArea
    coaptation_area(const contact::ContactBodies &bodies, const contact::ContactStatistics &stats);
  } // namespace analysis
} // namespace valvefsi

#endif
