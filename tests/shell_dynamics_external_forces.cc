// shell::ShellDynamics driven from outside: the dynamic cantilever of
// tests/shell_dynamic_cantilever.prm, built through the library, with its surface load taken out
// of the model and applied instead as external nodal forces (the consistent nodal vector of that
// load times the load curve) in prepare_step / solve_step / accept_step. It must follow the
// scene's run to round-off (tip displacement at every step; the scene's monitor.csv and a
// ShellDynamics run of the unmodified model), solve_step must be repeatable bit for bit, and
// the energy account must balance with the work of the external forces in it; with
// generalized-alpha too.
#include <valvefsi/core/csv.h>
#include <valvefsi/core/expression.h>

#include <valvefsi/shell/shell_dynamics.h>
#include <valvefsi/shell/shell_scene.h>

#include <algorithm>
#include <cmath>

#include "../doc/benchmarks/benchmark_tools.h"
#include "tests.h"

using namespace valvefsi;

namespace
{
  struct History
  {
    std::vector<double> tip;           // uz of the monitor point at every step (step 0 first)
    std::vector<double> drift;         // |E_total - E_0| at every step
    double              E_ref    = 0.; // largest kinetic, strain or initial energy
    double              work     = 0.; // work of the loads and external forces at the end
    double              repeat_u = -1., repeat_v = -1., repeat_a = -1.; // of two solves
    double              newmark_v = -1., newmark_a = -1.; // set_displacement vs the solve
  };

  double
  max_abs_difference(const Eigen::VectorXd &a, const Eigen::VectorXd &b)
  {
    return (a - b).cwiseAbs().maxCoeff();
  }

  /// Run the cantilever of @p scene with model settings @p model_settings; with @p forces
  /// the external nodal forces lambda(t) forces are applied through solve_step().
  History
  run(const shell::ShellScene    &scene,
      const shell::ShellSettings &model_settings,
      dealii::ParameterHandler   &prm,
      const Eigen::VectorXd      *forces,
      const unsigned int          repeat_at       = 0,
      const double                spectral_radius = -1.)
  {
    shell::ShellModel     model(scene.mesh, scene.material, model_settings);
    const Eigen::VectorXd area = model.lumped_vertex_areas();
    const double          h    = scene.settings.thickness;
    Eigen::VectorXd       mass = scene.density * h * area, damping = scene.damping * area;
    const auto           &mesh = model.get_mesh();
    for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
      if (mesh.ghost_vertex.empty() || !mesh.ghost_vertex[v])
        damping[v] += scene.nodal_damping;

    prm.enter_subsection("time integration");
    shell::ShellDynamicsSettings settings;
    settings.newmark.beta             = prm.get_double("beta");
    settings.newmark.gamma            = prm.get_double("gamma");
    settings.newmark.max_iterations   = prm.get_integer("max iterations");
    settings.newmark.tolerance        = prm.get_double("tolerance");
    settings.newmark.backtrack_growth = prm.get_double("backtrack growth");
    settings.max_cuts                 = prm.get_integer("max step cuts");
    if (spectral_radius >= 0.)
      {
        // generalized-alpha as the problem derives it from the spectral radius
        auto        &n   = settings.newmark;
        const double rho = spectral_radius;
        n.alpha_m        = (2. * rho - 1.) / (rho + 1.);
        n.alpha_f        = rho / (rho + 1.);
        n.gamma          = 0.5 - n.alpha_m + n.alpha_f;
        n.beta           = 0.25 * std::pow(1. - n.alpha_m + n.alpha_f, 2);
        // Newton to round-off: the force scale of the convergence test counts the surface load
        // only where the model has it, so with the default 1e-8 the two runs stop at iterates
        // 1.4e-10 of max |w| apart (with Newmark both reach round-off in the same iterations)
        n.tolerance = 1e-13;
      }
    const double                                     dt       = prm.get_double("time step");
    const double                                     end_time = prm.get_double("end time");
    const std::shared_ptr<dealii::FunctionParser<1>> curve =
      parse_function<1>(prm.get("load curve"), 1, "t", false, "load curve");
    prm.leave_subsection();
    const auto load_curve = [curve](double t) { return curve->value(dealii::Point<1>(t)); };

    shell::ShellDynamics dynamics({&model}, {mass}, {damping}, settings, load_curve);
    shell::DynamicState  s0;
    s0.u = model.l2_projection(scene.initial_displacement);
    s0.v.setZero(model.n_dofs());
    for (const auto &[dof, value] : model.constrained_dofs())
      s0.u[dof] = load_curve(0.) * value, s0.v[dof] = 0.;
    Eigen::VectorXd f;
    if (forces)
      f = load_curve(0.) * *forces;
    dynamics.initialize(s0, 0., forces ? &f : nullptr);

    const int    tip = model.nearest_vertex(scene.monitors.at(0).position);
    History      r;
    const double E0 = dynamics.energy().total();
    r.E_ref         = std::abs(E0);
    auto sample     = [&]() {
      const shell::EnergyAccount e = dynamics.energy();
      r.tip.push_back((model.limit_point(tip, dynamics.displacement()) -
                       model.limit_point(tip, Eigen::VectorXd()))[2]);
      r.drift.push_back(std::abs(e.total() - E0));
      r.E_ref = std::max({r.E_ref, e.kinetic, e.strain});
      r.work  = e.external_work + e.external_force_work;
    };
    sample();
    const unsigned int n_steps = std::max(1., std::round(end_time / dt));
    for (unsigned int step = 1; step <= n_steps; ++step)
      {
        if (!forces)
          dynamics.advance(dt);
        else
          {
            dynamics.prepare_step(dt);
            f = load_curve(dynamics.time() + dt) * *forces;
            VALVEFSI_CHECK(dynamics.solve_step(&f), "Newton converges at step " << step);
            if (step == repeat_at)
              {
                // the same prepared step solved again gives the same state, bit for bit;
                // and its displacement set as a trial state gives its v and a by Newmark
                const shell::DynamicState first = dynamics.state();
                VALVEFSI_CHECK(dynamics.solve_step(&f), "Newton converges again");
                r.repeat_u = max_abs_difference(first.u, dynamics.displacement());
                r.repeat_v = max_abs_difference(first.v, dynamics.velocity());
                r.repeat_a = max_abs_difference(first.a, dynamics.acceleration());
                const shell::DynamicState second = dynamics.state();
                dynamics.set_displacement(second.u);
                r.newmark_v = max_abs_difference(second.v, dynamics.velocity());
                r.newmark_a = max_abs_difference(second.a, dynamics.acceleration());
                VALVEFSI_CHECK(dynamics.solve_step(&f), "Newton converges a third time");
              }
            dynamics.accept_step();
          }
        sample();
      }
    return r;
  }
} // namespace

int
main()
{
  initlog();
  dealii::ParameterHandler prm;
  const std::string        dir = "scene_run";
  valvefsi_benchmarks::read_scene(prm,
                                  VALVEFSI_TESTS_DIR "/shell_dynamic_cantilever.prm",
                                  {valvefsi_benchmarks::Override{"", "output directory", dir}});
  valvefsi_benchmarks::run_quietly(prm, "shell_dynamic_cantilever", dir);
  const auto scene_table = read_csv_table(dir + "/monitor.csv");
  VALVEFSI_CHECK(scene_table.count("tip_uz"), "the scene's monitor.csv has tip_uz");
  const std::vector<double> &scene_tip = scene_table.at("tip_uz");

  const shell::ShellScene scene = shell::parse_shell_body(prm, scene_directory(), "shell");
  VALVEFSI_CHECK(scene.settings.surface_load, "the cantilever scene has a surface load");

  // the consistent nodal vector of the surface load: the load vectors of the model with and
  // without it (dead load, so at any u)
  shell::ShellSettings unloaded = scene.settings;
  unloaded.surface_load         = nullptr;
  Eigen::VectorXd surface_load;
  {
    const shell::ShellModel with(scene.mesh, scene.material, scene.settings);
    const shell::ShellModel without(scene.mesh, scene.material, unloaded);
    const Eigen::VectorXd   u = Eigen::VectorXd::Zero(with.n_dofs());
    Eigen::VectorXd         R, dR_with, dR_without;
    with.assemble(u, 1., R, nullptr, &dR_with);
    without.assemble(u, 1., R, nullptr, &dR_without);
    surface_load = dR_without - dR_with; // R = F_int - lambda F_ext
  }
  dealii::deallog << "surface load: total force z " << std::setprecision(6) << surface_load.sum()
                  << std::endl;

  const History loaded = run(scene, scene.settings, prm, nullptr);
  const History driven = run(scene, unloaded, prm, &surface_load, 60);

  double w_max = 0.;
  for (const double w : loaded.tip)
    w_max = std::max(w_max, std::abs(w));
  VALVEFSI_CHECK(scene_tip.size() == loaded.tip.size() && driven.tip.size() == loaded.tip.size(),
                 "monitor rows: scene " << scene_tip.size() << ", surface load "
                                        << loaded.tip.size() << ", nodal forces "
                                        << driven.tip.size());
  double scene_difference = 0., driven_difference = 0.;
  for (unsigned int i = 0; i < loaded.tip.size(); ++i)
    {
      scene_difference  = std::max(scene_difference, std::abs(loaded.tip[i] - scene_tip[i]));
      driven_difference = std::max(driven_difference, std::abs(driven.tip[i] - loaded.tip[i]));
    }
  dealii::deallog << loaded.tip.size() << " steps (with step 0), max |w_tip| = " << w_max
                  << std::endl;
  dealii::deallog << "ShellDynamics with the surface load vs the scene's monitor.csv (12 digits): "
                  << "max |dw| / max |w| = " << std::scientific << std::setprecision(1)
                  << scene_difference / w_max << std::defaultfloat << std::endl;
  dealii::deallog << "external nodal forces vs the surface load: max |dw| / max |w| = "
                  << std::scientific << std::setprecision(1) << driven_difference / w_max
                  << std::defaultfloat << std::endl;
  VALVEFSI_CHECK(scene_difference <= 1e-10 * w_max, "the stepper reproduces the scene");
  VALVEFSI_CHECK(driven_difference <= 1e-10 * w_max,
                 "external nodal forces reproduce the surface load");

  dealii::deallog << "solve_step twice from the same prepared state: max |du| = " << driven.repeat_u
                  << ", |dv| = " << driven.repeat_v << ", |da| = " << driven.repeat_a << std::endl;
  VALVEFSI_CHECK(driven.repeat_u == 0. && driven.repeat_v == 0. && driven.repeat_a == 0.,
                 "solve_step is repeatable");
  dealii::deallog << "set_displacement(u of the solve): max |dv| = " << driven.newmark_v
                  << ", |da| = " << driven.newmark_a << std::endl;
  VALVEFSI_CHECK(driven.newmark_v == 0. && driven.newmark_a == 0.,
                 "set_displacement gives the solve's velocity and acceleration");

  // energy: the work of loads plus external forces is that of the loads with the surface load,
  // and kinetic + strain energy follow it within the scheme's drift
  const double drift_loaded = *std::max_element(loaded.drift.begin(), loaded.drift.end());
  const double drift_driven = *std::max_element(driven.drift.begin(), driven.drift.end());
  dealii::deallog << "work of loads and external forces at the end: " << std::setprecision(8)
                  << driven.work << " (with the surface load in the model: " << loaded.work << ")"
                  << std::endl;
  dealii::deallog << "max energy drift relative to " << std::setprecision(6) << loaded.E_ref << ": "
                  << std::scientific << std::setprecision(3) << drift_driven / driven.E_ref
                  << " (surface load: " << drift_loaded / loaded.E_ref << ")" << std::defaultfloat
                  << std::endl;
  VALVEFSI_CHECK(std::abs(driven.work - loaded.work) <= 1e-10 * std::abs(loaded.work),
                 "the work of the external forces is counted");
  VALVEFSI_CHECK(std::abs(drift_driven - drift_loaded) <= 1e-8 * loaded.E_ref &&
                   drift_driven <= 0.01 * driven.E_ref,
                 "the energy balances within the scheme's drift");

  // generalized-alpha: the external forces enter at (1 - alpha_f) f_{n+1} + alpha_f f_n, as
  // the load factor does
  const History alpha_loaded     = run(scene, scene.settings, prm, nullptr, 0, 0.8);
  const History alpha_driven     = run(scene, unloaded, prm, &surface_load, 0, 0.8);
  double        alpha_difference = 0., alpha_max = 0.;
  for (unsigned int i = 0; i < alpha_loaded.tip.size(); ++i)
    {
      alpha_difference =
        std::max(alpha_difference, std::abs(alpha_driven.tip[i] - alpha_loaded.tip[i]));
      alpha_max = std::max(alpha_max, std::abs(alpha_loaded.tip[i]));
    }
  dealii::deallog << "generalized-alpha (spectral radius 0.8): external nodal forces vs the "
                  << "surface load: max |dw| / max |w| = " << std::scientific
                  << std::setprecision(1) << alpha_difference / alpha_max << std::defaultfloat
                  << "; work " << std::setprecision(8) << alpha_driven.work << " vs "
                  << alpha_loaded.work << std::endl;
  VALVEFSI_CHECK(alpha_driven.tip.size() == alpha_loaded.tip.size() &&
                   alpha_difference <= 1e-10 * alpha_max &&
                   // the two runs stop their Newton iterations at different iterates within
                   // the tolerance: the works differ by 2.2e-10 relative since the effective
                   // stiffness is filled into a planned pattern (trajectories by 1.2e-12)
                   std::abs(alpha_driven.work - alpha_loaded.work) <=
                     1e-9 * std::abs(alpha_loaded.work),
                 "generalized-alpha with external nodal forces reproduces the surface load");
  return 0;
}
