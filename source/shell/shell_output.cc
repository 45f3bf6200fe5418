#include <valvefsi/core/output.h>

#include <valvefsi/shell/shell_output.h>

namespace valvefsi
{
  namespace shell
  {
    ShellOutput::ShellOutput(const ShellModel &model, const unsigned int subdivisions)
      : model(model)
      , m(1u << subdivisions)
    {
      const auto &mesh     = model.get_mesh();
      const auto &elements = model.physical_triangles();
      const auto  v2t      = vertex_triangles(mesh);
      const auto  limit    = limit_position_stencils(mesh, v2t);
      for (unsigned int e = 0; e < elements.size(); ++e)
        {
          const int                     t     = elements[e];
          const unsigned int            first = samples.size();
          std::vector<std::vector<int>> index(m + 1, std::vector<int>(m + 1, -1));
          for (unsigned int j = 0; j <= m; ++j)
            for (unsigned int i = 0; i + j <= m; ++i)
              {
                Sample s;
                // element corners are control-vertex limit points (the basis recursion would
                // not terminate at an extraordinary vertex)
                const int corner = (i == 0 && j == 0) ? 0 : (i == m) ? 1 : (j == m) ? 2 : -1;
                if (corner >= 0)
                  for (const auto &[v, w] : limit[mesh.triangles[t][corner]])
                    s.weights.emplace_back(v, w);
                else
                  {
                    const ShapeValues sv =
                      model.shape_functions(t, Eigen::Vector2d(double(i) / m, double(j) / m));
                    for (unsigned int k = 0; k < sv.size(); ++k)
                      s.weights.emplace_back(sv.vertices[k], sv.value[k]);
                  }
                index[i][j] = samples.size();
                samples.push_back(std::move(s));
              }
          (void)first;
          for (unsigned int j = 0; j < m; ++j)
            for (unsigned int i = 0; i + j < m; ++i)
              {
                triangles.push_back({{index[i][j], index[i + 1][j], index[i][j + 1]}});
                element_of_triangle.push_back(e);
                if (i + j + 1 < m)
                  {
                    triangles.push_back({{index[i + 1][j], index[i + 1][j + 1], index[i][j + 1]}});
                    element_of_triangle.push_back(e);
                  }
              }
        }
    }

    void
    ShellOutput::write(const std::string &path, const Eigen::VectorXd &u) const
    {
      const auto         &mesh = model.get_mesh();
      SurfaceData         d;
      std::vector<double> displacement;
      for (const auto &s : samples)
        {
          Eigen::Vector3d X = Eigen::Vector3d::Zero(), U = X;
          for (const auto &[v, w] : s.weights)
            {
              X += w * mesh.vertices[v];
              U += w * u.segment<3>(3 * v);
            }
          const Eigen::Vector3d x = X + U;
          d.points.push_back({{x[0], x[1], x[2]}});
          displacement.insert(displacement.end(), {U[0], U[1], U[2]});
        }
      d.triangles = triangles;
      d.point_data.emplace_back("displacement", 3, displacement);

      const auto states     = model.element_states(u);
      auto       cell_field = [&](const std::string &name, auto value_of) {
        std::vector<double> values;
        for (const int e : element_of_triangle)
          values.push_back(value_of(states[e]));
        d.cell_data.emplace_back(name, 1, values);
      };
      const char *suffix[3] = {"11", "22", "12"};
      for (int i = 0; i < 3; ++i)
        {
          cell_field(std::string("membrane_strain_E") + suffix[i],
                     [i](const auto &s) { return s.membrane_strain[i]; });
          cell_field(std::string("bending_strain_K") + suffix[i],
                     [i](const auto &s) { return s.bending_strain[i]; });
          cell_field(std::string("membrane_force_n") + suffix[i],
                     [i](const auto &s) { return s.membrane_force[i]; });
          cell_field(std::string("bending_moment_m") + suffix[i],
                     [i](const auto &s) { return s.bending_moment[i]; });
        }
      cell_field("major_principal_strain", [](const auto &s) { return s.major_strain; });
      cell_field("minor_principal_strain", [](const auto &s) { return s.minor_strain; });
      write_vtu(path, d);
    }
  } // namespace shell
} // namespace valvefsi
