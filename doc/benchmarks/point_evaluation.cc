// Point evaluation benchmark: fluid velocity and pressure at N points scattered through the DFG
// channels (2D at 3 refinements, 3D at 1), by
//  - the per-point search of the solver before December 2026 (find_all_active_cells_around_point,
//    FEValues at the point, one MPI_Allreduce per point), reimplemented here as the reference;
//  - fluid::PointEvaluation (Utilities::MPI::RemotePointEvaluation): search once, then one
//    exchange per evaluation.
// Prints a table: points, wall time of the old loop, of the search, of one evaluation with the
// search reused, the ratios, and the largest difference of the values.
//
//   [mpirun -np N] build/point_evaluation <repository root> [number of points]
#include <valvefsi/fluid/navier_stokes.h>
#include <valvefsi/fluid/point_evaluation.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>

#include "benchmark_tools.h"

using namespace valvefsi;
using namespace dealii;

namespace
{
  double
  seconds_since(const std::chrono::steady_clock::time_point &start)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  /// The loop that NavierStokes::point_values ran until the components issue (kept verbatim in
  /// its logic): one cell search, one FEValues and one reduction per point.
  template <int dim>
  std::vector<Vector<double>>
  per_point_values(const fluid::NavierStokes<dim> &s, const std::vector<Point<dim>> &points)
  {
    const auto                 &dof_u = s.velocity_dof_handler();
    const auto                 &dof_p = s.pressure_dof_handler();
    std::vector<Vector<double>> result;
    for (const auto &x : points)
      {
        Vector<double> value(dim + 1);
        double         found = 0;
        try
          {
            auto cells = GridTools::find_all_active_cells_around_point(s.get_mapping(), dof_u, x);
            const auto owned = std::find_if(cells.begin(), cells.end(), [](const auto &c) {
              return c.first->is_locally_owned();
            });
            if (owned != cells.end())
              {
                const Quadrature<dim> q(GeometryInfo<dim>::project_to_unit_cell(owned->second));
                FEValues<dim>         fe(s.get_mapping(), dof_u.get_fe(), q, update_values);
                FEValues<dim>         fp(s.get_mapping(), dof_p.get_fe(), q, update_values);
                fe.reinit(owned->first);
                const typename DoFHandler<dim>::active_cell_iterator pcell(&s.get_triangulation(),
                                                                           owned->first->level(),
                                                                           owned->first->index(),
                                                                           &dof_p);
                fp.reinit(pcell);
                std::vector<Vector<double>> uq(1, Vector<double>(dim));
                std::vector<double>         pq(1);
                fe.get_function_values(s.velocity(), uq);
                fp.get_function_values(s.pressure(), pq);
                for (unsigned int d = 0; d < dim; ++d)
                  value[d] = uq[0][d];
                value[dim] = s.get_parameters().density * pq[0];
                found      = 1;
              }
          }
        catch (...)
          {}
        Utilities::MPI::sum(ArrayView<const double>(value.begin(), value.size()),
                            MPI_COMM_WORLD,
                            ArrayView<double>(value.begin(), value.size()));
        found = Utilities::MPI::sum(found, MPI_COMM_WORLD);
        if (found == 0)
          value = std::numeric_limits<double>::quiet_NaN();
        else
          value /= found;
        result.push_back(value);
      }
    return result;
  }

  template <int dim>
  void
  run(const std::string &root,
      const std::string &scene,
      const unsigned int refinement,
      const unsigned int n_points,
      const unsigned int steps)
  {
    ParameterHandler prm;
    valvefsi_benchmarks::read_scene(
      prm,
      root + "/parameters/fluid/" + scene,
      {{"fluid/mesh", "initial refinement", std::to_string(refinement)}});
    const auto               parameters = fluid::parse_fluid_parameters(prm, dim);
    fluid::NavierStokes<dim> s(parameters, MPI_COMM_WORLD);
    s.make_grid();
    s.setup_and_initialize();
    for (unsigned int n = 0; n < steps; ++n)
      s.advance(); // a flow that is not the initial field

    // points uniformly in the bounding box of the channel, those inside the cylinder dropped
    // by the search (NaN) in both methods alike
    const auto              box = GridTools::compute_bounding_box(s.get_triangulation());
    std::mt19937            random(42);
    std::vector<Point<dim>> points(n_points);
    for (auto &p : points)
      for (unsigned int d = 0; d < dim; ++d)
        p[d] = box.lower_bound(d) + std::uniform_real_distribution<double>(0.001, 0.999)(random) *
                                      (box.upper_bound(d) - box.lower_bound(d));
    // the same random points on every rank
    points = Utilities::MPI::broadcast(MPI_COMM_WORLD, points, 0);

    MPI_Barrier(MPI_COMM_WORLD);
    auto         start = std::chrono::steady_clock::now();
    const auto   old   = per_point_values(s, points);
    const double t_old = Utilities::MPI::max(seconds_since(start), MPI_COMM_WORLD);

    MPI_Barrier(MPI_COMM_WORLD);
    start = std::chrono::steady_clock::now();
    fluid::PointEvaluation<dim> search;
    search.reinit(points, s.get_triangulation(), s.get_mapping());
    const double t_search = Utilities::MPI::max(seconds_since(start), MPI_COMM_WORLD);
    MPI_Barrier(MPI_COMM_WORLD);
    start                              = std::chrono::steady_clock::now();
    const unsigned int          repeat = 10;
    std::vector<Vector<double>> now;
    for (unsigned int r = 0; r < repeat; ++r)
      now = s.point_values(search);
    const double t_eval = Utilities::MPI::max(seconds_since(start), MPI_COMM_WORLD) / repeat;

    double       worst = 0, scale = 0;
    unsigned int found = 0, mismatch = 0;
    for (unsigned int i = 0; i < points.size(); ++i)
      {
        if (std::isnan(old[i][0]) != std::isnan(now[i][0]))
          ++mismatch;
        if (std::isnan(old[i][0]) || std::isnan(now[i][0]))
          continue;
        ++found;
        for (unsigned int c = 0; c <= dim; ++c)
          {
            worst = std::max(worst, std::abs(old[i][c] - now[i][c]));
            scale = std::max(scale, std::abs(old[i][c]));
          }
      }
    if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      std::cout << "| " << scene << " r" << refinement << " | " << s.n_cells() << " | " << n_points
                << " (" << found << " inside) | " << std::setprecision(3) << t_old << " | "
                << t_search << " | " << t_eval << " | " << std::setprecision(3)
                << t_old / (t_search + t_eval) << " | " << t_old / t_eval << " | "
                << std::setprecision(2) << worst / scale << " | " << mismatch << " |" << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (argc < 2)
    {
      std::cerr << "usage: point_evaluation <repository root> [number of points]\n";
      return 1;
    }
  const std::string  root     = argv[1];
  const unsigned int n_points = argc > 2 ? std::stoul(argv[2]) : 10000;
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "ranks: " << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) << "\n\n"
              << "| scene | cells | points | old per-point loop (s) | search (s) | one "
                 "evaluation (s) | old / (search + evaluation) | old / evaluation | largest "
                 "difference (relative) | found by one method only |\n"
              << "|---|---|---|---|---|---|---|---|---|---|" << std::endl;
  run<2>(root, "dfg_2d_1.prm", 3, n_points, 5);
  run<3>(root, "dfg_3d_1z.prm", 1, n_points, 2);
}
