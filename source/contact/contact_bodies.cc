#include <valvefsi/contact/contact_bodies.h>
#include <valvefsi/shell/newmark.h>

#include <algorithm>
#include <array>
#include <set>
#include <stdexcept>

namespace valvefsi
{
  namespace contact
  {
    void
    ContactBodies::update(const Eigen::VectorXd &u)
    {
      for (unsigned int i = 0; i < reference.size(); ++i)
        surfaces.x[i] = reference[i] + value(u, i);
    }

    Eigen::Vector3d
    ContactBodies::value(const Eigen::VectorXd &field, const int node) const
    {
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (const auto &s : stencil[node])
        x += s.w * field.segment<3>(s.dof);
      return x;
    }

    void
    ContactBodies::scatter(Eigen::VectorXd &field, const int node, const Eigen::Vector3d &f) const
    {
      for (const auto &s : stencil[node])
        field.segment<3>(s.dof) += s.w * f;
    }

    void
    ContactBodies::shift(Eigen::VectorXd &field, const int node, const Eigen::Vector3d &delta) const
    {
      if (weight_norm[node] > 0.)
        for (const auto &s : stencil[node])
          if (!s.prescribed)
            field.segment<3>(s.dof) += (s.w / weight_norm[node]) * delta;
    }

    double
    ContactBodies::shift_work(const Eigen::VectorXd &f,
                              const int              node,
                              const Eigen::Vector3d &delta) const
    {
      double W = 0.;
      if (weight_norm[node] > 0.)
        for (const auto &s : stencil[node])
          if (!s.prescribed)
            W += (s.w / weight_norm[node]) * f.segment<3>(s.dof).dot(delta);
      return W;
    }

    ContactBodies
    make_contact_bodies(const std::vector<const shell::ShellModel *> &models,
                        const std::vector<std::string>               &body_names,
                        const shell::NewmarkSolver                   &solver,
                        const bool                                    limit_surface_contact,
                        double                                       &mean_edge)
    {
      ContactBodies cb;
      cb.limit_surface      = limit_surface_contact;
      double       edge_sum = 0.;
      unsigned int n_edges  = 0;
      for (unsigned int b = 0; b < models.size(); ++b)
        {
          const auto           &mesh = models[b]->get_mesh();
          const Eigen::VectorXd area = models[b]->lumped_vertex_areas();
          std::vector<int>      node_of(mesh.n_vertices(), -1);
          const unsigned int    first = cb.reference.size();
          std::vector<char>     fixed(mesh.n_vertices(), 0);
          for (const auto &c : models[b]->constrained_dofs())
            fixed[c.first / 3] = 1;
          for (unsigned int v = 0; v < mesh.n_vertices(); ++v)
            if (mesh.ghost_vertex.empty() || !mesh.ghost_vertex[v])
              {
                node_of[v]              = cb.reference.size();
                const Eigen::Vector3d X = limit_surface_contact
                                            ? models[b]->limit_point(v, Eigen::VectorXd())
                                            : Eigen::Vector3d(mesh.vertices[v]);
                cb.reference.push_back(X);
                cb.surfaces.x.push_back(X);
                // on the control net the node is its vertex (which projections may move even
                // where it is prescribed, as the thesis' projection does)
                std::vector<ContactBodies::Weight> stencil;
                double                             norm = 0.;
                if (limit_surface_contact)
                  for (const auto &[w, weight] : models[b]->limit_point_stencil(v))
                    {
                      stencil.push_back({int(solver.offset(b) + 3 * w), w, weight, bool(fixed[w])});
                      if (!fixed[w])
                        norm += weight * weight;
                    }
                else
                  {
                    stencil.push_back({int(solver.offset(b) + 3 * v), int(v), 1., false});
                    norm = 1.;
                  }
                cb.stencil.push_back(stencil);
                cb.weight_norm.push_back(norm);
                cb.surfaces.node_body.push_back(b);
                cb.dof.push_back(solver.offset(b) + 3 * v);
                cb.vertex.push_back(v);
                cb.fixed.push_back(fixed[v]);
                cb.mass.push_back(solver.mass()[solver.offset(b) + 3 * v]);
                cb.area.push_back(area[v]);
              }
          std::vector<std::set<int>> ring(cb.reference.size() - first);
          for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
            {
              if (!mesh.ghost_triangle.empty() && mesh.ghost_triangle[t])
                continue;
              std::array<int, 3> tri;
              for (int k = 0; k < 3; ++k)
                {
                  tri[k] = node_of[mesh.triangles[t][k]];
                  if (tri[k] < 0)
                    throw std::logic_error("contact: a physical triangle has a ghost vertex");
                }
              cb.surfaces.triangles.push_back(tri);
              cb.surfaces.triangle_body.push_back(b);
              for (int k = 0; k < 3; ++k)
                {
                  edge_sum += (mesh.vertices[mesh.triangles[t][k]] -
                               mesh.vertices[mesh.triangles[t][(k + 1) % 3]])
                                .norm();
                  ++n_edges;
                  for (int l = 0; l < 3; ++l)
                    ring[tri[k] - first].insert(tri[l]);
                }
            }
          for (unsigned int i = 0; i < ring.size(); ++i)
            {
              std::set<int> two = ring[i];
              for (const int j : ring[i])
                two.insert(ring[j - first].begin(), ring[j - first].end());
              cb.near.emplace_back(two.begin(), two.end());
            }
          cb.body_name.push_back(body_names[b]);
          cb.body_area.push_back(models[b]->reference_area());
        }
      mean_edge = edge_sum / std::max(1u, n_edges);
      cb.strain_energy =
        [models, &solver](const Eigen::VectorXd &u, const int b, const std::vector<int> &vertices) {
          return models[b]->strain_energy_near(solver.body_part(u, b), vertices);
        };
      return cb;
    }
  } // namespace contact
} // namespace valvefsi
