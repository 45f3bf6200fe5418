// Checkpoint and restart of the shell dynamics problem: a run stopped at t1 with a checkpoint
// and continued from it to t2 must end in the state of the run that went to t2 without a stop
// (same monitor rows bit for bit: displacements, energies, contact statistics). Two scenes,
// one per contact response with a state of its own: the coarse sphere on the pinned plate with
// penalty contact (watched pairs keep their sides from step to step; the checkpoint falls while
// 4 nodes are in contact) and the sphere-sphere impact with restitution e = 1 (the unpaid
// projection energy carried to later impacts).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "scene_tools.h"

namespace
{
  using valvefsi_tests::read;
  using valvefsi_tests::replace;

  int
  run(const std::string &scene, const std::string &text)
  {
    return valvefsi_tests::run_scene(scene, text);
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

    // the same restart into the stopped run's own directory continues its files: monitor.csv
    // and the .pvd series must then be those of the run without a stop, from t = 0
    std::string resume = rest;
    replace(resume,
            "set output directory = " + name + "_restart",
            "set output directory = " + name + "_half");
    const int s_resume = run(name + "_half", resume);
    VALVEFSI_CHECK(s_resume == s_full, name << ": exit status " << s_resume << " resumed");
    const auto whole = read(name + "_full/monitor.csv"), resumed = read(name + "_half/monitor.csv");
    // the time stamps of a .pvd series; a file it lists that does not exist or is listed twice
    // counts as -1
    const auto series = [](const std::string &pvd) {
      const std::string        text = read(pvd), dir = pvd.substr(0, pvd.rfind('/') + 1);
      std::vector<double>      stamps;
      std::vector<std::string> files;
      for (auto p = text.find("timestep=\""); p != std::string::npos;
           p      = text.find("timestep=\"", p + 1))
        {
               const auto        f    = text.find("file=\"", p) + 6;
               const std::string file = text.substr(f, text.find('"', f) - f);
               const bool        ok   = std::filesystem::exists(dir + file) &&
                               std::find(files.begin(), files.end(), file) == files.end();
               files.push_back(file);
               stamps.push_back(ok ? std::stod(text.substr(p + 10)) : -1.);
        }
      return stamps;
    };
    std::string pvd_name;
    for (const auto &e : std::filesystem::directory_iterator(name + "_full"))
      if (e.path().extension() == ".pvd")
        pvd_name = e.path().filename().string();
    const std::vector<double> frames_whole   = series(name + "_full/" + pvd_name);
    std::vector<double>       frames_resumed = series(name + "_half/" + pvd_name);
    // the stopped run wrote its last state as a frame; the run without a stop may not have
    const auto stop_frame       = std::find_if(frames_resumed.begin(),
                                         frames_resumed.end(),
                                         [&](double x) { return std::abs(x - t1) < 1e-12; });
    const bool extra_stop_frame = stop_frame != frames_resumed.end() &&
                                  std::none_of(frames_whole.begin(),
                                               frames_whole.end(),
                                               [&](double x) { return std::abs(x - t1) < 1e-12; });
    if (extra_stop_frame)
      frames_resumed.erase(stop_frame);
    const auto n_rows = std::count(whole.begin(), whole.end(), '\n') - 1;
    dealii::deallog << name << ": resumed in the stopped run's directory: monitor.csv "
                    << (resumed == whole ? "equals" : "differs from") << " the run without a stop ("
                    << n_rows << " rows); .pvd series "
                    << (frames_resumed == frames_whole ? "equal" : "differ") << " ("
                    << frames_whole.size() << " frames"
                    << (extra_stop_frame ? ", and the stopped run's last state" : "") << ")"
                    << std::endl;
    VALVEFSI_CHECK(resumed == whole && frames_resumed == frames_whole && n_rows > 2,
                   name << ": the resumed series differ from the run without a stop");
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
