// Postprocessor "platelet activation": the activation fields of
// 'fluid/hemodynamics/platelet activation/models', advanced after every fluid step, with their
// integrals over the domain and the regions, and their extremes, in the monitor; with
// 'particles/seed line' also Lagrangian platelets as a cross-check (platelet_particles.h).
#include <valvefsi/core/exceptions.h>

#include <valvefsi/fluid/activation_transport.h>
#include <valvefsi/fluid/platelet_particles.h>
#include <valvefsi/fluid/postprocessor.h>

#include <iomanip>
#include <memory>
#include <sstream>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    class PlateletActivationPostprocessor : public Postprocessor<dim>
    {
    public:
      explicit PlateletActivationPostprocessor(const FluidParameters &p)
        : regions(p.hemodynamics.activation_regions)
        , transport(p.hemodynamics, p.density * p.viscosity)
      {
        if (p.hemodynamics.particles.enabled())
          particles =
            std::make_unique<PlateletParticles<dim>>(p.hemodynamics, p.density * p.viscosity);
      }
      static bool
      implied(const FluidParameters &p)
      {
        return p.hemodynamics.activation_enabled();
      }
      void
      check_mesh(const dealii::Triangulation<dim> &mesh) override
      {
        if (particles)
          particles->check_seeds(mesh);
      }
      void
      initialize(const NavierStokes<dim> &s) override
      {
        transport.initialize(s);
        if (particles)
          particles->initialize(s);
      }
      void
      after_step(const NavierStokes<dim> &s) override
      {
        transport.advance(s);
        if (particles)
          particles->advance(s);
      }
      std::vector<std::string>
      columns() const override
      {
        std::vector<std::string> c;
        for (const auto &name : transport.names())
          {
            c.push_back(name + "_total");
            for (const auto &r : regions)
              c.push_back(name + "_" + r.name);
            c.push_back(name + "_min");
            c.push_back(name + "_max");
          }
        if (particles)
          for (const auto &name : PlateletParticles<dim>::columns(transport.names()))
            c.push_back(name);
        return c;
      }
      void
      execute(const NavierStokes<dim> &s,
              const FlowQuantities<dim> &,
              std::vector<double> &row) override
      {
        const auto values = transport.statistics(s);
        row.insert(row.end(), values.begin(), values.end());
        if (particles)
          {
            const auto p = particles->statistics(transport);
            row.insert(row.end(), p.begin(), p.end());
          }
      }
      void
      write_files(const NavierStokes<dim> &s,
                  const std::string       &directory,
                  const bool               is_root) const override
      {
        if (particles)
          {
            std::ostringstream name;
            name << directory << "/particles_" << std::setw(6) << std::setfill('0')
                 << s.step_number() << ".csv";
            particles->write_csv(name.str(), is_root);
          }
      }
      std::vector<DofField<dim>>
      dof_fields() const override
      {
        std::vector<DofField<dim>> f;
        for (unsigned int i = 0; i < transport.names().size(); ++i)
          f.push_back({&transport.dof_handler(), &transport.field(i), transport.names()[i]});
        // the auxiliary transported scalars (age = residence time, loading, psi) too
        for (unsigned int i = 0; i < transport.scalar_names().size(); ++i)
          if (transport.scalar_names()[i] != "stress_accumulation" ||
              transport.names().front() != "activation_linear")
            f.push_back(
              {&transport.dof_handler(), &transport.scalar(i), transport.scalar_names()[i]});
        return f;
      }
      std::string
      summary(const NavierStokes<dim> &s) const override
      {
        std::ostringstream out;
        out << "platelet activation: " << transport.scalar_names().size() << " transported fields, "
            << transport.dof_handler().n_dofs() << " DoFs each, " << std::setprecision(3)
            << transport.wall_time() << " s in " << s.step_number() << " steps (rank 0; assembly "
            << transport.assembly_time() << " s)";
        if (transport.mean_correction_factor() >= 0)
          out << "; flux correction: mean limiter factor " << std::setprecision(4)
              << transport.mean_correction_factor() << " (1: Galerkin, 0: low order)";
        return out.str();
      }
      void
      save(std::ostream &) const override
      {
        throw InputError("postprocessor 'platelet activation' cannot be checkpointed yet (its "
                         "distributed fields are not saved): set 'fluid/time stepping/"
                         "checkpoint interval = 0' for this scene");
      }

    private:
      const std::vector<Region>               regions;
      ActivationTransport<dim>                transport;
      std::unique_ptr<PlateletParticles<dim>> particles;
    };

    VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(
      PlateletActivationPostprocessor,
      "platelet activation",
      89,
      "'fluid/hemodynamics/platelet activation/models'",
      "fields activation_linear [Pa s] and activation_soares (PAS in [0, 1]) transported with "
      "the flow; columns <field>_total (int dV), <field>_<region> per region of "
      "'fluid/hemodynamics/platelet activation/regions', <field>_min and _max; with "
      "'particles/seed line' Lagrangian platelets and their columns particles_*.")
  } // namespace fluid
} // namespace valvefsi
