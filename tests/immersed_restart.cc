// Checkpoint and restart with immersed surfaces (scene level): Taylor-Couette between an
// immersed rotating circle and a fixed one (coarse), run to t = 0.6 without a stop, and run to
// t = 0.3 with a checkpoint at step 30 (surface multipliers in checkpoint.immersed) then
// continued to t = 0.6 from it. monitor.csv (torques, forces, slips every step) and
// solver_log.csv of the continued run must equal those of the run without a stop byte for byte:
// the moving surface rebuilds the momentum preconditioner every step, so nothing of the
// stopped run's solver state is missing.
#include <algorithm>
#include <filesystem>

#include "scene_tools.h"

namespace
{
  const char *scene = R"(set dimension = 2
set problem   = fluid
set test mode = true
set output directory = OUTPUT
subsection fluid
  set kinematic viscosity = 0.1
  subsection mesh
    set type               = hyper rectangle
    set lower corner       = -0.75, -0.75
    set upper corner       = 0.75, 0.75
    set subdivisions       = 3, 3
    set initial refinement = 2
  end
  subsection time stepping
    set time step = 0.01
    set end time  = END
    CHECKPOINT
  end
  subsection boundary conditions
    set no slip = 0, 1, 2, 3
  end
end
subsection immersed
  subsection augmented lagrangian
    set penalty  = 100
    set grad-div = 1
  end
  subsection refinement
    set level = 3
  end
  subsection surface 1
    set type   = circle
    set name   = inner
    set radius = 0.25
    subsection motion
      set rotation angle = t
    end
  end
  subsection surface 2
    set type   = circle
    set name   = outer
    set radius = 0.5
  end
end
)";

  using valvefsi_tests::read;

  int
  run(const std::string &name,
      const std::string &output,
      const std::string &end,
      const std::string &checkpoint)
  {
    return valvefsi_tests::run_restart_scene(name, scene, output, end, checkpoint);
  }
} // namespace

int
main()
{
  initlog();
  for (const auto &d : {"full", "stopped"})
    std::filesystem::remove_all(d);
  const int s_full = run("full", "full", "0.6", "");
  const int s_half = run("stopped", "stopped", "0.3", "set checkpoint interval = 30");
  VALVEFSI_CHECK(s_full == 0 && s_half == 0, "runs failed: exit " << s_full << " and " << s_half);
  VALVEFSI_CHECK(std::filesystem::exists("stopped/checkpoint.immersed"),
                 "no immersed state in the checkpoint");
  const int s_rest = run("continued", "stopped", "0.6", "set restart file = stopped/checkpoint");
  VALVEFSI_CHECK(s_rest == 0, "the continued run failed: exit " << s_rest);
  VALVEFSI_CHECK(valvefsi_tests::restart_matches("full", "stopped", "t = 0.3 (step 30)", "0.6", 61),
                 "the continued run differs from the run without a stop");

  // a checkpoint without the immersed state is refused with exit 2
  std::filesystem::remove("stopped/checkpoint.immersed");
  const int status = run("no_state", "stopped", "0.6", "set restart file = stopped/checkpoint");
  const std::string text = read("no_state.log");
  dealii::deallog << "checkpoint without checkpoint.immersed: exit " << status
                  << ", message names it: "
                  << (text.find("checkpoint.immersed") != std::string::npos ? "yes" : "no")
                  << std::endl;
  VALVEFSI_CHECK(status == 2 && text.find("checkpoint.immersed") != std::string::npos,
                 "a missing immersed state is bad input");
}
