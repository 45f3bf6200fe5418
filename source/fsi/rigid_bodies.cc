// Rigid hinged bodies: trapezoidal rule for the angle, inelastic stops, torque from the immersed
// point tractions.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fsi/rigid_bodies.h>

#include <deal.II/base/numbers.h>

#include <cmath>
#include <iomanip>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>

namespace valvefsi
{
  namespace fsi
  {
    using namespace dealii;

    template <int dim>
    RigidBodies<dim>::RigidBodies(const std::vector<RigidBodyParameters> &b)
      : bodies(b)
      , state(b.size())
      , trial(b.size())
      , latched(b.size(), false)
      , latched_angle(b.size(), 0.)
    {
      for (std::size_t i = 0; i < bodies.size(); ++i)
        {
          state[i].theta = bodies[i].initial_angle;
          state[i].omega = bodies[i].initial_rate;
        }
      trial = state;
    }

    template <int dim>
    void
    RigidBodies<dim>::configuration(const unsigned int             b,
                                    const double                   theta,
                                    const double                   omega,
                                    const std::vector<Point<dim>> &reference,
                                    std::vector<Point<dim>>       &x,
                                    std::vector<Tensor<1, dim>>   &v) const
    {
      const auto  &body = bodies[b];
      const double phi  = theta - body.initial_angle;
      const double c = std::cos(phi), s = std::sin(phi);
      Point<dim>   hinge;
      for (unsigned int d = 0; d < dim; ++d)
        hinge[d] = body.hinge[d];
      x.resize(reference.size());
      v.resize(reference.size());
      for (std::size_t k = 0; k < reference.size(); ++k)
        {
          const Tensor<1, dim> r = reference[k] - hinge;
          Tensor<1, dim>       turned;
          if constexpr (dim == 2)
            {
              turned[0] = c * r[0] - s * r[1];
              turned[1] = s * r[0] + c * r[1];
              x[k]      = hinge + turned;
              v[k][0]   = -omega * turned[1];
              v[k][1]   = omega * turned[0];
            }
          else
            {
              const Tensor<1, 3> a({body.axis[0], body.axis[1], body.axis[2]});
              turned = c * r + s * cross_product_3d(a, r) + (1 - c) * (a * r) * a;
              x[k]   = hinge + turned;
              v[k]   = omega * cross_product_3d(a, turned);
            }
        }
    }

    template <int dim>
    void
    RigidBodies<dim>::initialize(immersed::ImmersedBoundaries<dim> &surfaces, const double)
    {
      surface_index.clear();
      for (const auto &body : bodies)
        {
          unsigned int found = surfaces.n_surfaces();
          for (unsigned int s = 0; s < surfaces.n_surfaces(); ++s)
            if (surfaces.surface(s).name() == body.surface)
              found = s;
          if (found == surfaces.n_surfaces())
            throw InputError("fsi: no immersed surface is named '" + body.surface + "'");
          if (surfaces.surface(found).moves())
            throw InputError("fsi: immersed surface '" + body.surface +
                             "' has a prescribed motion; a surface moved by a rigid body may "
                             "not have one (leave immersed/surface i/motion empty)");
          surface_index.push_back(found);
        }
      place(surfaces);
    }

    template <int dim>
    void
    RigidBodies<dim>::place(immersed::ImmersedBoundaries<dim> &surfaces) const
    {
      place(state, surfaces);
    }

    template <int dim>
    void
    RigidBodies<dim>::place(const std::vector<State>          &s,
                            immersed::ImmersedBoundaries<dim> &surfaces) const
    {
      std::vector<Point<dim>>     positions;
      std::vector<Tensor<1, dim>> velocities;
      for (std::size_t b = 0; b < bodies.size(); ++b)
        {
          auto &surface = surfaces.surface(surface_index[b]);
          configuration(b,
                        s[b].theta,
                        s[b].omega,
                        surface.reference().vertices,
                        positions,
                        velocities);
          surface.set_configuration(positions, velocities);
        }
    }

    template <int dim>
    void
    RigidBodies<dim>::prepare_step(const double h)
    {
      dt    = h;
      trial = state;
      latched.assign(bodies.size(), false);
      hits.assign(bodies.size(), 0);
    }

    template <int dim>
    Eigen::VectorXd
    RigidBodies<dim>::predictor() const
    {
      Eigen::VectorXd x(2 * bodies.size());
      for (std::size_t b = 0; b < bodies.size(); ++b)
        {
          const double theta = std::clamp(state[b].theta + dt * state[b].omega,
                                          bodies[b].min_angle,
                                          bodies[b].max_angle);
          x[2 * b]           = theta;
          x[2 * b + 1]       = dt * state[b].omega;
        }
      return x;
    }

    template <int dim>
    void
    RigidBodies<dim>::apply(const Eigen::VectorXd &x, immersed::ImmersedBoundaries<dim> &surfaces)
    {
      AssertDimension(x.size(), 2 * bodies.size());
      std::vector<State> s(bodies.size());
      for (std::size_t b = 0; b < bodies.size(); ++b)
        {
          s[b].theta = x[2 * b];
          s[b].omega = x[2 * b + 1] / dt;
        }
      place(s, surfaces);
    }

    template <int dim>
    void
    RigidBodies<dim>::project(Eigen::VectorXd &x) const
    {
      for (std::size_t b = 0; b < bodies.size(); ++b)
        if (x[2 * b] >= bodies[b].max_angle || x[2 * b] <= bodies[b].min_angle)
          {
            x[2 * b]     = std::clamp(x[2 * b], bodies[b].min_angle, bodies[b].max_angle);
            x[2 * b + 1] = 0;
          }
    }

    template <int dim>
    double
    RigidBodies<dim>::fluid_torque(const unsigned int                       b,
                                   const immersed::ImmersedBoundaries<dim> &surfaces) const
    {
      const auto &S = surfaces.surface(surface_index[b]);
      const auto &t = surfaces.point_tractions(surface_index[b]);
      const auto &x = S.quadrature_points();
      const auto &w = S.weights();
      Point<dim>  hinge;
      for (unsigned int d = 0; d < dim; ++d)
        hinge[d] = bodies[b].hinge[d];
      double M = 0;
      for (unsigned int q = 0; q < S.n_points(); ++q)
        {
          const Tensor<1, dim> r = x[q] - hinge;
          if constexpr (dim == 2)
            M += w[q] * (r[0] * t[q][1] - r[1] * t[q][0]);
          else
            {
              const Tensor<1, 3> a({bodies[b].axis[0], bodies[b].axis[1], bodies[b].axis[2]});
              M += w[q] * (cross_product_3d(r, t[q]) * a);
            }
        }
      return M;
    }

    template <int dim>
    Eigen::VectorXd
    RigidBodies<dim>::solve(const immersed::ImmersedBoundaries<dim> &surfaces)
    {
      Eigen::VectorXd x(2 * bodies.size());
      trial_work        = 0;
      trial_dissipation = 0;
      for (std::size_t b = 0; b < bodies.size(); ++b)
        {
          const auto  &p  = bodies[b];
          const State &s0 = state[b];
          State       &s1 = trial[b];
          s1.torque       = fluid_torque(b, surfaces);
          // (I + dt c / 2 + dt^2 k / 4) omega1 = I omega0 + dt / 2 (M0 + M1 - c omega0
          //                                      - k (2 theta0 + dt omega0 / 2 - 2 theta_r));
          // a body resting on a stop felt no net torque at t_n (the stop's reaction balanced
          // the fluid's), so M0 is then what the spring and damper held
          const double M0 =
            s0.at_stop ? p.stiffness * (s0.theta - p.rest_angle) + p.damping * s0.omega : s0.torque;
          const double lhs = p.inertia + 0.5 * dt * p.damping + 0.25 * dt * dt * p.stiffness;
          const double rhs =
            p.inertia * s0.omega +
            0.5 * dt *
              (M0 + s1.torque - p.damping * s0.omega -
               p.stiffness * (2 * s0.theta + 0.5 * dt * s0.omega - 2 * p.rest_angle));
          s1.omega   = rhs / lhs;
          s1.theta   = s0.theta + 0.5 * dt * (s0.omega + s1.omega);
          s1.at_stop = false;
          // an impact: a body that reached a stop in two iterations of this step stays there
          // until the step is done (with the impact the coupled problem has no smooth fixed
          // point; the iterates would alternate between at rest on the stop and bouncing
          // back). A body resting on a stop at the start of the step is not latched, so that
          // it can leave it.
          const bool beyond = s1.theta >= p.max_angle || s1.theta <= p.min_angle;
          if (beyond && s0.theta > p.min_angle && s0.theta < p.max_angle)
            ++hits[b];
          if (latched[b] || beyond)
            {
              if (latched[b])
                s1.theta = latched_angle[b];
              s1.theta   = std::clamp(s1.theta, p.min_angle, p.max_angle);
              s1.omega   = 0;
              s1.at_stop = true;
              if (hits[b] >= 2)
                {
                  latched[b]       = true;
                  latched_angle[b] = s1.theta;
                }
            }
          if (!std::isfinite(s1.theta) || !std::isfinite(s1.omega))
            throw SolverError("fsi: rigid body of surface '" + p.surface +
                              "' has a non-finite angle (torque " + std::to_string(s1.torque) +
                              ")");
          // energy: the trapezoidal rule conserves exactly what the loads put in, so the
          // difference is what the damper and the stops took
          const double work   = 0.5 * (s0.torque + s1.torque) * (s1.theta - s0.theta);
          const double stored = 0.5 * p.inertia * (s1.omega * s1.omega - s0.omega * s0.omega) +
                                0.5 * p.stiffness *
                                  ((s1.theta - p.rest_angle) * (s1.theta - p.rest_angle) -
                                   (s0.theta - p.rest_angle) * (s0.theta - p.rest_angle));
          trial_work += work;
          trial_dissipation += work - stored;
          x[2 * b]     = s1.theta;
          x[2 * b + 1] = dt * s1.omega;
        }
      return x;
    }

    template <int dim>
    void
    RigidBodies<dim>::abandon_step()
    {
      trial = state;
      latched.assign(bodies.size(), false);
      hits.assign(bodies.size(), 0);
    }

    template <int dim>
    void
    RigidBodies<dim>::accept_step()
    {
      state = trial;
      fluid_work += trial_work;
      dissipation += trial_dissipation;
    }

    template <int dim>
    std::string
    RigidBodies<dim>::description() const
    {
      std::ostringstream s;
      s << bodies.size() << " rigid hinged bod" << (bodies.size() == 1 ? "y" : "ies") << ":";
      for (const auto &b : bodies)
        s << " " << b.surface << " (I = " << b.inertia << ", stops "
          << b.min_angle * 180 / numbers::PI << " / " << b.max_angle * 180 / numbers::PI << " deg)";
      return s.str();
    }

    template <int dim>
    std::vector<std::string>
    RigidBodies<dim>::columns() const
    {
      std::vector<std::string> c;
      for (const auto &b : bodies)
        for (const char *q : {"angle_", "omega_", "torque_"})
          c.push_back(q + b.surface);
      return c;
    }

    template <int dim>
    void
    RigidBodies<dim>::add_values(std::vector<double> &row) const
    {
      for (const auto &s : state)
        {
          row.push_back(s.theta * 180 / numbers::PI);
          row.push_back(s.omega);
          row.push_back(s.torque);
        }
    }

    template <int dim>
    StructureEnergy
    RigidBodies<dim>::energy() const
    {
      StructureEnergy e;
      for (std::size_t b = 0; b < bodies.size(); ++b)
        {
          e.kinetic += 0.5 * bodies[b].inertia * state[b].omega * state[b].omega;
          const double d = state[b].theta - bodies[b].rest_angle;
          e.strain += 0.5 * bodies[b].stiffness * d * d;
        }
      e.fluid_work   = fluid_work;
      e.dissipation  = dissipation;
      double initial = 0;
      for (const auto &b : bodies)
        initial +=
          0.5 * b.inertia * b.initial_rate * b.initial_rate +
          0.5 * b.stiffness * (b.initial_angle - b.rest_angle) * (b.initial_angle - b.rest_angle);
      e.balance = e.kinetic + e.strain + e.dissipation - e.fluid_work - initial;
      return e;
    }

    template <int dim>
    void
    RigidBodies<dim>::save(std::ostream &out) const
    {
      out << std::setprecision(std::numeric_limits<double>::max_digits10) << state.size() << " "
          << fluid_work << " " << dissipation << "\n";
      for (const auto &s : state)
        out << s.theta << " " << s.omega << " " << s.torque << " " << s.at_stop << "\n";
    }

    template <int dim>
    void
    RigidBodies<dim>::load(std::istream &in)
    {
      std::size_t n = 0;
      in >> n >> fluid_work >> dissipation;
      if (!in || n != state.size())
        throw InputError("fsi: the checkpoint holds " + std::to_string(n) +
                         " rigid bodies, the scene " + std::to_string(state.size()));
      for (auto &s : state)
        in >> s.theta >> s.omega >> s.torque >> s.at_stop;
      if (!in)
        throw InputError("fsi: the rigid bodies' state in the checkpoint cannot be read");
      trial = state;
    }

    template class RigidBodies<2>;
    template class RigidBodies<3>;
  } // namespace fsi
} // namespace valvefsi
