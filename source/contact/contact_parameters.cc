#include <valvefsi/core/problem.h>

#include <valvefsi/contact/contact_parameters.h>

#include <deal.II/base/parameter_handler.h>

namespace valvefsi
{
  namespace contact
  {
    using namespace dealii::Patterns;

    void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("contact");
      ContactResponseRegistry::instance().declare(prm,
                                                  "response",
                                                  "none",
                                                  "contact response (none: no contact search)");
      prm.declare_entry("self contact",
                        "false",
                        Bool(),
                        "Also search contacts of a body with itself (not within two rings of "
                        "a node, and only between surfaces that face each other).");
      prm.declare_entry("sides",
                        "both",
                        Selection("both|outer"),
                        "both: a node contacts a triangle from whichever side it comes "
                        "(two-sided thin shells); outer: only from the side the triangle "
                        "normal points to (thesis 2.3).");
      prm.declare_entry("search distance",
                        "0",
                        Double(0.),
                        "Pairs closer than this at the start of a step are watched during it; "
                        "must exceed the distance a node travels per step (0: half the mean "
                        "control-net edge length).");
      prm.declare_entry("free edge",
                        "-1",
                        Integer(-1),
                        "Boundary id of free edges (valve leaflets) whose gap to the other "
                        "parts of the bodies goes into monitor.csv (-1: none).");
      prm.declare_entry("surface",
                        "control net",
                        Selection("control net|limit"),
                        "Contact nodes and triangles: the control vertices and triangles of "
                        "the control nets (thesis 2.3), or the limit points of the control "
                        "vertices (the Loop limit stencil; forces, projections and velocity "
                        "changes are spread over the stencil's control vertices). On coarse "
                        "curved nets the two differ by a few per cent of the curvature radius.");
      prm.declare_entry("max travel",
                        "0.5",
                        Double(0.),
                        "A converged step in which a vertex moved further than this fraction "
                        "of the search distance is repeated as two half steps (at most 'max "
                        "step cuts' deep), so that a node and a triangle cannot approach each "
                        "other by more than the search distance unwatched (0: no limit, a "
                        "warning only).");
      prm.declare_entry("touch distance",
                        "0",
                        Double(0.),
                        "Nodes closer than this to a watched triangle count as touching for the "
                        "coaptation area (0: 2 % of the mean edge length).");
      declare_wall_parameters(prm);
      prm.leave_subsection();
    }

    ContactParameters
    parse_parameters(dealii::ParameterHandler &prm)
    {
      ContactParameters p;
      prm.enter_subsection("contact");
      p.response_name = prm.get("response");
      if (p.response_name != "none")
        {
          p.response                 = ContactResponseRegistry::instance().create(prm, "response");
          p.settings.self_contact    = prm.get_bool("self contact");
          p.settings.two_sided       = prm.get("sides") == "both";
          p.settings.search_distance = prm.get_double("search distance");
          p.settings.touch_distance  = prm.get_double("touch distance");
          p.max_travel               = prm.get_double("max travel");
          p.limit_surface            = prm.get("surface") == "limit";
        }
      p.free_edge_id = prm.get_integer("free edge");
      p.wall         = parse_wall_parameters(prm);
      prm.leave_subsection();
      return p;
    }

    namespace
    {
      const bool registered = ModuleParameters::add("contact", declare_parameters);
    }
  } // namespace contact
} // namespace valvefsi
