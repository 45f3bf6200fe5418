// `subsection contact` of a scene: the response and its settings.
#ifndef valvefsi_contact_contact_parameters_h
#define valvefsi_contact_contact_parameters_h

#include <valvefsi/contact/response.h>
#include <valvefsi/contact/rigid_walls.h>

#include <memory>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace valvefsi
{
  namespace contact
  {
    /// What `subsection contact` describes, parsed.
    struct ContactParameters
    {
      std::string                      response_name = "none";
      std::unique_ptr<ContactResponse> response; // empty for "none": no contact search
      ContactSettings                  settings;
      /// Stepper travel limit, as a fraction of the search distance ('max travel').
      double max_travel = 0.5;
      /// Contact on the limit surfaces rather than the control nets ('surface').
      bool limit_surface = false;
      /// Boundary id of the free edges whose gaps are monitored (-1: none).
      int free_edge_id = -1;
      /// A rigid wall (`subsection wall`; shape none: no wall).
      WallSettings wall;
    };

    /// Declare `subsection contact`: the registered responses and the detection settings
    /// (registered with ModuleParameters as module "contact").
    void
    declare_parameters(dealii::ParameterHandler &prm);

    /// Parse `subsection contact`; the response is created unless it is "none". Search and
    /// touch distances of 0 are left at 0 (the problem fills them in from the nets).
    ContactParameters
    parse_parameters(dealii::ParameterHandler &prm);
  } // namespace contact
} // namespace valvefsi

#endif
