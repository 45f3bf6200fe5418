// Checkpoint and restart of the fluid problem (scene level): the DFG 2D-1 channel (coarse mesh,
// Re 20, dt = 0.05) run to t = 2 without a stop, and run to t = 1 with a checkpoint (step 20)
// then continued to t = 2 in the same output directory from that checkpoint. monitor.csv
// (drag, lift, dp, energies, every step) and solver_log.csv (iterations, residuals) of the
// continued run must equal those of the run without a stop byte for byte, the .pvd series must
// list the same frames; once with one MPI rank and once with two (p4est save/load on two
// ranks). The checkpoint falls on a step where the ILU is rebuilt (every 10 steps), so the
// continued run is bitwise the same.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "scene_tools.h"

namespace
{
  const char *scene = R"(set dimension = 2
set problem   = fluid
set test mode = true
set output directory = OUTPUT
subsection fluid
  set kinematic viscosity = 1e-3
  subsection mesh
    set type               = channel with cylinder
    set initial refinement = 1
  end
  subsection time stepping
    set time step = 0.05
    set end time  = END
    CHECKPOINT
  end
  subsection boundary conditions
    set no slip       = 2, 3
    set traction free = 1
    subsection velocity 1
      set boundary ids = 0
      set function     = 4*Um*y*(H-y)/H^2; 0
      set constants    = Um = 0.3, H = 0.41
    end
  end
  subsection monitors
    set force boundaries   = 2
    set reference velocity = 0.2
    set reference length   = 0.1
    set pressure points    = 0.15, 0.2 ; 0.25, 0.2
  end
  subsection output
    set interval = 10
  end
end
)";

  using valvefsi_tests::read;
  using valvefsi_tests::replace;

  int
  run(const std::string &name,
      const std::string &output,
      const std::string &end,
      const std::string &checkpoint,
      const unsigned int ranks)
  {
    std::string text = scene;
    replace(text, "OUTPUT", output);
    replace(text, "END", end);
    replace(text, "CHECKPOINT", checkpoint);
    return valvefsi_tests::run_scene(name,
                                     text,
                                     ranks > 1 ? "mpirun -np " + std::to_string(ranks) + " " : "");
  }

  /// Time stamps of the frames of a .pvd series (-1 for a listed file that does not exist).
  std::vector<double>
  frames(const std::string &directory)
  {
    const std::string   text = read(directory + "/fluid.pvd");
    std::vector<double> stamps;
    for (auto p = text.find("timestep=\""); p != std::string::npos;
         p      = text.find("timestep=\"", p + 1))
      {
             const auto        f    = text.find("file=\"", p) + 6;
             const std::string file = text.substr(f, text.find('"', f) - f);
             stamps.push_back(
          std::filesystem::exists(directory + "/" + file) ? std::stod(text.substr(p + 10)) : -1.);
      }
    return stamps;
  }

  void
  check(const unsigned int ranks)
  {
    const std::string full = "full_np" + std::to_string(ranks),
                      stop = "stopped_np" + std::to_string(ranks);
    for (const auto &d : {full, stop})
      std::filesystem::remove_all(d);
    const int s_full = run(full, full, "2", "", ranks);
    const int s_half = run(stop, stop, "1", "set checkpoint interval = 20", ranks);
    VALVEFSI_CHECK(s_full == 0 && s_half == 0, "runs failed: exit " << s_full << " and " << s_half);
    VALVEFSI_CHECK(std::filesystem::exists(stop + "/checkpoint.state"), "no checkpoint written");
    const int s_rest =
      run(stop + "_continued", stop, "2", "set restart file = " + stop + "/checkpoint", ranks);
    VALVEFSI_CHECK(s_rest == 0, "the continued run failed: exit " << s_rest);

    const auto monitor_full = read(full + "/monitor.csv"), monitor = read(stop + "/monitor.csv");
    const auto log_full = read(full + "/solver_log.csv"), log = read(stop + "/solver_log.csv");
    const auto rows   = std::count(monitor_full.begin(), monitor_full.end(), '\n') - 1;
    const auto f_full = frames(full), f = frames(stop);
    dealii::deallog << ranks << " rank(s): stopped at t = 1 (step 20), continued to t = 2: "
                    << "monitor.csv " << (monitor == monitor_full ? "equals" : "differs from")
                    << " the run without a stop (" << rows << " rows), solver_log.csv "
                    << (log == log_full ? "equal" : "differs") << ", .pvd series "
                    << (f == f_full ? "equal" : "differ") << " (" << f_full.size() << " frames)"
                    << std::endl;
    VALVEFSI_CHECK(rows == 41 && monitor == monitor_full && log == log_full && f == f_full,
                   "the continued run differs from the run without a stop");
  }
} // namespace

int
main()
{
  initlog();
  check(1);
  check(2);

  // a restart file that does not exist: exit status 2 and a message that names it
  const int status = run("missing", "missing", "2", "set restart file = no/such/checkpoint", 1);
  const std::string log = read("missing.log");
  dealii::deallog << "missing restart file: exit " << status << ", message names the file: "
                  << (log.find("no/such/checkpoint.state") != std::string::npos ? "yes" : "no")
                  << std::endl;
  VALVEFSI_CHECK(status == 2 && log.find("no/such/checkpoint.state") != std::string::npos,
                 "a missing restart file is bad input");
}
