// A partitioned FSI step solves the shells several times with new fluid forces. With resting
// contacts held as constraints, a contact set that each solve revises gives the coupled map a
// memory: the result of a solve depends on the forces of the solves before it. With
// ShellDynamicsSettings::revise_in_repeated_solves = false (fsi/shell/contact set = fixed per
// step) the later solves keep the set of the first one.
//
// The coarse sphere resting on the pinned plate of tests/contact_sphere_plate_restitution.prm
// is stepped to t = 0.2 s (at rest), then one step is solved three times: with no extra force
// (A), with an upward pull of twice the sphere's weight on its bottom cap (B; within one step of
// 1 ms most of it goes into the inertia of the cap's control vertices, and the held force stays
// positive), and with no extra force again (C).
// Asserts: the held contacts carry the sphere's weight at rest (their vertical force G^T mu
// within 1 % of the weight, and equal to weight + M a + C v of the sphere to 1e-6); with the
// fixed set B and C keep A's pairs and C equals A (the map has no memory); the step accepted after
// C leaves no penetration deeper than 1e-3 of the touch distance. For the revised set the pairs of
// A, B and C and whether C differs from A are printed (measured: 20/22/20 pairs; C equals A again,
// the revisions found the same set).
#include <valvefsi/core/expression.h>

#include <valvefsi/contact/contact_bodies.h>
#include <valvefsi/contact/contact_parameters.h>
#include <valvefsi/shell/shell_dynamics.h>
#include <valvefsi/shell/shell_scene.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "../doc/benchmarks/benchmark_tools.h"
#include "tests.h"

using namespace valvefsi;

namespace
{
  struct Result
  {
    double      weight       = 0.; // of the sphere at t = 0.2 (N)
    double      balance      = 0.; // weight + M a + C v of the sphere in z at A
    double      contact_z    = 0.; // z force of the held pairs on the sphere at A
    double      held_force_A = 0., held_force_B = 0.; // sums of the multipliers
    std::size_t held_A = 0, held_B = 0, held_C = 0;
    double      max_u       = 0.;  // largest displacement at A
    double      difference  = 0.;  // max |u_C - u_A|
    double      penetration = -1.; // after accepting the step (fixed set only)
    double      touch       = 0.;
  };

  double
  sum(const std::vector<double> &v)
  {
    return std::accumulate(v.begin(), v.end(), 0.);
  }

  Result
  run(dealii::ParameterHandler &prm, const bool revise_repeated)
  {
    std::vector<shell::ShellScene>                  scenes;
    std::vector<std::unique_ptr<shell::ShellModel>> models;
    std::vector<shell::ShellModel *>                bodies;
    std::vector<const shell::ShellModel *>          const_bodies;
    std::vector<Eigen::VectorXd>                    mass, damping;
    for (const std::string section : {"shell", "shell 2"})
      {
        scenes.push_back(shell::parse_shell_body(prm, scene_directory(), section));
        models.push_back(std::make_unique<shell::ShellModel>(scenes.back().mesh,
                                                             scenes.back().material,
                                                             scenes.back().settings));
        Eigen::VectorXd m, c;
        shell::lumped_mass_and_damping(scenes.back(), *models.back(), m, c);
        mass.push_back(m);
        damping.push_back(c);
        bodies.push_back(models.back().get());
        const_bodies.push_back(models.back().get());
      }
    const auto                   load_curve = [](const double t) { return std::min(t / 0.1, 1.); };
    shell::ShellDynamicsSettings settings;
    settings.newmark.beta              = 0.3025;
    settings.newmark.gamma             = 0.6;
    settings.revise_in_repeated_solves = revise_repeated;
    shell::ShellDynamics dynamics(bodies, mass, damping, settings, load_curve);

    contact::ContactParameters   contact   = contact::parse_parameters(prm);
    double                       mean_edge = 0.;
    const contact::ContactBodies cb        = contact::make_contact_bodies(const_bodies,
                                                                   {"shell", "shell 2"},
                                                                   dynamics.solver(),
                                                                   contact.limit_surface,
                                                                   mean_edge);
    if (contact.settings.touch_distance == 0.)
      contact.settings.touch_distance = 0.02 * mean_edge;
    contact.response->initialize(cb, contact.settings);
    dynamics.set_coupling(contact.response.get());

    const auto         &solver = dynamics.solver();
    shell::DynamicState s0;
    s0.u.setZero(solver.n_dofs());
    s0.v.setZero(solver.n_dofs());
    dynamics.initialize(s0, 0.);
    const double dt = 1e-3;
    for (unsigned int step = 0; step < 200; ++step)
      dynamics.advance(dt); // throws if a step fails

    Result r;
    r.touch                     = contact.settings.touch_distance;
    const unsigned int n_sphere = models[0]->n_dofs();
    // body force per unit volume: g = f / rho; lumped masses per vertex
    const double g             = -scenes[0].settings.body_force[2] / scenes[0].density;
    r.weight                   = mass[0].sum() * g;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(solver.n_dofs());
    Eigen::VectorXd       pull = zero;
    {
      // an upward pull of twice the sphere's weight on its bottom cap (the reference
      // vertices within 0.03 of its lowest point; the contact patch's radius is about 0.065)
      const auto &X     = models[0]->get_mesh().vertices;
      double      z_min = X[0][2], cap_mass = 0.;
      for (const auto &x : X)
        z_min = std::min(z_min, x[2]);
      for (std::size_t v = 0; v < X.size(); ++v)
        if (X[v][2] < z_min + 0.03)
          cap_mass += mass[0][v];
      for (std::size_t v = 0; v < X.size(); ++v)
        if (X[v][2] < z_min + 0.03)
          pull[solver.offset(0) + 3 * v + 2] = 2. * r.weight * mass[0][v] / cap_mass;
    }

    if (std::getenv("VALVEFSI_TEST_LOG"))
      dynamics.set_log(&std::cerr, &std::cerr);
    dynamics.prepare_step(dt);
    VALVEFSI_CHECK(dynamics.solve_step(&zero), "solve A converges");
    const Eigen::VectorXd u_A = dynamics.displacement();
    r.held_A                  = dynamics.last_report().multipliers.size();
    r.held_force_A            = sum(dynamics.last_report().multipliers);
    {
      // the sphere's momentum balance in z: the contact force is its weight plus M a + C v
      // (the internal forces of a free net sum to zero)
      const shell::DynamicState &sA = dynamics.state();
      r.balance                     = r.weight;
      for (Eigen::Index v = 0; v < mass[0].size(); ++v)
        {
          const Eigen::Index i = solver.offset(0) + 3 * v + 2;
          r.balance += mass[0][v] * sA.a[i] + damping[0][v] * sA.v[i];
        }
      // the z force of the held pairs on the sphere: G^T mu summed over its z dofs
      std::vector<shell::StepConstraint> rows;
      contact.response->constraints(u_A, rows);
      const auto &mu = dynamics.last_report().multipliers;
      VALVEFSI_CHECK(rows.size() == mu.size(), "a multiplier per held pair");
      for (std::size_t j = 0; j < rows.size(); ++j)
        for (const auto &[dof, c] : rows[j].gradient)
          if (dof >= int(solver.offset(0)) && dof < int(solver.offset(0) + n_sphere) &&
              (dof - solver.offset(0)) % 3 == 2)
            r.contact_z += mu[j] * c;
    }
    VALVEFSI_CHECK(dynamics.solve_step(&pull), "solve B converges");
    r.held_B       = dynamics.last_report().multipliers.size();
    r.held_force_B = sum(dynamics.last_report().multipliers);
    VALVEFSI_CHECK(dynamics.solve_step(&zero), "solve C converges");
    const Eigen::VectorXd u_C = dynamics.displacement();
    r.held_C                  = dynamics.last_report().multipliers.size();
    r.max_u                   = u_A.cwiseAbs().maxCoeff();
    r.difference              = (u_C - u_A).cwiseAbs().maxCoeff();
    if (!revise_repeated)
      {
        dynamics.accept_step();
        r.penetration = contact.response->statistics().max_penetration_after;
      }
    return r;
  }
} // namespace

int
main()
{
  initlog();
  dealii::ParameterHandler prm;
  valvefsi_benchmarks::read_scene(prm,
                                  VALVEFSI_TESTS_DIR "/contact_sphere_plate_restitution.prm",
                                  {});
  const Result fixed   = run(prm, false);
  const Result revised = run(prm, true);

  dealii::deallog << std::setprecision(4) << "sphere weight " << fixed.weight << " N, held by "
                  << fixed.held_A << " pairs with multipliers summing to " << fixed.held_force_A
                  << " N" << std::endl;
  dealii::deallog << "sphere: weight + M a + C v in z " << fixed.balance
                  << " N, vertical force of the held pairs " << fixed.contact_z << " N"
                  << std::endl;
  const double weight_error  = std::abs(fixed.contact_z - fixed.weight) / fixed.weight;
  const double balance_error = std::abs(fixed.contact_z - fixed.balance) / fixed.weight;
  dealii::deallog << "held force / weight - 1: " << std::fixed << std::setprecision(2)
                  << 100. * weight_error << " %; momentum balance error / weight "
                  << (balance_error < 1e-6 ? std::string("< 1e-6") : std::to_string(balance_error))
                  << std::defaultfloat << std::endl;
  VALVEFSI_CHECK(fixed.held_A > 0, "the sphere rests on held contacts");
  VALVEFSI_CHECK(weight_error < 0.01, "the held contacts carry the sphere's weight");
  VALVEFSI_CHECK(balance_error < 1e-6, "the held contacts' force closes the momentum balance");

  dealii::deallog << "fixed set: pairs A/B/C " << fixed.held_A << "/" << fixed.held_B << "/"
                  << fixed.held_C << ", multipliers under the pull " << std::setprecision(3)
                  << fixed.held_force_B / fixed.weight << " x weight" << std::endl;
  dealii::deallog << "fixed set: max |u_C - u_A| / max |u| = " << std::scientific
                  << std::setprecision(1) << fixed.difference / fixed.max_u << std::defaultfloat
                  << std::endl;
  VALVEFSI_CHECK(fixed.held_B == fixed.held_A && fixed.held_C == fixed.held_A,
                 "the later solves keep the first solve's set");
  VALVEFSI_CHECK(fixed.difference <= 1e-8 * fixed.max_u, "the repeated solves have no memory");
  dealii::deallog << "fixed set: deepest penetration after the step / touch distance "
                  << (fixed.penetration / fixed.touch < 1e-6
                        ? std::string("< 1e-6")
                        : std::to_string(fixed.penetration / fixed.touch))
                  << std::endl;
  VALVEFSI_CHECK(fixed.penetration >= 0. && fixed.penetration <= 1e-3 * fixed.touch,
                 "no penetration after the step");

  dealii::deallog << "revised set: pairs A/B/C " << revised.held_A << "/" << revised.held_B << "/"
                  << revised.held_C << std::endl;
  dealii::deallog << "revised set: max |u_C - u_A| / max |u| "
                  << (revised.difference > 1e-6 * revised.max_u ? "> 1e-6" : "<= 1e-6")
                  << std::endl;
  return 0;
}
