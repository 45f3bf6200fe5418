// Lagrangian platelets (see platelet_particles.h).
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fluid/activation_transport.h>
#include <valvefsi/fluid/navier_stokes.h>
#include <valvefsi/fluid/platelet_particles.h>
#include <valvefsi/fluid/shear_stress.h>

#include <deal.II/base/mpi.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    template <int dim>
    PlateletParticles<dim>::PlateletParticles(const HemodynamicsParameters &p, const double mu)
      : parameters(p)
      , mu(mu)
      , soares(std::find(p.activation_models.begin(), p.activation_models.end(), "soares") !=
               p.activation_models.end())
      , loading_rate(soares && p.soares.C_r > 0)
    {}

    template <int dim>
    double
    PlateletParticles<dim>::pas(const double psi) const
    {
      return std::min(std::pow(std::max(psi, 0.), parameters.soares.beta), 1.);
    }

    template <int dim>
    void
    PlateletParticles<dim>::evaluate(const NavierStokes<dim>       &s,
                                     const std::vector<Point<dim>> &points,
                                     std::vector<Tensor<1, dim>>   &u,
                                     std::vector<double>           *tau,
                                     std::vector<bool>             &found)
    {
      search.reinit(points, s.get_triangulation(), s.get_mapping());
      u.assign(points.size(), Tensor<1, dim>());
      found.assign(points.size(), false);
      if (tau)
        tau->assign(points.size(), 0.);
      if (points.empty())
        return;
      const auto values =
        VectorTools::point_values<dim>(search.search(), s.velocity_dof_handler(), s.velocity());
      for (unsigned int i = 0; i < points.size(); ++i)
        if ((found[i] = search.point_found(i)))
          for (unsigned int c = 0; c < dim; ++c)
            u[i][c] = values[i][c];
      if (!tau)
        return;
      const auto gradients =
        VectorTools::point_gradients<dim>(search.search(), s.velocity_dof_handler(), s.velocity());
      for (unsigned int i = 0; i < points.size(); ++i)
        if (found[i])
          {
            Tensor<2, dim> G;
            for (unsigned int c = 0; c < dim; ++c)
              for (unsigned int d = 0; d < dim; ++d)
                G[c][d] = gradients[i][c][d];
            (*tau)[i] =
              viscous_shear_stress(gradient_3d(G, points[i], u[i][1], s.axisymmetric()), mu);
          }
    }

    template <int dim>
    std::vector<Point<dim>>
    PlateletParticles<dim>::seed_points() const
    {
      const auto             &pp = parameters.particles;
      std::vector<Point<dim>> x(pp.seeds);
      for (unsigned int i = 0; i < pp.seeds; ++i)
        for (unsigned int d = 0; d < dim; ++d)
          x[i][d] = pp.seed_start[d] + (i + 0.5) / pp.seeds * (pp.seed_end[d] - pp.seed_start[d]);
      return x;
    }

    template <int dim>
    void
    PlateletParticles<dim>::check_seeds(const Triangulation<dim> &mesh) const
    {
      const MappingQ1<dim> q1;
      int                  inside = 0;
      for (const auto &x : seed_points())
        {
          try
            {
              const auto found = GridTools::find_active_cell_around_point(q1, mesh, x);
              if (found.first.state() == IteratorState::valid && found.first->is_locally_owned())
                inside = 1;
            }
          catch (const ExceptionBase &)
            {}
          if (inside)
            break;
        }
      if (Utilities::MPI::max(inside, mesh.get_communicator()) == 0)
        throw InputError("fluid/hemodynamics/platelet activation/particles/seed line: no seed "
                         "point lies inside the fluid mesh");
    }

    template <int dim>
    void
    PlateletParticles<dim>::add_released(const std::vector<Point<dim>>     &seeds,
                                         const unsigned int                 first,
                                         const std::vector<Tensor<1, dim>> &u,
                                         const std::vector<double>         &tau,
                                         const std::vector<bool>           &found,
                                         const double                       time)
    {
      // seeds outside the mesh (e.g. an end on a curved wall) are dropped
      for (unsigned int j = 0; j < seeds.size(); ++j)
        if (found[first + j])
          {
            Particle p;
            p.x        = seeds[j];
            p.u        = u[first + j];
            p.tau      = tau[first + j];
            p.released = time;
            p.id       = next_id++;
            particles.push_back(p);
            search_index.push_back(first + j);
          }
    }

    template <int dim>
    void
    PlateletParticles<dim>::initialize(const NavierStokes<dim> &s)
    {
      last_time                         = s.time();
      next_release                      = s.time() + parameters.particles.release_interval;
      const auto                  seeds = seed_points();
      std::vector<Tensor<1, dim>> u;
      std::vector<double>         tau;
      std::vector<bool>           found;
      evaluate(s, seeds, u, &tau, found);
      particles.clear();
      search_index.clear();
      add_released(seeds, 0, u, tau, found, s.time());
      if (particles.empty())
        throw InputError("fluid/hemodynamics/platelet activation/particles/seed line: no seed "
                         "point lies inside the fluid mesh");
    }

    template <int dim>
    void
    PlateletParticles<dim>::advance(const NavierStokes<dim> &s)
    {
      const double t  = s.time();
      const double dt = t - last_time;
      if (!(dt > 0))
        return;
      const double T = parameters.reset_period;
      if (T > 0 && std::floor(t / T + 1e-9) > std::floor(last_time / T + 1e-9))
        for (auto &p : particles)
          p.sh = p.psi = p.age = p.loading = 0;
      const bool releasing =
        parameters.particles.release_interval > 0 && t >= next_release - 1e-9 * dt;
      if (releasing)
        while (next_release <= t + 1e-9 * dt)
          next_release += parameters.particles.release_interval;

      // predictor: x* = x + dt u^n(x) (velocities only)
      const unsigned int      n = particles.size();
      std::vector<Point<dim>> points(n);
      for (unsigned int i = 0; i < n; ++i)
        points[i] = particles[i].x + dt * particles[i].u;
      std::vector<Tensor<1, dim>> u_star, u_new;
      std::vector<double>         tau_new;
      std::vector<bool>           found_star, found_new;
      evaluate(s, points, u_star, nullptr, found_star);
      // corrector: x^{n+1} = x + dt/2 [u^n(x) + u^{n+1}(x*)], with the new seeds in the same
      // search; the search then stays that of the particles' positions (search_index)
      for (unsigned int i = 0; i < n; ++i)
        points[i] = particles[i].x + 0.5 * dt * (particles[i].u + u_star[i]);
      const auto seeds = releasing ? seed_points() : std::vector<Point<dim>>();
      points.insert(points.end(), seeds.begin(), seeds.end());
      evaluate(s, points, u_new, &tau_new, found_new);

      const auto               &sc = parameters.soares;
      std::vector<Particle>     kept;
      std::vector<unsigned int> kept_index;
      for (unsigned int i = 0; i < n; ++i)
        {
          Particle &p = particles[i];
          if (!found_star[i] || !found_new[i])
            {
              ++exited;
              exited_sh += p.sh;
              exited_pas += pas(p.psi);
              continue;
            }
          const double sh_new      = p.sh + 0.5 * dt * (p.tau + tau_new[i]);
          const double age_new     = p.age + dt;
          const double loading_new = p.loading + std::abs(tau_new[i] - p.tau);
          if (soares)
            {
              // Heun; the mean loading rate as in the fields: the age at least one step
              const double R0        = loading_rate ? p.loading / std::max(p.age, dt) : -1;
              const double R1        = loading_rate ? loading_new / std::max(age_new, dt) : -1;
              const double k1        = soares_psi_rate(sc, p.tau, p.sh, p.psi, R0);
              const double predicted = std::max(p.psi + dt * k1, 0.);
              const double k2        = soares_psi_rate(sc, tau_new[i], sh_new, predicted, R1);
              p.psi                  = std::max(p.psi + 0.5 * dt * (k1 + k2), 0.);
            }
          p.sh      = sh_new;
          p.age     = age_new;
          p.loading = loading_new;
          p.x       = points[i];
          p.u       = u_new[i];
          p.tau     = tau_new[i];
          kept.push_back(p);
          kept_index.push_back(i);
        }
      particles    = std::move(kept);
      search_index = std::move(kept_index);
      last_time    = t;
      add_released(seeds, n, u_new, tau_new, found_new, t);
    }

    template <int dim>
    std::vector<std::string>
    PlateletParticles<dim>::columns(const std::vector<std::string> &models)
    {
      std::vector<std::string> c = {"particles_alive", "particles_exited"};
      for (const auto &m : models)
        for (const std::string suffix : {"_mean", "_field", "_exit_mean"})
          c.push_back("particles_" + m + suffix);
      return c;
    }

    template <int dim>
    std::vector<double>
    PlateletParticles<dim>::statistics(const ActivationTransport<dim> &transport) const
    {
      const double        nan     = std::numeric_limits<double>::quiet_NaN();
      const double        n       = particles.size();
      std::vector<double> row     = {n, double(exited)};
      const auto         &scalars = transport.scalar_names();
      for (const auto &m : transport.names())
        {
          const bool          is_soares = m == "activation_soares";
          const auto          name      = is_soares ? "soares_psi" : "stress_accumulation";
          const auto          k = std::find(scalars.begin(), scalars.end(), name) - scalars.begin();
          double              own = 0, field = 0;
          unsigned int        found = 0;
          std::vector<double> values;
          if (!particles.empty())
            values = VectorTools::point_values<1>(search.search(),
                                                  transport.dof_handler(),
                                                  transport.scalar(k));
          for (unsigned int i = 0; i < particles.size(); ++i)
            {
              own += is_soares ? pas(particles[i].psi) : particles[i].sh;
              const unsigned int j = search_index[i];
              if (search.point_found(j))
                {
                  field += is_soares ? pas(values[j]) : values[j];
                  ++found;
                }
            }
          row.push_back(n > 0 ? own / n : nan);
          row.push_back(found > 0 ? field / found : nan);
          row.push_back(exited > 0 ? (is_soares ? exited_pas : exited_sh) / exited : nan);
        }
      return row;
    }

    template <int dim>
    void
    PlateletParticles<dim>::write_csv(const std::string &file, const bool is_root) const
    {
      if (!is_root)
        return;
      std::ofstream out(file);
      out << "id,released";
      for (unsigned int d = 0; d < dim; ++d)
        out << ","
            << "xyz"[d];
      out << ",tau,stress_accumulation,age";
      if (soares)
        out << ",soares_pas";
      if (loading_rate)
        out << ",loading";
      out << "\n" << std::setprecision(10);
      for (const auto &p : particles)
        {
          out << p.id << "," << p.released;
          for (unsigned int d = 0; d < dim; ++d)
            out << "," << p.x[d];
          out << "," << p.tau << "," << p.sh << "," << p.age;
          if (soares)
            out << "," << pas(p.psi);
          if (loading_rate)
            out << "," << p.loading;
          out << "\n";
        }
    }

    template class PlateletParticles<2>;
    template class PlateletParticles<3>;
  } // namespace fluid
} // namespace valvefsi
