// Reading and writing the triangle nets of the shells: the reader by file extension and an OBJ
// writer. The readers (mesh_io_obj_stl.cc, mesh_io_gmsh.cc, mesh_io_vtk.cc) are written here
// rather than taken from deal.II's GridIn or assimp, for three reasons:
// - every problem of a user's file is reported as "file:line: what" (GridIn and assimp report
//   a failed read, not where); the mesh file is user input and the message is all the user gets;
// - the shell needs the net exactly as given: vertex numbering and order kept (point supports and
//   monitors refer to vertex indices), no merging, reordering or quad conversion; GridIn<2,3>
//   builds a Triangulation and assimp post-processes (joins vertices, triangulates polygons,
//   which would hide a meshing mistake);
// - formats' corner cases the shell must reject are checked on the spot (polygons that are not
//   triangles, indices out of range, binary STL whose size does not match its count).
// Only STL merges coincident corners, because STL stores every corner separately.

#include <valvefsi/shell/mesh_io.h>

#include <filesystem>
#include <fstream>
#include <iomanip>

#include "mesh_io_tools.h"

namespace valvefsi
{
  namespace shell
  {
    using namespace mesh_io_internal;

    SurfaceMesh
    read_surface_mesh(const std::string &file_name)
    {
      const std::string extension = to_lower(std::filesystem::path(file_name).extension().string());
      SurfaceMesh       mesh;
      if (extension == ".obj")
        mesh = read_obj(file_name);
      else if (extension == ".stl")
        mesh = read_stl(file_name);
      else if (extension == ".msh")
        mesh = read_msh(file_name);
      else if (extension == ".vtk")
        mesh = read_vtk(file_name);
      else
        throw InputError(file_name + ": " +
                         (extension.empty() ? std::string("no file extension")
                                            : "unknown mesh file extension '" + extension + "'") +
                         "; supported are .obj, .stl, .msh and .vtk");

      mesh.ghost_triangle.assign(mesh.triangles.size(), false);
      mesh.ghost_vertex.assign(mesh.vertices.size(), false);
      // Validate first: find_boundary_edges() may assume a valid mesh (indices in range).
      mesh.validate(file_name);
      mesh.find_boundary_edges();
      return mesh;
    }

    void
    write_obj(const SurfaceMesh &mesh, const std::string &file_name)
    {
      // Only vertices of physical triangles, so that the file reads back as a valid mesh.
      std::vector<int> new_index(mesh.vertices.size(), -1);
      for (unsigned int t = 0; t < mesh.triangles.size(); ++t)
        if (mesh.ghost_triangle.empty() || !mesh.ghost_triangle[t])
          for (const int v : mesh.triangles[t])
            {
              if (v < 0 || v >= static_cast<int>(mesh.vertices.size()))
                throw InputError(file_name + ": cannot write triangle " + std::to_string(t) +
                                 ", it refers to nonexistent vertex " + std::to_string(v));
              new_index[v] = 0;
            }

      std::ofstream out(file_name);
      if (!out)
        throw InputError(file_name + ": cannot open file for writing");
      out.precision(std::numeric_limits<double>::max_digits10);
      out << "# valvefsi surface mesh: " << mesh.n_physical_triangles() << " triangles\n";
      int n_written = 0;
      for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
        if (new_index[v] == 0)
          {
            new_index[v] = ++n_written; // OBJ numbers from 1
            out << "v " << mesh.vertices[v][0] << ' ' << mesh.vertices[v][1] << ' '
                << mesh.vertices[v][2] << '\n';
          }
      for (unsigned int t = 0; t < mesh.triangles.size(); ++t)
        if (mesh.ghost_triangle.empty() || !mesh.ghost_triangle[t])
          out << "f " << new_index[mesh.triangles[t][0]] << ' ' << new_index[mesh.triangles[t][1]]
              << ' ' << new_index[mesh.triangles[t][2]] << '\n';
      out.close();
      if (!out)
        throw InputError(file_name + ": error while writing");
    }
  } // namespace shell
} // namespace valvefsi
