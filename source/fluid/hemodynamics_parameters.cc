// Parameters of the blood-damage measures (fluid/hemodynamics; postprocessors 'shear stress'
// and 'platelet activation').
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>

#include <algorithm>
#include <cmath>

#include "fluid_parameters_internal.h"

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii::Patterns;

    void
    declare_hemodynamics_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("hemodynamics");
      prm.declare_entry(
        "shear stress regions",
        "",
        Anything(),
        "'name : x,y : x,y ; ...' axis-parallel boxes (3 coordinates in 3D) over which the "
        "scalar shear stress tau of thesis eq. 5.1 (the viscous stress reduced after Apel et al. "
        "2001: tau = sqrt(J2), J2 the second invariant of the deviatoric viscous stress, "
        "tau = mu sqrt(2 D:D) for an incompressible flow) is summarised at every monitor row "
        "(postprocessor 'shear stress'): columns <name>_shear_stress_max and _mean (volume "
        "average, over the body of revolution when axisymmetric) [Pa], and "
        "<name>_shear_stress_above_<threshold> (volume fraction with tau above each of "
        "'shear stress thresholds'); the histograms of 'histogram bin width' go into "
        "shear_stress_histogram_<name>.csv. Any scene with this postprocessor also gets the "
        "field scalar_shear_stress [Pa] in the .pvtu output.");
      prm.declare_entry("shear stress thresholds",
                        "",
                        Anything(),
                        "Shear stresses [Pa] (comma-separated, > 0) whose exceeded volume "
                        "fractions are monitor columns (e.g. 1, 10: 10 and 100 dyn/cm^2).");
      prm.declare_entry("histogram bin width",
                        "0.01",
                        Double(0),
                        "Width [Pa] of the histogram bins (0.01 Pa = 0.1 dyn/cm^2, the thesis' "
                        "width in figs. 5.9 and 6.12).");
      prm.declare_entry("histogram limit",
                        "10",
                        Double(0),
                        "Upper end [Pa] of the last regular bin; larger stresses are counted "
                        "in one last bin [limit, inf).");
      prm.declare_entry("histogram time window",
                        "0, 1e300",
                        Anything(),
                        "'t_start, t_end': histograms are written for the monitor rows in this "
                        "window (one block of rows per time) together with their time average "
                        "(time = -1 in the file).");
      prm.enter_subsection("platelet activation");
      prm.declare_entry(
        "models",
        "",
        Anything(),
        "Comma-separated activation models, each a scalar field transported with the flow, "
        "d phi/dt + u . grad phi = S (postprocessor 'platelet activation'; "
        "doc/theory/hemodynamics.md): 'linear' (linear level of activation, S = tau: the "
        "stress accumulated along the path, [Pa s]) and 'soares' (the platelet activity state "
        "of Soares et al. 2013, in [0, 1], with the loading rate and sensitization of the "
        "constants below; it carries the accumulated stress as a second field). Empty: none.");
      prm.declare_entry("inflow boundaries",
                        "",
                        Anything(),
                        "Boundary ids where fresh blood enters: the activation is 0 on their "
                        "faces. Other faces carry no condition (walls and outflow).");
      prm.declare_entry("regions",
                        "",
                        Anything(),
                        "'name : x,y : x,y ; ...' boxes whose integrals of each field enter the "
                        "monitor: <model>_<name> (int phi dV, over the body of revolution when "
                        "axisymmetric). The whole domain is always there as <model>_total.");
      prm.declare_entry("diffusivity",
                        "0",
                        Double(0),
                        "Diffusivity [m^2/s] of the activation fields (0: pure advection; the "
                        "streamline-upwind Petrov-Galerkin terms stabilise it).");
      prm.declare_entry("reset period",
                        "0",
                        Double(0),
                        "Set the fields to 0 at t = k T (the thesis starts each cardiac cycle "
                        "from zero activation); 0: never.");
      prm.declare_entry("degree",
                        "1",
                        Integer(1, 2),
                        "Polynomial degree of the (continuous) activation fields.");
      prm.declare_entry(
        "scheme",
        "supg",
        Selection("supg|fct"),
        "Discretisation of the transport (doc/theory/hemodynamics.md): 'supg' "
        "(streamline-upwind Petrov-Galerkin, BDF2; second order, but the fields may undershoot "
        "0 near walls and stagnant regions) or 'fct' (flux-corrected transport: a low-order "
        "scheme with lumped mass, discrete upwinding and backward Euler that keeps the fields "
        "non-negative, corrected towards the Galerkin scheme as far as the local bounds of "
        "the low-order solution allow; degree 1 only).");
      prm.enter_subsection("soares");
      prm.declare_entry("C",
                        "1.4854e-7",
                        Double(0),
                        "C of the power law PAS = C tau^alpha t^beta (tau in dyn/cm^2, t in s) "
                        "that the generation term reproduces at constant stress. The defaults "
                        "of this subsection are those of the Soares model in KTH's BOpenFOAM "
                        "(doc/theory/hemodynamics.md says what is and is not confirmed).");
      prm.declare_entry("alpha", "1.4854", Double(0), "Stress exponent alpha.");
      prm.declare_entry("beta", "1.4401", Double(0), "Time exponent beta (> 0).");
      prm.declare_entry("sensitization",
                        "1.5701e-7",
                        Double(0),
                        "S_r of the sensitization term S_r PAS SH [1/(dyn s/cm^2 s)], SH the "
                        "stress accumulation int tau dt along the path.");
      prm.declare_entry("loading rate C",
                        "1.3889e-4",
                        Double(0),
                        "C_r of the loading-rate term (0 switches it off and saves two "
                        "transported fields).");
      prm.declare_entry("loading rate gamma", "0.5720", Double(0), "Exponent gamma.");
      prm.declare_entry("loading rate delta", "1.5125", Double(0), "Exponent delta (> 0).");
      prm.leave_subsection();
      prm.enter_subsection("particles");
      prm.declare_entry(
        "seed line",
        "",
        Anything(),
        "Lagrangian platelets as a cross-check of the transported fields: 'x0, y0[, z0] : "
        "x1, y1[, z1] : n' releases n particles at the midpoints of n equal pieces of the "
        "segment (e.g. across the inflow, just inside it). Each is carried along its path "
        "line (Heun's method with the fluid's velocity at both ends of the step) and "
        "integrates the models of 'models' along it; columns particles_alive, "
        "particles_exited and per model particles_<model>_mean (over the particles in the "
        "flow), particles_<model>_field (the transported field at their positions, averaged "
        "the same way) and particles_<model>_exit_mean; particles_<step>.csv with the fields. "
        "Empty: none.");
      prm.declare_entry("release interval",
                        "0",
                        Double(0),
                        "Time [s] between releases from the seed line; 0: one release at t = 0.");
      prm.leave_subsection();
      prm.leave_subsection();
      prm.leave_subsection();
    }

    HemodynamicsParameters
    parse_hemodynamics_parameters(dealii::ParameterHandler &prm,
                                  const unsigned int        dim,
                                  const BoundaryParameters &boundaries)
    {
      HemodynamicsParameters h;
      const std::string      path = "fluid/hemodynamics/";
      prm.enter_subsection("hemodynamics");
      h.shear_regions =
        parse_regions(prm.get("shear stress regions"), path + "shear stress regions", dim);
      h.shear_thresholds =
        parse_numbers(prm.get("shear stress thresholds"), path + "shear stress thresholds");
      for (const double t : h.shear_thresholds)
        if (!(t > 0) || !std::isfinite(t))
          throw InputError("parameter '" + path +
                           "shear stress thresholds': every threshold must be a stress > 0");
      h.bin_width = prm.get_double("histogram bin width");
      h.bin_limit = prm.get_double("histogram limit");
      if (!(h.bin_width > 0) || !(h.bin_limit > h.bin_width))
        throw InputError("parameter '" + path +
                         "histogram bin width': the width must be > 0 and below 'histogram "
                         "limit'");
      if (h.bin_limit / h.bin_width > 1e6)
        throw InputError("parameter '" + path + "histogram limit': more than 10^6 bins of " +
                         prm.get("histogram bin width") + " Pa up to " +
                         prm.get("histogram limit") + " Pa");
      const auto window =
        parse_numbers(prm.get("histogram time window"), path + "histogram time window");
      if (window.size() != 2 || !(window[1] >= window[0]))
        throw InputError("parameter '" + path +
                         "histogram time window': needs 't_start, t_end' with t_end >= t_start");
      h.histogram_start = window[0];
      h.histogram_end   = window[1];

      prm.enter_subsection("platelet activation");
      const std::string ap = path + "platelet activation/";
      for (const auto &name : split(prm.get("models"), ','))
        {
          if (name != "linear" && name != "soares")
            throw InputError("parameter '" + ap + "models': unknown model '" + name +
                             "' (known: linear, soares)");
          if (std::find(h.activation_models.begin(), h.activation_models.end(), name) !=
              h.activation_models.end())
            throw InputError("parameter '" + ap + "models': '" + name + "' is given twice");
          h.activation_models.push_back(name);
        }
      h.inflow_boundaries = ids_of(prm.get("inflow boundaries"), ap + "inflow boundaries");
      for (const unsigned int id : h.inflow_boundaries)
        {
          bool is_velocity = false;
          for (const auto &v : boundaries.velocity)
            is_velocity = is_velocity || std::find(v.ids.begin(), v.ids.end(), id) != v.ids.end();
          const bool is_open =
            std::find(boundaries.traction_free.begin(), boundaries.traction_free.end(), id) !=
            boundaries.traction_free.end();
          bool is_pressure = false;
          for (const auto &p : boundaries.pressure)
            is_pressure = is_pressure || std::find(p.ids.begin(), p.ids.end(), id) != p.ids.end();
          if (!is_velocity && !is_open && !is_pressure)
            throw InputError("parameter '" + ap + "inflow boundaries': boundary id " +
                             std::to_string(id) +
                             " has no velocity, pressure or traction-free condition in "
                             "'fluid/boundary conditions' (blood cannot enter through it)");
        }
      if (h.activation_enabled() && h.inflow_boundaries.empty())
        throw InputError("parameter '" + ap +
                         "inflow boundaries': the activation models need the ids where fresh "
                         "blood enters");
      h.activation_regions = parse_regions(prm.get("regions"), ap + "regions", dim);
      for (const auto &r : h.activation_regions)
        if (r.name == "total")
          throw InputError("parameter '" + ap +
                           "regions': the name 'total' is reserved for the whole domain");
      h.diffusivity  = prm.get_double("diffusivity");
      h.reset_period = prm.get_double("reset period");
      h.degree       = prm.get_integer("degree");
      h.fct          = prm.get("scheme") == "fct";
      if (h.fct && h.degree != 1)
        throw InputError("parameter '" + ap +
                         "scheme' = fct needs 'degree' = 1 (Q2 shape functions change sign, so "
                         "the nodal integrals of the source, and on the axis of the "
                         "axisymmetric geometry the lumped mass, are not positive); here "
                         "degree = " +
                         std::to_string(h.degree));
      prm.enter_subsection("soares");
      h.soares.C     = prm.get_double("C");
      h.soares.alpha = prm.get_double("alpha");
      h.soares.beta  = prm.get_double("beta");
      h.soares.S_r   = prm.get_double("sensitization");
      h.soares.C_r   = prm.get_double("loading rate C");
      h.soares.gamma = prm.get_double("loading rate gamma");
      h.soares.delta = prm.get_double("loading rate delta");
      if (!(h.soares.C > 0) || !(h.soares.alpha > 0) || !(h.soares.beta > 0) ||
          !(h.soares.delta > 0))
        throw InputError("parameter '" + ap + "soares': C, alpha, beta and delta must be > 0");
      prm.leave_subsection();
      prm.enter_subsection("particles");
      const std::string line = prm.get("seed line");
      if (!line.empty())
        {
          const std::string key   = ap + "particles/seed line";
          const auto        parts = split(line, ':');
          if (parts.size() != 3)
            throw InputError("parameter '" + key + "': expected 'x0, y0" +
                             (dim == 3 ? std::string(", z0") : std::string()) + " : x1, y1" +
                             (dim == 3 ? std::string(", z1") : std::string()) + " : n', got '" +
                             line + "'");
          h.particles.seed_start = parse_numbers(parts[0], key);
          h.particles.seed_end   = parse_numbers(parts[1], key);
          const auto n           = parse_numbers(parts[2], key);
          if (h.particles.seed_start.size() != dim || h.particles.seed_end.size() != dim)
            throw InputError("parameter '" + key + "': the end points need " + std::to_string(dim) +
                             " coordinates each, got '" + line + "'");
          if (n.size() != 1 || !(n[0] >= 1) || n[0] != std::floor(n[0]) || n[0] > 1e6)
            throw InputError("parameter '" + key +
                             "': the number of particles must be an integer in [1, 10^6], got '" +
                             parts[2] + "'");
          h.particles.seeds = static_cast<unsigned int>(n[0]);
          if (h.activation_models.empty())
            throw InputError("parameter '" + key + "': the particles integrate the models of '" +
                             ap + "models', which is empty");
        }
      h.particles.release_interval = prm.get_double("release interval");
      prm.leave_subsection();
      prm.leave_subsection();
      prm.leave_subsection();
      return h;
    }
  } // namespace fluid
} // namespace valvefsi
