// Mesh adaptation with transfer of every time level, and the fluid checkpoint (p4est mesh with
// the same time levels serialized, the scalars of the state in a small text file).
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>

#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/error_estimator.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace valvefsi
{
  namespace fluid
  {
    using namespace dealii;

    template <int dim>
    void
    NavierStokes<dim>::adapt_mesh(
      const std::function<void(parallel::distributed::Triangulation<dim> &)> &mark)
    {
      TimerOutput::Scope scope(timer_output, "mesh adaptation");
      const auto        &a           = parameters.adaptation;
      const bool         initialized = u_n.size() > 0;
      if (!initialized)
        {
          // before setup_and_initialize(): only the caller's flags, nothing to transfer
          if (mark)
            mark(triangulation);
          triangulation.execute_coarsening_and_refinement();
          return;
        }
      if (a.enabled)
        mark_by_indicator();
      if (mark)
        mark(triangulation);
      if (!a.enabled && !mark)
        return;

      parallel::distributed::SolutionTransfer<dim, TrilinosWrappers::MPI::Vector> transfer_u(dof_u),
        transfer_p(dof_p);
      std::vector<const TrilinosWrappers::MPI::Vector *> in_u = {&u_n, &u_nm1, &u_nm2};
      std::vector<const TrilinosWrappers::MPI::Vector *> in_p = {&p_n, &phi_n, &phi_nm1};
      triangulation.prepare_coarsening_and_refinement();
      transfer_u.prepare_for_coarsening_and_refinement(in_u);
      transfer_p.prepare_for_coarsening_and_refinement(in_p);
      triangulation.execute_coarsening_and_refinement();

      setup_dofs();
      // the constraints of setup_dofs are those of t^n: right for the transferred fields
      set_time_levels([&](std::vector<TrilinosWrappers::MPI::Vector *> &u,
                          std::vector<TrilinosWrappers::MPI::Vector *> &p) {
        transfer_u.interpolate(u);
        transfer_p.interpolate(p);
        for (auto *v : u)
          constraints_u.distribute(*v);
        // phi with the hanging-node/periodic constraints only: the pinned DoF of a
        // pure-Neumann pressure moves with the mesh, and forcing the transferred increment to
        // zero there would put a spike into the next pressure predictors
        for (auto *q : p)
          constraints_p.distribute(*q);
      });
    }

    template <int dim>
    void
    NavierStokes<dim>::mark_by_indicator()
    {
      const auto   &a = parameters.adaptation;
      Vector<float> indicator(triangulation.n_active_cells());
      if (a.indicator == "kelly")
        {
          KellyErrorEstimator<dim>::estimate(mapping,
                                             dof_u,
                                             QGauss<dim - 1>(parameters.velocity_degree + 1),
                                             {},
                                             u_n,
                                             indicator);
        }
      else
        {
          const QGauss<dim> quadrature(parameters.velocity_degree);
          FEValues<dim>     fe(mapping, fe_u, quadrature, update_gradients | update_JxW_values);
          const FEValuesExtractors::Vector velocity(0);
          std::vector<Tensor<2, dim>>      grad(quadrature.size());
          for (const auto &cell : dof_u.active_cell_iterators())
            if (cell->is_locally_owned())
              {
                fe.reinit(cell);
                fe[velocity].get_function_gradients(u_n, grad);
                double w2 = 0;
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  {
                    const Tensor<2, dim> W = grad[q] - transpose(grad[q]);
                    w2 += 0.5 * scalar_product(W, W) * fe.JxW(q);
                  }
                indicator[cell->active_cell_index()] =
                  std::sqrt(w2) * std::pow(cell->diameter(), 1.0);
              }
        }
      parallel::distributed::GridRefinement::refine_and_coarsen_fixed_fraction(triangulation,
                                                                               indicator,
                                                                               a.refine_fraction,
                                                                               a.coarsen_fraction);
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            if (cell->level() >= static_cast<int>(a.max_level))
              cell->clear_refine_flag();
            if (cell->level() <= static_cast<int>(a.min_level))
              cell->clear_coarsen_flag();
          }
    }

    template <int dim>
    void
    NavierStokes<dim>::set_time_levels(
      const std::function<void(std::vector<TrilinosWrappers::MPI::Vector *> &,
                               std::vector<TrilinosWrappers::MPI::Vector *> &)> &fill)
    {
      TrilinosWrappers::MPI::Vector u0(owned_u, communicator), u1(owned_u, communicator),
        u2(owned_u, communicator);
      TrilinosWrappers::MPI::Vector q0(owned_p, communicator), q1(owned_p, communicator),
        q2(owned_p, communicator);
      std::vector<TrilinosWrappers::MPI::Vector *> out_u = {&u0, &u1, &u2};
      std::vector<TrilinosWrappers::MPI::Vector *> out_p = {&q0, &q1, &q2};
      fill(out_u, out_p);
      u_n     = u0;
      u_nm1   = u1;
      u_nm2   = u2;
      p_n     = q0;
      phi_n   = q1;
      phi_nm1 = q2;
    }

    namespace
    {
      /// Exact text form of a double (hexadecimal floating point).
      std::string
      exact(const double v)
      {
        char buffer[64];
        std::snprintf(buffer, sizeof(buffer), "%a", v);
        return buffer;
      }
    } // namespace

    template <int dim>
    void
    NavierStokes<dim>::save_checkpoint(const std::string &prefix) const
    {
      TimerOutput::Scope scope(timer_output, "checkpoint");
      parallel::distributed::SolutionTransfer<dim, TrilinosWrappers::MPI::Vector> transfer_u(dof_u),
        transfer_p(dof_p);
      transfer_u.prepare_for_serialization(
        std::vector<const TrilinosWrappers::MPI::Vector *>{&u_n, &u_nm1, &u_nm2});
      transfer_p.prepare_for_serialization(
        std::vector<const TrilinosWrappers::MPI::Vector *>{&p_n, &phi_n, &phi_nm1});
      triangulation.save(prefix);
      if (Utilities::MPI::this_mpi_process(communicator) == 0)
        {
          std::ostringstream s;
          s << "valvefsi fluid checkpoint 1\n"
            << "dimension " << dim << "\n"
            << "velocity_degree " << parameters.velocity_degree << "\n"
            << "cells " << triangulation.n_global_active_cells() << "\n"
            << "velocity_dofs " << dof_u.n_dofs() << "\n"
            << "pressure_dofs " << dof_p.n_dofs() << "\n"
            << "time " << exact(current_time) << "\n"
            << "step " << step << "\n"
            << "psi_factor_n " << exact(psi_factor_n) << "\n"
            << "psi_factor_nm1 " << exact(psi_factor_nm1) << "\n"
            << "relative_change " << exact(last_relative_change) << "\n"
            << "steps_since_preconditioner " << steps_since_amg << "\n"
            << "pressure_boundaries " << pressure_boundary_ids() << "\n";
          write_file_atomically(prefix + ".state", s.str());
        }
      MPI_Barrier(communicator);
    }

    template <int dim>
    void
    NavierStokes<dim>::load_checkpoint(const std::string &prefix)
    {
      TimerOutput::Scope                 scope(timer_output, "checkpoint");
      const std::string                  state_file = prefix + ".state";
      std::map<std::string, std::string> entries;
      {
        std::ifstream in(state_file);
        if (!in)
          throw InputError(state_file + ": cannot open the fluid checkpoint");
        std::string header;
        std::getline(in, header);
        if (header != "valvefsi fluid checkpoint 1")
          throw InputError(state_file + ": not a valvefsi fluid checkpoint (first line '" + header +
                           "')");
        std::string key, value;
        while (in >> key >> value)
          entries[key] = value;
      }
      for (const char *key : {"dimension",
                              "velocity_degree",
                              "cells",
                              "velocity_dofs",
                              "pressure_dofs",
                              "time",
                              "step",
                              "psi_factor_n",
                              "psi_factor_nm1",
                              "relative_change",
                              "steps_since_preconditioner"})
        if (entries.count(key) == 0)
          throw InputError(state_file + ": entry '" + key + "' is missing");
      if (std::stoi(entries["dimension"]) != dim ||
          std::stoul(entries["velocity_degree"]) != parameters.velocity_degree)
        throw InputError(state_file + ": written for dimension " + entries["dimension"] +
                         " and velocity degree " + entries["velocity_degree"] + ", the scene has " +
                         std::to_string(dim) + " and " +
                         std::to_string(parameters.velocity_degree));
      if (!std::filesystem::exists(prefix))
        throw InputError(prefix + ": the mesh file of the fluid checkpoint is missing");

      current_time         = std::strtod(entries["time"].c_str(), nullptr);
      step                 = std::stoul(entries["step"]);
      psi_factor_n         = std::strtod(entries["psi_factor_n"].c_str(), nullptr);
      psi_factor_nm1       = std::strtod(entries["psi_factor_nm1"].c_str(), nullptr);
      last_relative_change = std::strtod(entries["relative_change"].c_str(), nullptr);

      make_coarse_grid();
      try
        {
          triangulation.load(prefix);
        }
      catch (const std::exception &e)
        {
          throw InputError(prefix +
                           ": cannot load the fluid checkpoint mesh (was it written "
                           "for this scene's coarse mesh?): " +
                           exception_message(e));
        }
      setup_dofs();
      if (std::to_string(triangulation.n_global_active_cells()) != entries["cells"] ||
          std::to_string(dof_u.n_dofs()) != entries["velocity_dofs"] ||
          std::to_string(dof_p.n_dofs()) != entries["pressure_dofs"])
        throw InputError(prefix + ": the checkpoint has " + entries["cells"] + " cells and " +
                         entries["velocity_dofs"] + " + " + entries["pressure_dofs"] +
                         " DoFs, the loaded mesh " +
                         std::to_string(triangulation.n_global_active_cells()) + " and " +
                         std::to_string(dof_u.n_dofs()) + " + " + std::to_string(dof_p.n_dofs()));

      parallel::distributed::SolutionTransfer<dim, TrilinosWrappers::MPI::Vector> transfer_u(dof_u),
        transfer_p(dof_p);
      set_time_levels([&](std::vector<TrilinosWrappers::MPI::Vector *> &u,
                          std::vector<TrilinosWrappers::MPI::Vector *> &p) {
        transfer_u.deserialize(u);
        transfer_p.deserialize(p);
      });

      // setup_dofs() started a new preconditioner count; the saved one decides when the
      // reused ilu/amg would have been rebuilt (the first step rebuilds it in any case)
      steps_since_amg = std::stoul(entries["steps_since_preconditioner"]);
      // boundary conditions changed at the restart (older checkpoints: no pressure boundaries)
      const std::string written =
        entries.count("pressure_boundaries") ? entries["pressure_boundaries"] : "none";
      if (written != pressure_boundary_ids())
        match_boundary_pressure();
      check_finite(u_n, p_n, step, current_time);
    }

#define VALVEFSI_INSTANTIATE(dim)                                                 \
  template void NavierStokes<dim>::adapt_mesh(                                    \
    const std::function<void(parallel::distributed::Triangulation<dim> &)> &);    \
  template void NavierStokes<dim>::mark_by_indicator();                           \
  template void NavierStokes<dim>::set_time_levels(                               \
    const std::function<void(std::vector<TrilinosWrappers::MPI::Vector *> &,      \
                             std::vector<TrilinosWrappers::MPI::Vector *> &)> &); \
  template void NavierStokes<dim>::save_checkpoint(const std::string &) const;    \
  template void NavierStokes<dim>::load_checkpoint(const std::string &);
    VALVEFSI_INSTANTIATE(2)
    VALVEFSI_INSTANTIATE(3)
#undef VALVEFSI_INSTANTIATE
  } // namespace fluid
} // namespace valvefsi
