// The fluid's boundary conditions: declaration and parsing of 'fluid/boundary conditions'.
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>
#include <valvefsi/core/problem.h>

#include <deal.II/base/parameter_handler.h>

#include <utility>

#include "fluid_parameters_internal.h"

namespace valvefsi
{
  namespace fluid
  {
    namespace
    {
      using namespace dealii::Patterns;

      constexpr unsigned int n_velocity_boundaries = 4;
      constexpr unsigned int n_pressure_boundaries = 2;
    } // namespace

    void
    declare_boundary_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("boundary conditions");
      prm.declare_entry("no slip", "", Anything(), "Boundary ids with u = 0.");
      prm.declare_entry("slip", "", Anything(), "Boundary ids with u.n = 0 (free slip).");
      prm.declare_entry("axis",
                        "",
                        Anything(),
                        "Boundary ids on the symmetry axis r = y = 0 of an axisymmetric "
                        "geometry: u_r = 0, the axial velocity free (regularity "
                        "du_z/dr = 0 is natural).");
      prm.declare_entry("traction free",
                        "",
                        Anything(),
                        "Boundary ids with the do-nothing outflow condition nu du/dn - p n = "
                        "0 (the pressure increment is set to zero there).");
      prm.declare_entry(
        "backflow stabilization",
        "1",
        Double(0, 10),
        "beta of the outflow stabilization beta |min(u.n, 0)| u on the "
        "traction-free and pressure boundaries (Moghadam et al., Comput. Mech. 48, 2011): "
        "it removes the energy that inflow through a traction-free boundary "
        "brings in (beta >= 1/2 with the skew-symmetric convection); zero "
        "where the flow leaves; 0 switches it off.");
      prm.declare_entry("periodic",
                        "",
                        Anything(),
                        "'id1 : id2 : direction ; ...' periodic pairs (direction x, y or z); "
                        "faces with id1 are mapped onto faces with id2 by a translation.");
      // the function, its constants and an optional waveform that scales it
      const auto declare_boundary_function = [&prm](const std::string &ids_doc,
                                                    const std::string &function_doc) {
        prm.declare_entry("boundary ids", "", Anything(), ids_doc);
        prm.declare_entry("function", "", Anything(), function_doc);
        prm.declare_entry("constants", "", Anything(), "Constants 'a=1, b=2'.");
        prm.declare_entry("waveform file",
                          "",
                          Anything(),
                          "Optional CSV file (header row, then time, value, ...): the "
                          "function is multiplied by the value interpolated linearly at t.");
        prm.declare_entry("waveform column", "1", Integer(1), "Column of the value.");
        prm.declare_entry("waveform periodic",
                          "true",
                          Bool(),
                          "Repeat the waveform with the period of its time span.");
      };
      for (unsigned int i = 1; i <= n_velocity_boundaries; ++i)
        {
          prm.enter_subsection("velocity " + std::to_string(i));
          declare_boundary_function("Boundary ids with this velocity.",
                                    "u(x, t): dim components separated by ';' (muParser, "
                                    "variables x, y, z, t).");
          prm.leave_subsection();
        }
      for (unsigned int i = 1; i <= n_pressure_boundaries; ++i)
        {
          prm.enter_subsection("pressure " + std::to_string(i));
          declare_boundary_function(
            "Open boundary ids with this pressure: the traction (mu grad u - p I) n = -P n "
            "(the do-nothing condition with a given pressure), and p = P there. Inflow and "
            "outflow are both possible; the flux follows from the pressure difference. The "
            "backflow stabilization acts where the flow enters.",
            "P(x, t) [Pa] (physical pressure, divided by the density inside the solver; "
            "muParser, variables x, y, z, t).");
          prm.declare_entry("backflow stabilization",
                            "true",
                            Bool(),
                            "Apply 'backflow stabilization' (beta) where the flow enters "
                            "through this boundary. It removes the kinetic energy that "
                            "inflow brings in, and with it a pressure of beta rho (u.n)^2: "
                            "keep it on boundaries where reverse flow is incidental, switch it "
                            "off on an inlet whose static pressure is given.");
          prm.leave_subsection();
        }
      prm.leave_subsection();
    }

    BoundaryParameters
    parse_boundary_parameters(dealii::ParameterHandler &prm, const unsigned int dim)
    {
      BoundaryParameters b;
      prm.enter_subsection("boundary conditions");
      const std::string bc = "fluid/boundary conditions/";
      b.no_slip            = ids_of(prm.get("no slip"), bc + "no slip");
      b.slip               = ids_of(prm.get("slip"), bc + "slip");
      b.axis               = ids_of(prm.get("axis"), bc + "axis");
      b.traction_free      = ids_of(prm.get("traction free"), bc + "traction free");
      b.backflow_beta      = prm.get_double("backflow stabilization");
      for (const auto &item : split(prm.get("periodic"), ';'))
        {
          const auto parts = split(item, ':');
          if (parts.size() != 3)
            throw InputError("parameter '" + bc + "periodic': entry '" + item +
                             "' must read 'id1 : id2 : direction'");
          const auto         a   = ids_of(parts[0], bc + "periodic");
          const auto         c   = ids_of(parts[1], bc + "periodic");
          const std::string  dir = parts[2];
          const unsigned int d   = dir == "x" ? 0 : dir == "y" ? 1 : dir == "z" ? 2 : 99;
          if (a.size() != 1 || c.size() != 1 || d >= dim)
            throw InputError("parameter '" + bc + "periodic': entry '" + item +
                             "' must read 'id1 : id2 : direction' with direction x, y" +
                             (dim == 3 ? ", z" : ""));
          b.periodic.push_back({{a[0], c[0], d}});
        }
      // one 'velocity i' or 'pressure i' subsection
      const auto parse_boundary_function = [&](const std::string &name, const unsigned int i) {
        const std::string path = bc + name + " " + std::to_string(i);
        prm.enter_subsection(name + " " + std::to_string(i));
        BoundaryFunction v;
        v.ids               = ids_of(prm.get("boundary ids"), path + "/boundary ids");
        v.function          = expression(prm, "function", "constants", path);
        v.waveform_file     = prm.get("waveform file");
        v.waveform_column   = prm.get_integer("waveform column");
        v.waveform_periodic = prm.get_bool("waveform periodic");
        if (name == "pressure")
          v.backflow_stabilization = prm.get_bool("backflow stabilization");
        prm.leave_subsection();
        if (v.ids.empty())
          {
            if (!v.function.empty())
              throw InputError("parameter '" + path +
                               "/function' is set but 'boundary ids' "
                               "is empty");
            return false;
          }
        if (v.function.empty())
          throw InputError("parameter '" + path + "/function': the boundary ids of this " +
                           "subsection need a " + name + " function");
        if (!v.waveform_file.empty())
          v.waveform_file = scene_file(v.waveform_file);
        (name == "velocity" ? b.velocity : b.pressure).push_back(v);
        return true;
      };
      for (unsigned int i = 1; i <= n_velocity_boundaries; ++i)
        parse_boundary_function("velocity", i);
      for (unsigned int i = 1; i <= n_pressure_boundaries; ++i)
        parse_boundary_function("pressure", i);
      prm.leave_subsection();
      // every id at most once
      {
        std::vector<std::pair<unsigned int, std::string>> all;
        for (auto id : b.no_slip)
          all.emplace_back(id, "no slip");
        for (auto id : b.slip)
          all.emplace_back(id, "slip");
        for (auto id : b.axis)
          all.emplace_back(id, "axis");
        for (auto id : b.traction_free)
          all.emplace_back(id, "traction free");
        for (const auto &p : b.periodic)
          {
            all.emplace_back(p[0], "periodic");
            all.emplace_back(p[1], "periodic");
          }
        for (const auto &v : b.velocity)
          for (auto id : v.ids)
            all.emplace_back(id, "velocity");
        for (const auto &v : b.pressure)
          for (auto id : v.ids)
            all.emplace_back(id, "pressure");
        for (std::size_t i = 0; i < all.size(); ++i)
          for (std::size_t j = i + 1; j < all.size(); ++j)
            if (all[i].first == all[j].first)
              throw InputError("fluid/boundary conditions: boundary id " +
                               std::to_string(all[i].first) + " is given twice ('" + all[i].second +
                               "' and '" + all[j].second + "')");
      }
      return b;
    }
  } // namespace fluid
} // namespace valvefsi
