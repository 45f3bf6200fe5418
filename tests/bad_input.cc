// Bad input: every malformed scene must be rejected with exit status 2 (1 for command-line
// misuse), one message naming the file and line or the parameter, and no output written.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests.h"
#include <sys/wait.h>

namespace
{
  const std::string base_scene = R"(set dimension = 3
set problem = shell static
set output directory = bad_output
subsection shell
  subsection mesh
    set generator = rectangle
  end
  subsection boundary conditions
    set clamped = 0
  end
)";

  // a small 2D cavity; cases append or replace lines
  const std::string fluid_scene = R"(set dimension = 2
set problem = fluid
set output directory = bad_output
subsection fluid
  set kinematic viscosity = 0.01
  subsection mesh
    set type = cavity
    set initial refinement = 2
  end
  subsection time stepping
    set time step = 0.01
    set end time = 0.05
  end
  subsection boundary conditions
    set no slip = 0, 1, 2
    subsection velocity 1
      set boundary ids = 3
      set function = 1; 0
    end
  end
)";

  std::string
  replace(std::string text, const std::string &from, const std::string &to)
  {
    const auto pos = text.find(from);
    if (pos != std::string::npos)
      text.replace(pos, from.size(), to);
    return text;
  }

  void
  write(const std::string &name, const std::string &text)
  {
    std::ofstream(name) << text;
  }

  // run valvefsi, return exit status and the first 150 characters of stderr on one line
  std::pair<int, std::string>
  run(const std::string &arguments)
  {
    const std::string command =
      std::string(VALVEFSI_EXECUTABLE) + " " + arguments + " > stdout.txt 2> stderr.txt";
    const int         status = std::system(command.c_str());
    std::ifstream     in("stderr.txt");
    std::stringstream s;
    s << in.rdbuf();
    std::string message = s.str();
    // one line, runs of blanks collapsed (deal.II pads its messages)
    std::string collapsed;
    for (char c : message)
      {
        if (c == '\n' || c == '\t')
          c = ' ';
        if (!(c == ' ' && !collapsed.empty() && collapsed.back() == ' '))
          collapsed += c;
      }
    message = collapsed;
    while (!message.empty() && message.back() == ' ')
      message.pop_back();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, message.substr(0, 150)};
  }

  void
  check(const std::string &what,
        const std::string &arguments,
        const int          expected_status,
        const std::string &expected_words)
  {
    std::filesystem::remove_all("bad_output");
    const auto [status, message] = run(arguments);
    dealii::deallog << what << ": exit " << status << ": " << message << std::endl;
    VALVEFSI_CHECK(status == expected_status, what << ": wrong exit status " << status);
    VALVEFSI_CHECK(message.find(expected_words) != std::string::npos,
                   what << ": the message does not mention '" << expected_words << "'");
    VALVEFSI_CHECK(!std::filesystem::exists("bad_output"),
                   what << ": a rejected scene must not write output");
  }
} // namespace

int
main()
{
  initlog();
  write("good.prm", base_scene + "end\n");
  {
    const auto [status, message] = run("--validate good.prm");
    dealii::deallog << "good scene: exit " << status << std::endl;
    VALVEFSI_CHECK(status == 0, "a valid scene must validate");
  }

  check("missing file", "does_not_exist.prm", 2, "does_not_exist.prm");
  write("unknown_key.prm", base_scene + "  set thicknes = 1\nend\n");
  check("unknown key", "unknown_key.prm", 2, "thicknes");
  write("unknown_subsection.prm", base_scene + "  subsection meshes\n  end\nend\n");
  check("unknown subsection", "unknown_subsection.prm", 2, "meshes");
  write("wrong_type.prm", base_scene + "  set thickness = thick\nend\n");
  check("wrong type", "wrong_type.prm", 2, "thickness");
  write("out_of_range.prm", base_scene + "  set thickness = -0.1\nend\n");
  check("out of range", "out_of_range.prm", 2, "thickness");
  write("bad_selection.prm",
        base_scene + "  subsection material\n    set model = rubber\n  end\nend\n");
  check("unknown model", "bad_selection.prm", 2, "rubber");
  write("malformed.prm", base_scene + "  thickness 1\nend\n");
  check("malformed line", "malformed.prm", 2, "Line <11>");
  write("missing_mesh.prm",
        base_scene + "  subsection mesh\n    set generator = file\n    set file name = "
                     "nowhere.obj\n  end\nend\n");
  check("missing mesh file", "missing_mesh.prm", 2, "nowhere.obj");
  write("fan.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
        "f 1 2 3\nf 2 1 4\nf 1 2 5\n");
  write("nonmanifold_mesh.prm",
        base_scene + "  subsection mesh\n    set generator = file\n    set file name "
                     "= fan.obj\n  end\nend\n");
  check("non-manifold mesh", "nonmanifold_mesh.prm", 2, "non-manifold edge");
  write("bad_list.prm",
        base_scene + "  subsection loads\n    set point loads = 1, 2 : 0, 0, 1\n  end\nend\n");
  check("malformed point load", "bad_list.prm", 2, "point loads");
  write("bad_point_support.prm",
        base_scene + "  subsection boundary conditions\n    set point supports = 0.5, 0.5, 0 : "
                     "w\n  end\nend\n");
  check("point support component", "bad_point_support.prm", 2, "is not x, y or z");
  write("bad_expression.prm",
        base_scene + "  subsection boundary conditions\n    set prescribed = 1\n    subsection "
                     "prescribed displacement\n      set Function expression = x; y*(; 0\n    "
                     "end\n  end\nend\n");
  check("bad function", "bad_expression.prm", 2, "error in the input");
  write("bad_boundary.prm",
        base_scene + "  subsection boundary conditions\n    set pinned = 7\n  end\nend\n");
  check("unknown boundary id", "bad_boundary.prm", 2, "boundary with id 7");
  write("bad_material.prm",
        base_scene + "  subsection material\n    subsection st venant-kirchhoff\n      set "
                     "Poisson's ratio = 0.7\n    end\n  end\nend\n");
  check("unphysical value", "bad_material.prm", 2, "Poisson's ratio");
  check("unknown option", "--frobnicate good.prm", 1, "--frobnicate");

  // fluid scenes
  write("fluid_good.prm", fluid_scene + "end\n");
  {
    const auto [status, message] = run("--validate fluid_good.prm");
    dealii::deallog << "good fluid scene: exit " << status << std::endl;
    VALVEFSI_CHECK(status == 0, "a valid fluid scene must validate");
  }
  write("fluid_missing_bc.prm",
        replace(fluid_scene, "set no slip = 0, 1, 2", "set no slip = 0, 1") + "end\n");
  check("boundary without condition", "fluid_missing_bc.prm", 2, "boundary id 2 but no condition");
  write("fluid_unknown_id.prm",
        replace(fluid_scene, "set no slip = 0, 1, 2", "set no slip = 0, 1, 2, 9") + "end\n");
  check("condition on a missing boundary",
        "fluid_unknown_id.prm",
        2,
        "boundary id 9 does not exist");
  write("fluid_twice.prm",
        replace(fluid_scene, "set no slip = 0, 1, 2", "set no slip = 0, 1, 2, 3") + "end\n");
  check("boundary id given twice", "fluid_twice.prm", 2, "is given twice");
  const std::string pressure_case  = "    subsection pressure 1\n      set boundary ids = %\n"
                                     "      set function = %\n    end\n  end\n";
  const auto        pressure_scene = [&](const std::string &ids, const std::string &function) {
    std::string c = replace(pressure_case, "%", ids);
    c             = replace(c, "%", function);
    return replace(fluid_scene, "    end\n  end\n", "    end\n" + c) + "end\n";
  };
  write("fluid_pressure_twice.prm", pressure_scene("2", "1e3"));
  check("pressure boundary also no slip",
        "fluid_pressure_twice.prm",
        2,
        "'no slip' and 'pressure'");
  write("fluid_pressure_components.prm",
        replace(pressure_scene("2", "1; 0"), "set no slip = 0, 1, 2", "set no slip = 0, 1"));
  check("pressure boundary with two components", "fluid_pressure_components.prm", 2, "1 expected");
  // axisymmetric geometry: 2D only, the axis on y = 0, nothing else open on the axis
  const auto axisymmetric = [&](const std::string &conditions) {
    return replace(replace(fluid_scene,
                           "  set kinematic viscosity = 0.01\n",
                           "  set kinematic viscosity = 0.01\n  set geometry = axisymmetric\n"),
                   "set no slip = 0, 1, 2",
                   conditions) +
           "end\n";
  };
  write("fluid_axisymmetric_3d.prm",
        replace(axisymmetric("set no slip = 0, 1, 2"), "set dimension = 2", "set dimension = 3"));
  check("axisymmetric geometry in 3D", "fluid_axisymmetric_3d.prm", 2, "needs 'set dimension = 2'");
  write("fluid_axis_cartesian.prm",
        replace(fluid_scene, "set no slip = 0, 1, 2", "set no slip = 0, 1\n    set axis = 2") +
          "end\n");
  check("axis in a cartesian scene", "fluid_axis_cartesian.prm", 2, "set geometry = axisymmetric");
  write("fluid_axis_off_axis.prm", axisymmetric("set no slip = 0, 2\n    set axis = 1"));
  check("axis boundary off the axis", "fluid_axis_off_axis.prm", 2, "off the axis y = 0");
  write("fluid_axisymmetric_multigrid.prm",
        axisymmetric("set no slip = 0, 1, 2") +
          "subsection fluid\n  subsection linear solvers\n"
          "    set pressure preconditioner = multigrid\n  end\nend\n");
  check("pressure multigrid in the axisymmetric geometry",
        "fluid_axisymmetric_multigrid.prm",
        2,
        "not available with 'geometry = axisymmetric'");
  write("fluid_axis_open.prm", axisymmetric("set no slip = 0, 1\n    set traction free = 2"));
  check("open boundary on the axis", "fluid_axis_open.prm", 2, "lies on the axis y = 0");
  // tensor grid: malformed segments, an obstacle off the grid lines
  const auto tensor_grid = [&](const std::string &grid_x, const std::string &obstacle) {
    return replace(fluid_scene,
                   "    set type = cavity\n    set initial refinement = 2\n",
                   "    set type = tensor grid\n    set grid x = " + grid_x +
                     "\n    set grid y = 0 : 1 : 4\n" + obstacle) +
           "end\n";
  };
  write("fluid_tensor_grid_segment.prm", tensor_grid("0 : 1", ""));
  check("tensor grid segment without cells",
        "fluid_tensor_grid_segment.prm",
        2,
        "must read 'from : to : cells [: ratio]'");
  write("fluid_tensor_grid_obstacle.prm",
        tensor_grid("0 : 0.5 : 2 ; 0.5 : 1 : 2 : 0.5",
                    "    set obstacle lower = 0.3, 0\n    set obstacle upper = 0.6, 0.25\n"));
  check("obstacle off the grid lines",
        "fluid_tensor_grid_obstacle.prm",
        2,
        "not made of whole cells");
  write("fluid_components.prm",
        replace(fluid_scene, "set function = 1; 0", "set function = 1") + "end\n");
  check("wrong number of components", "fluid_components.prm", 2, "2 expected");
  write("fluid_expression.prm",
        replace(fluid_scene, "set function = 1; 0", "set function = 1; sin(x") + "end\n");
  check("bad fluid expression", "fluid_expression.prm", 2, "error in the input");
  write("fluid_viscosity.prm",
        replace(fluid_scene, "set kinematic viscosity = 0.01", "set kinematic viscosity = 0") +
          "end\n");
  check("zero viscosity", "fluid_viscosity.prm", 2, "kinematic viscosity");
  write("fluid_region.prm",
        fluid_scene +
          "  subsection monitors\n    set vorticity regions = core : 0.5, 0.5 : 0.4, 0.9\n  "
          "end\nend\n");
  check("vorticity region with its corners swapped",
        "fluid_region.prm",
        2,
        "vorticity regions': entry");
  write("fluid_retrack.prm",
        fluid_scene + "  subsection vortex rings\n    set track = true\n  end\nend\n");
  check("retrack without recorded planes",
        "--retrack fluid_retrack.prm bad_output_nowhere",
        2,
        "no recorded planes");
  write("fluid_check.prm",
        fluid_scene + "  subsection checks\n    set values = c_D : 1 : 0.1\n  end\nend\n");
  check("check of a missing monitor", "fluid_check.prm", 2, "no monitor column 'c_D'");
  write("fluid_mesh.prm",
        replace(fluid_scene, "set type = cavity", "set type = file\n    set file = nowhere.msh") +
          "end\n");
  check("missing fluid mesh", "fluid_mesh.prm", 2, "nowhere.msh");
  write("fluid_broken.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n");
  write("fluid_broken_mesh.prm",
        replace(fluid_scene,
                "set type = cavity",
                "set type = file\n    set file = fluid_broken.msh") +
          "end\n");
  check("truncated gmsh file", "fluid_broken_mesh.prm", 2, "fluid_broken.msh");
  write("fluid_obstacle.prm",
        replace(fluid_scene,
                "set type = cavity",
                "set type = channel with obstacle\n    set subdivisions = 4, 4\n"
                "    set obstacle lower = 0.3, 0.25\n    set obstacle upper = 0.5, 0.5") +
          "end\n");
  check("obstacle off the grid lines", "fluid_obstacle.prm", 2, "not a grid line");
  write("fluid_box_empty.prm",
        replace(fluid_scene,
                "set type = cavity",
                "set type = cavity\n    set boundary id boxes = 7 : 0.4, 0.4 : 0.6, 0.6") +
          "end\n");
  check("boundary id box inside the domain", "fluid_box_empty.prm", 2, "contains no boundary");
  write("fluid_box_malformed.prm",
        replace(fluid_scene,
                "set type = cavity",
                "set type = cavity\n    set boundary id boxes = 7 : 1, 0.5 ; 1, 1") +
          "end\n");
  check("malformed boundary id box", "fluid_box_malformed.prm", 2, "is not 'id : lower corner");
  // explicit convection: a zero CFL limit, an unknown convection treatment
  write("fluid_cfl_limit.prm",
        replace(fluid_scene,
                "set end time = 0.05",
                "set end time = 0.05\n    set convection = explicit\n"
                "    set explicit convection CFL limit = 0") +
          "end\n");
  check("explicit convection with a zero CFL limit",
        "fluid_cfl_limit.prm",
        2,
        "explicit convection CFL limit': must be > 0");
  write("fluid_convection.prm",
        replace(fluid_scene,
                "set end time = 0.05",
                "set end time = 0.05\n    set convection = upwind") +
          "end\n");
  check("unknown convection treatment", "fluid_convection.prm", 2, "convection");
  // hemodynamics: unknown model, negative constant, no inflow, inflow through a wall,
  // activation with mesh adaptation
  {
    const auto hemo = [&](const std::string &name, const std::string &lines) {
      write(name, fluid_scene + "  subsection hemodynamics\n" + lines + "  end\nend\n");
    };
    hemo("hemo_model.prm",
         "    subsection platelet activation\n      set models = hellums\n"
         "      set inflow boundaries = 3\n    end\n");
    check("unknown activation model", "hemo_model.prm", 2, "unknown model 'hellums'");
    hemo("hemo_constant.prm",
         "    subsection platelet activation\n      set models = soares\n"
         "      set inflow boundaries = 3\n      subsection soares\n        set beta = -1\n"
         "      end\n    end\n");
    check("negative Soares exponent", "hemo_constant.prm", 2, "entry named beta");
    hemo("hemo_inflow.prm",
         "    subsection platelet activation\n      set models = linear\n    end\n");
    check("activation without inflow", "hemo_inflow.prm", 2, "inflow boundaries");
    hemo("hemo_wall.prm",
         "    subsection platelet activation\n      set models = linear\n"
         "      set inflow boundaries = 0\n    end\n");
    check("activation inflow through a wall", "hemo_wall.prm", 2, "boundary id 0 has no");
    hemo("hemo_fct_q2.prm",
         "    subsection platelet activation\n      set models = linear\n"
         "      set inflow boundaries = 3\n      set degree = 2\n      set scheme = fct\n"
         "    end\n");
    check("flux-corrected activation with Q2 fields", "hemo_fct_q2.prm", 2, "needs 'degree' = 1");
    // Lagrangian particles: a malformed seed line, seeds all outside the fluid
    hemo("hemo_seed_line.prm",
         "    subsection platelet activation\n      set models = linear\n"
         "      set inflow boundaries = 3\n      subsection particles\n"
         "        set seed line = 0, 0 : 1, 1\n      end\n    end\n");
    check("malformed particle seed line",
          "hemo_seed_line.prm",
          2,
          "expected 'x0, y0 : x1, y1 : n'");
    hemo("hemo_seed_outside.prm",
         "    subsection platelet activation\n      set models = linear\n"
         "      set inflow boundaries = 3\n      subsection particles\n"
         "        set seed line = 5, 5 : 6, 6 : 4\n      end\n    end\n");
    check("particle seeds outside the fluid", "hemo_seed_outside.prm", 2, "no seed point lies");
    hemo("hemo_threshold.prm", "    set shear stress thresholds = 1, -2\n");
    check("negative shear stress threshold", "hemo_threshold.prm", 2, "thresholds");
    write("hemo_adapt.prm",
          fluid_scene +
            "  subsection mesh adaptation\n    set enable = true\n  end\n"
            "  subsection hemodynamics\n    subsection platelet activation\n"
            "      set models = linear\n      set inflow boundaries = 3\n    end\n  end\nend\n");
    check("activation with mesh adaptation", "hemo_adapt.prm", 2, "do not go together");
  }
  // shell dynamics scenes
  {
    const std::string dyn =
      replace(base_scene, "set problem = shell static", "set problem = shell dynamics") +
      "  set density = 1000\nend\nsubsection time integration\n  set end time = 0.01\n  set "
      "time step = 0.005\n";
    write("dyn_good.prm", dyn + "end\n");
    const auto [status, message] = run("--validate dyn_good.prm");
    dealii::deallog << "good dynamics scene: exit " << status << std::endl;
    VALVEFSI_CHECK(status == 0, "a valid dynamics scene must validate: " << message);
    write("dyn_density.prm", replace(dyn, "  set density = 1000\n", "") + "end\n");
    check("dynamics without density", "dyn_density.prm", 2, "needs a density > 0");
    write("dyn_body.prm", dyn + "  set bodies = shell, shell 4\nend\n");
    check("unknown body", "dyn_body.prm", 2, "unknown body 'shell 4'");
    write("dyn_curve.prm", dyn + "  set load curve = sin(t\nend\n");
    check("bad load curve", "dyn_curve.prm", 2, "error in the input");
    write("dyn_table.prm", dyn + "  set load curve file = nowhere.csv\nend\n");
    check("missing load curve table", "dyn_table.prm", 2, "nowhere.csv");
    write("dyn_exact.prm",
          dyn + "  subsection checks\n    set exact displacement = tip : uz : cos(t) : 0 : "
                "0.1\n  end\nend\n");
    check("exact check without monitor", "dyn_exact.prm", 2, "no monitor point 'tip'");
    write("dyn_contact.prm", dyn + "end\nsubsection contact\n  set response = bouncing\nend\n");
    check("unknown contact response", "dyn_contact.prm", 2, "bouncing");
    write("dyn_area.prm",
          dyn + "  subsection checks\n    set final contact area = 1e-3 : 0.1 : current\n  "
                "end\nend\n");
    check("malformed area check", "dyn_area.prm", 2, "final contact area");
    write("dyn_perturbation.prm",
          replace(dyn,
                  "set generator = rectangle",
                  "set generator = rectangle\n    set "
                  "perturbation = 0; sin(x; 0") +
            "end\n");
    check("bad mesh perturbation", "dyn_perturbation.prm", 2, "mesh/perturbation");
    write("dyn_restart.prm", dyn + "  set restart file = nowhere.bin\nend\n");
    check("missing checkpoint", "dyn_restart.prm", 2, "nowhere.bin");
    write("not_a_checkpoint.bin", "valvefsi\n");
    write("dyn_garbage.prm", dyn + "  set restart file = not_a_checkpoint.bin\nend\n");
    check("not a checkpoint", "dyn_garbage.prm", 2, "not a complete shell dynamics checkpoint");
    // a checkpoint of this scene, then a restart of a scene with another net from it
    std::filesystem::remove_all("checkpoint_output");
    write("dyn_checkpoint.prm",
          replace(dyn,
                  "set output directory = bad_output",
                  "set output directory = checkpoint_output") +
            "  set checkpoint interval = 0.005\nend\n");
    const auto written = run("dyn_checkpoint.prm");
    VALVEFSI_CHECK(written.first == 0 &&
                     std::filesystem::exists("checkpoint_output/checkpoint.bin"),
                   "a dynamics run with a checkpoint interval must write checkpoint.bin");
    write(
      "dyn_other_net.prm",
      replace(
        dyn,
        "set generator = rectangle",
        "set generator = rectangle\n    subsection rectangle\n      set subdivisions x = 6\n    end") +
        "  set restart file = checkpoint_output/checkpoint.bin\nend\n");
    check("checkpoint of another net", "dyn_other_net.prm", 2, "other bodies or nets");
  }
  // a flow that blows up: inviscid limit, a huge time step; the run must stop with status 3
  // and say what happened instead of writing NaN fields
  {
    std::string scene =
      replace(fluid_scene, "set kinematic viscosity = 0.01", "set kinematic viscosity = 1e-9");
    scene = replace(scene, "set time step = 0.01", "set time step = 5");
    scene = replace(scene, "set end time = 0.05", "set end time = 5000");
    scene = replace(scene, "set function = 1; 0", "set function = 100*sin(pi*x); 0");
    write("fluid_blowup.prm", scene + "end\n");
    std::filesystem::remove_all("bad_output");
    const auto [status, message] = run("fluid_blowup.prm");
    const bool explained         = message.find("not finite") != std::string::npos ||
                           message.find("did not converge") != std::string::npos;
    dealii::deallog << "blow-up: exit " << status << (explained ? ", explained" : "") << std::endl;
    VALVEFSI_CHECK(status == 3, "a blown-up flow must exit with status 3");
    VALVEFSI_CHECK(explained, "the message must say what failed: " << message);
  }
}
