// Rigid walls as penalty obstacles of the contact nodes (contact/rigid_walls.h).
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/parameters.h>

#include <valvefsi/contact/rigid_walls.h>

#include <deal.II/base/parameter_handler.h>

#include <Eigen/Dense>

#include <cmath>
#include <sstream>

namespace valvefsi
{
  namespace contact
  {
    void
    declare_wall_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.enter_subsection("wall");
      prm.declare_entry("shape",
                        "none",
                        Selection("none|plane|cylinder inside|cylinder outside"),
                        "A rigid wall the shells' contact nodes cannot pass (a penalty, next to "
                        "the contact response): plane (nodes stay on the side the normal "
                        "points to), cylinder inside (nodes stay inside, a vessel wall), "
                        "cylinder outside (nodes stay outside, a rod). Nodes whose own vertex is "
                        "prescribed (an attachment) are left out.");
      prm.declare_entry("point", "0, 0, 0", Anything(), "A point of the plane or of the axis.");
      prm.declare_entry("direction",
                        "1, 0, 0",
                        Anything(),
                        "Plane: its normal, pointing to the free side; cylinder: its axis.");
      prm.declare_entry("radius", "0", Double(0.), "Cylinder radius (m).");
      prm.declare_entry("stiffness",
                        "0",
                        Double(0.),
                        "Penalty per unit area and unit penetration k (Pa/m): a node of lumped "
                        "area A that is behind the wall by g is pushed back by k A g (energy "
                        "k A g^2 / 2). At rest a load p per area penetrates by p / k; a node "
                        "of mass per area rho h rebounds after pi sqrt(rho h / k).");
      prm.declare_entry("clearance",
                        "0",
                        Double(0.),
                        "The wall acts this far in front of its surface (m): a plane moved "
                        "along its normal, a cylinder radius reduced (inside) or enlarged "
                        "(outside).");
      prm.declare_entry("surface",
                        "limit",
                        Selection("limit|control net"),
                        "The nodes the wall acts on: the limit points of the control vertices "
                        "(the surface an immersed shell puts into the flow) or the control "
                        "vertices.");
      prm.leave_subsection();
    }

    WallSettings
    parse_wall_parameters(dealii::ParameterHandler &prm)
    {
      WallSettings w;
      prm.enter_subsection("wall");
      w.shape         = prm.get("shape");
      w.point         = parse_vector(prm.get("point"), "contact/wall/point");
      w.direction     = parse_vector(prm.get("direction"), "contact/wall/direction");
      w.radius        = prm.get_double("radius");
      w.stiffness     = prm.get_double("stiffness");
      w.clearance     = prm.get_double("clearance");
      w.limit_surface = prm.get("surface") == "limit";
      prm.leave_subsection();
      if (!w.active())
        return w;
      if (!(w.direction.norm() > 0.))
        throw InputError("contact/wall/direction: must not be the zero vector");
      if (!(w.stiffness > 0.))
        throw InputError("contact/wall/stiffness: a wall (shape = " + w.shape +
                         ") needs a stiffness > 0");
      if (w.shape != "plane")
        {
          if (!(w.radius > 0.))
            throw InputError("contact/wall/radius: a cylinder wall needs a radius > 0");
          if (w.shape == "cylinder inside" && !(w.clearance < w.radius))
            throw InputError("contact/wall/clearance: must be smaller than the radius of a "
                             "cylinder inside");
        }
      return w;
    }

    std::unique_ptr<RigidWalls>
    make_rigid_walls(const WallSettings                           &settings,
                     const std::vector<const shell::ShellModel *> &models,
                     const std::vector<std::string>               &body_names,
                     const shell::NewmarkSolver                   &solver,
                     shell::StepCoupling                          *inner)
    {
      if (!settings.active())
        return nullptr;
      double mean_edge = 0.;
      return std::make_unique<RigidWalls>(
        settings,
        make_contact_bodies(models, body_names, solver, settings.limit_surface, mean_edge),
        inner);
    }

    RigidWalls::RigidWalls(const WallSettings &s, ContactBodies b, shell::StepCoupling *in)
      : settings(s)
      , shape(s.shape == "plane"             ? Shape::plane
              : s.shape == "cylinder inside" ? Shape::cylinder_inside
                                             : Shape::cylinder_outside)
      , unit(s.direction.normalized())
      , bodies(std::move(b))
      , inner(in)
    {
      for (int i = 0; i < int(bodies.reference.size()); ++i)
        if (!bodies.fixed[i])
          nodes.push_back(i);
    }

    double
    RigidWalls::gap(const Eigen::Vector3d &x, Eigen::Vector3d &g, Eigen::Matrix3d &H) const
    {
      const Eigen::Vector3d y = x - settings.point;
      if (shape == Shape::plane)
        {
          g = -unit;
          H.setZero();
          return settings.clearance - y.dot(unit);
        }
      // cylinder: r the distance from the axis, e its direction
      const Eigen::Vector3d y_perp = y - y.dot(unit) * unit;
      const double          r      = y_perp.norm();
      if (!(r > 1e-12 * settings.radius))
        {
          // on the axis (only a cylinder outside can act here): push along any normal
          g = unit.unitOrthogonal();
          H.setZero();
          if (shape == Shape::cylinder_inside)
            return -(settings.radius - settings.clearance);
          g = -g;
          return settings.radius + settings.clearance;
        }
      const Eigen::Vector3d e = y_perp / r;
      // d r / dx = e, d^2 r / dx^2 = (I - a a^T - e e^T) / r
      const Eigen::Matrix3d P =
        (Eigen::Matrix3d::Identity() - unit * unit.transpose() - e * e.transpose()) / r;
      if (shape == Shape::cylinder_inside)
        {
          g = e;
          H = P;
          return r - (settings.radius - settings.clearance);
        }
      g = -e;
      H = -P;
      return settings.radius + settings.clearance - r;
    }

    double
    RigidWalls::evaluate(const Eigen::VectorXd               &u,
                         Eigen::VectorXd                     *residual,
                         std::vector<Eigen::Triplet<double>> *triplets,
                         Statistics                          *statistics) const
    {
      double          energy = 0.;
      Eigen::Vector3d dg;
      Eigen::Matrix3d H;
      if (statistics)
        *statistics = Statistics();
      for (const int i : nodes)
        {
          const Eigen::Vector3d x = bodies.reference[i] + bodies.value(u, i);
          const double          g = gap(x, dg, H);
          if (!(g > 0.))
            continue;
          const double k = settings.stiffness * bodies.area[i];
          energy += 0.5 * k * g * g;
          if (statistics)
            {
              ++statistics->active;
              statistics->max_penetration = std::max(statistics->max_penetration, g);
            }
          if (residual)
            bodies.scatter(*residual, i, k * g * dg);
          if (triplets)
            {
              const Eigen::Matrix3d K = k * (dg * dg.transpose() + g * H);
              for (const auto &a : bodies.stencil[i])
                for (const auto &c : bodies.stencil[i])
                  for (int p = 0; p < 3; ++p)
                    for (int q = 0; q < 3; ++q)
                      triplets->emplace_back(a.dof + p, c.dof + q, a.w * c.w * K(p, q));
            }
        }
      if (statistics)
        statistics->stored = energy;
      return energy;
    }

    void
    RigidWalls::set_displacement(const Eigen::VectorXd &u)
    {
      evaluate(u, nullptr, nullptr, &stats);
      deepest = std::max(deepest, stats.max_penetration);
    }

    std::string
    RigidWalls::description() const
    {
      std::ostringstream s;
      const auto         vec = [&](const Eigen::Vector3d &v) {
        std::ostringstream t;
        t << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
        return t.str();
      };
      if (settings.shape == "plane")
        s << "plane through " << vec(settings.point) << " with normal " << vec(unit);
      else
        s << settings.shape << " of radius " << settings.radius << " about the axis through "
          << vec(settings.point) << " along " << vec(unit);
      s << ", stiffness " << settings.stiffness << " Pa/m, clearance " << settings.clearance
        << ", on " << nodes.size() << (settings.limit_surface ? " limit points" : " vertices");
      return s.str();
    }

    void
    RigidWalls::begin_step(const Eigen::VectorXd &u_old, const Eigen::VectorXd &external_force)
    {
      if (inner)
        inner->begin_step(u_old, external_force);
    }

    bool
    RigidWalls::predict(const Eigen::VectorXd &u,
                        Eigen::VectorXd       &v,
                        const Eigen::VectorXd &a,
                        const double           dt)
    {
      return inner ? inner->predict(u, v, a, dt) : false;
    }

    void
    RigidWalls::add_forces(const Eigen::VectorXd               &u,
                           Eigen::VectorXd                     &residual,
                           std::vector<Eigen::Triplet<double>> *triplets)
    {
      if (inner)
        inner->add_forces(u, residual, triplets);
      evaluate(u, &residual, triplets, nullptr);
    }

    bool
    RigidWalls::has_constraints() const
    {
      return inner && inner->has_constraints();
    }

    double
    RigidWalls::constraint_tolerance() const
    {
      return inner ? inner->constraint_tolerance() : 0.;
    }

    void
    RigidWalls::constraints(const Eigen::VectorXd &u, std::vector<shell::StepConstraint> &rows)
    {
      if (inner)
        inner->constraints(u, rows);
      else
        rows.clear();
    }

    void
    RigidWalls::constraint_values(const Eigen::VectorXd &u, std::vector<double> &values)
    {
      if (inner)
        inner->constraint_values(u, values);
      else
        values.clear();
    }

    void
    RigidWalls::take_multipliers(const std::vector<double> &multipliers)
    {
      if (inner)
        inner->take_multipliers(multipliers);
    }

    bool
    RigidWalls::revise(const Eigen::VectorXd &u)
    {
      return inner ? inner->revise(u) : false;
    }

    bool
    RigidWalls::end_step(Eigen::VectorXd &u, Eigen::VectorXd &v, Eigen::VectorXd &a)
    {
      const bool changed = inner ? inner->end_step(u, v, a) : false;
      set_displacement(u);
      return changed;
    }

    bool
    RigidWalls::needs_consistent_acceleration() const
    {
      return inner && inner->needs_consistent_acceleration();
    }

    double
    RigidWalls::stored_energy() const
    {
      return (inner ? inner->stored_energy() : 0.) + stats.stored;
    }

    double
    RigidWalls::take_energy_jump()
    {
      return inner ? inner->take_energy_jump() : 0.;
    }

    double
    RigidWalls::watch_distance() const
    {
      return inner ? inner->watch_distance() : 0.;
    }

    void
    RigidWalls::save(CheckpointWriter &out) const
    {
      if (inner)
        inner->save(out);
    }

    void
    RigidWalls::load(CheckpointReader &in, const bool own_state)
    {
      if (inner)
        inner->load(in, own_state);
    }
  } // namespace contact
} // namespace valvefsi
