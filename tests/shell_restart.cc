// Checkpoint and restart of the shell dynamics problem: a run stopped at t1 with a checkpoint
// and continued from it to t2 must end in the state of the run that went to t2 without a stop
// (same monitor rows bit for bit: displacements, energies, contact statistics). Two scenes,
// one per contact response with a state of its own: the coarse sphere on the pinned plate with
// penalty contact (watched pairs keep their sides from step to step; the checkpoint falls while
// 4 nodes are in contact) and the sphere-sphere impact with restitution e = 1 (the unpaid
// projection energy carried to later impacts).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "tests.h"
#include <sys/wait.h>

namespace
{
  std::string
  read(const std::string &file)
  {
    std::ifstream      in(file);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  void
  replace(std::string &text, const std::string &from, const std::string &to)
  {
    const auto pos = text.find(from);
    VALVEFSI_CHECK(pos != std::string::npos, "the scene has no line '" << from << "'");
    text.replace(pos, from.size(), to);
  }

  int
  run(const std::string &scene, const std::string &text)
  {
    std::ofstream(scene + ".prm") << text;
    const std::string command =
      std::string(VALVEFSI_EXECUTABLE) + " " + scene + ".prm > " + scene + ".log 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  /// The data rows of monitor.csv from time t on.
  std::vector<std::string>
  rows_from(const std::string &directory, const double t)
  {
    std::ifstream            in(directory + "/monitor.csv");
    std::string              line;
    std::vector<std::string> rows;
    std::getline(in, line); // header
    while (std::getline(in, line))
      if (std::stod(line.substr(0, line.find(','))) >= t - 1e-12)
        rows.push_back(line);
    return rows;
  }

  /// Column @p name of the first row of monitor.csv at or after time t.
  double
  value_at(const std::string &directory, const std::string &name, const double t)
  {
    std::ifstream in(directory + "/monitor.csv");
    std::string   header;
    std::getline(in, header);
    std::stringstream        h(header);
    std::string              key;
    std::vector<std::string> keys;
    while (std::getline(h, key, ','))
      keys.push_back(key);
    const auto rows = rows_from(directory, t);
    VALVEFSI_CHECK(!rows.empty(), directory << "/monitor.csv has no row at t >= " << t);
    std::stringstream r(rows.front());
    std::string       value;
    for (const auto &k : keys)
      if (std::getline(r, value, ',') && k == name)
        return std::stod(value);
    VALVEFSI_CHECK(false, "monitor.csv has no column " << name);
    return 0.;
  }

  void
  check_restart(const std::string &name,
                std::string        scene,
                const std::string &end_line,
                const double       t1,
                const double       t2)
  {
    replace(scene, end_line, "set end time = " + std::to_string(t2));
    // the scene's own output directory line, replaced per run
    const auto from = scene.find("set output directory");
    VALVEFSI_CHECK(from != std::string::npos, name << ": the scene sets no output directory");
    scene.replace(from, scene.find('\n', from) - from, "set output directory = " + name + "_full");
    std::string half = scene, rest = scene;
    replace(half,
            "set end time = " + std::to_string(t2),
            "set end time = " + std::to_string(t1) +
              "\n  set checkpoint interval = " + std::to_string(t1));
    replace(half,
            "set output directory = " + name + "_full",
            "set output directory = " + name + "_half");
    replace(rest,
            "set end time = " + std::to_string(t2),
            "set end time = " + std::to_string(t2) + "\n  set restart file = " + name +
              "_half/checkpoint.bin");
    replace(rest,
            "set output directory = " + name + "_full",
            "set output directory = " + name + "_restart");
    for (const auto &d : {"_full", "_half", "_restart"})
      std::filesystem::remove_all(name + d);

    // exit status 4 is a failed check of the scene (its bounds are set for its full length)
    const int s_full = run(name + "_full", scene);
    const int s_half = run(name + "_half", half);
    VALVEFSI_CHECK(std::filesystem::exists(name + "_half/checkpoint.bin"),
                   name << ": no checkpoint written (exit " << s_half << ")");
    const int s_rest = run(name + "_restart", rest);
    VALVEFSI_CHECK((s_full == 0 || s_full == 4) && s_full == s_rest,
                   name << ": exit status " << s_full << " without a stop, " << s_rest
                        << " restarted");

    // the steps after the stop (the restarted run's first row repeats the state at the stop,
    // with no Newton iterations)
    const double after     = t1 + 1e-9;
    const auto   full      = rows_from(name + "_full", after);
    const auto   restarted = rows_from(name + "_restart", after);
    VALVEFSI_CHECK(full.size() == restarted.size() && full.size() > 1,
                   name << ": " << full.size() << " rows from t1 without a stop, "
                        << restarted.size() << " restarted");
    unsigned int differing = 0;
    for (unsigned int i = 0; i < full.size(); ++i)
      differing += full[i] != restarted[i];
    const int at_stop = int(value_at(name + "_full", "active_contacts", t1));
    const int at_end  = int(value_at(name + "_full", "active_contacts", t2));
    dealii::deallog << name << ": stop at t = " << t1 << " (" << at_stop
                    << " active contacts), end at t = " << t2 << " (" << at_end << "), "
                    << full.size() << " monitor rows compared, " << differing << " differ"
                    << std::endl;
    VALVEFSI_CHECK(differing == 0,
                   name << ": the restarted run differs in " << differing << " rows");
    VALVEFSI_CHECK(at_stop > 0 && at_end > 0,
                   name << ": no contact at the stop or the end, the test would not test it");
  }
} // namespace

int
main()
{
  initlog();
  check_restart("penalty",
                read(std::string(VALVEFSI_TESTS_DIR) + "/contact_sphere_plate_penalty.prm"),
                "set end time        = 0.15",
                0.025,
                0.04);
  check_restart("restitution",
                read(std::string(VALVEFSI_TESTS_DIR) + "/contact_sphere_sphere.prm"),
                "set end time        = 0.03",
                0.01,
                0.02);
}
