// Read triangle surface meshes from OBJ, ASCII and binary STL, gmsh 2.2 and 4.1 and legacy VTK
// files, write and re-read an OBJ file, and check the InputError messages for broken meshes.

#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/mesh_io.h>
#include <valvefsi/shell/surface_mesh.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tests.h"

using namespace valvefsi;
using namespace valvefsi::shell;

namespace
{
  void
  write_file(const std::string &file_name, const std::string &content)
  {
    std::ofstream out(file_name, std::ios::binary);
    out << content;
  }

  void
  log_mesh(const std::string &file_name, const SurfaceMesh &mesh)
  {
    dealii::deallog << file_name << ": " << mesh.n_vertices() << " vertices, " << mesh.n_triangles()
                    << " triangles, " << mesh.boundary_edges.size() << " boundary edges"
                    << std::endl;
  }

  // Logs the start of the message only: enough to see which check fired and where.
  void
  expect_error(const std::string &name, const std::function<void()> &f)
  {
    try
      {
        f();
        dealii::deallog << name << ": no error" << std::endl;
      }
    catch (const InputError &e)
      {
        std::string message = std::string(e.what()).substr(0, 60);
        while (!message.empty() && message.back() == ' ')
          message.pop_back();
        dealii::deallog << message << std::endl;
      }
  }

  void
  expect_read_error(const std::string &file_name)
  {
    expect_error(file_name, [&]() { read_surface_mesh(file_name); });
  }

  const std::string square_vertices = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

  // Tetrahedron with outward-oriented faces.
  const std::vector<std::array<float, 3>> tetrahedron_vertices = {{{0, 0, 0}},
                                                                  {{1, 0, 0}},
                                                                  {{0, 1, 0}},
                                                                  {{0, 0, 1}}};
  const std::vector<std::array<int, 3>>   tetrahedron_faces    = {{{0, 2, 1}},
                                                                  {{0, 1, 3}},
                                                                  {{0, 3, 2}},
                                                                  {{1, 2, 3}}};

  std::string
  ascii_stl_tetrahedron()
  {
    std::string s = "solid tetrahedron\n";
    for (const auto &face : tetrahedron_faces)
      {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for (const int v : face)
          s += "      vertex " + std::to_string(tetrahedron_vertices[v][0]) + ' ' +
               std::to_string(tetrahedron_vertices[v][1]) + ' ' +
               std::to_string(tetrahedron_vertices[v][2]) + '\n';
        s += "    endloop\n  endfacet\n";
      }
    return s + "endsolid tetrahedron\n";
  }

  void
  append_uint32(std::string &s, const std::uint32_t x)
  {
    for (unsigned int b = 0; b < 4; ++b)
      s += static_cast<char>((x >> (8 * b)) & 0xff);
  }

  // The header starts with "solid" on purpose: the reader must still recognize binary data.
  std::string
  binary_stl_tetrahedron()
  {
    std::string s = "solid binary tetrahedron";
    s.resize(80, ' ');
    append_uint32(s, tetrahedron_faces.size());
    for (const auto &face : tetrahedron_faces)
      {
        for (unsigned int d = 0; d < 3; ++d)
          append_uint32(s, 0);
        for (const int v : face)
          for (unsigned int d = 0; d < 3; ++d)
            {
              std::uint32_t bits;
              std::memcpy(&bits, &tetrahedron_vertices[v][d], sizeof(bits));
              append_uint32(s, bits);
            }
        s += std::string(2, '\0');
      }
    return s;
  }

  // Non-contiguous node tags, a node used only by a point element, and line elements.
  const std::string msh22_square = "$MeshFormat\n"
                                   "2.2 0 8\n"
                                   "$EndMeshFormat\n"
                                   "$PhysicalNames\n"
                                   "1\n"
                                   "2 1 \"leaflet\"\n"
                                   "$EndPhysicalNames\n"
                                   "$Nodes\n"
                                   "5\n"
                                   "10 0 0 0\n"
                                   "20 1 0 0\n"
                                   "30 1 1 0\n"
                                   "40 0 1 0\n"
                                   "50 2 2 0\n"
                                   "$EndNodes\n"
                                   "$Elements\n"
                                   "7\n"
                                   "1 15 2 0 1 50\n"
                                   "2 1 2 0 1 10 20\n"
                                   "3 1 2 0 2 20 30\n"
                                   "4 1 2 0 3 30 40\n"
                                   "5 1 2 0 4 40 10\n"
                                   "6 2 2 1 1 10 20 30\n"
                                   "7 2 2 1 1 10 30 40\n"
                                   "$EndElements\n";

  // Two node blocks, one of them with parametric coordinates, and a line element block.
  const std::string msh41_square = "$MeshFormat\n"
                                   "4.1 0 8\n"
                                   "$EndMeshFormat\n"
                                   "$Entities\n"
                                   "0 0 1 0\n"
                                   "1 0 0 0 1 1 0 0 0\n"
                                   "$EndEntities\n"
                                   "$Nodes\n"
                                   "2 4 1 4\n"
                                   "2 1 0 3\n"
                                   "1\n"
                                   "2\n"
                                   "3\n"
                                   "0 0 0\n"
                                   "1 0 0\n"
                                   "1 1 0\n"
                                   "2 1 1 1\n"
                                   "4\n"
                                   "0 1 0 0 1\n"
                                   "$EndNodes\n"
                                   "$Elements\n"
                                   "2 3 1 3\n"
                                   "1 1 1 1\n"
                                   "1 1 2\n"
                                   "2 1 2 2\n"
                                   "2 1 2 3\n"
                                   "3 1 3 4\n"
                                   "$EndElements\n";

  const std::string vtk_polydata_square = "# vtk DataFile Version 3.0\n"
                                          "square\n"
                                          "ASCII\n"
                                          "DATASET POLYDATA\n"
                                          "POINTS 4 float\n"
                                          "0 0 0 1 0 0\n"
                                          "1 1 0 0 1 0\n"
                                          "POLYGONS 2 8\n"
                                          "3 0 1 2\n"
                                          "3 0 2 3\n"
                                          "POINT_DATA 4\n"
                                          "SCALARS s float 1\n"
                                          "LOOKUP_TABLE default\n"
                                          "0 1 2 3\n";

  // VTK 5.1 cell layout, with a vertex cell that the reader ignores.
  const std::string vtk_unstructured_square = "# vtk DataFile Version 5.1\n"
                                              "square\n"
                                              "ASCII\n"
                                              "DATASET UNSTRUCTURED_GRID\n"
                                              "POINTS 5 double\n"
                                              "0 0 0 1 0 0 1 1 0\n"
                                              "0 1 0 2 2 0\n"
                                              "CELLS 4 7\n"
                                              "OFFSETS vtktypeint64\n"
                                              "0 1 4 7\n"
                                              "CONNECTIVITY vtktypeint64\n"
                                              "4 0 1 2 0 2 3\n"
                                              "CELL_TYPES 3\n"
                                              "1\n"
                                              "5\n"
                                              "5\n";
} // namespace

int
main()
{
  initlog();

  // Good meshes.
  write_file("square.obj",
             "# unit square\r\n"
             "mtllib square.mtl\n"
             "o square\n" +
               square_vertices +
               "vt 0 0\nvn 0 0 1\n"
               "g leaflet\ns off\nusemtl skin\n"
               "f 1/1/1 2/2/1 3/3/1\n"
               "f -4//1 -2//1 -1//1\n");
  write_file("tetrahedron_ascii.stl", ascii_stl_tetrahedron());
  write_file("tetrahedron_binary.STL", binary_stl_tetrahedron());
  write_file("square_22.msh", msh22_square);
  write_file("square_41.msh", msh41_square);
  write_file("square_polydata.vtk", vtk_polydata_square);
  write_file("square_unstructured.vtk", vtk_unstructured_square);
  for (const std::string file_name : {"square.obj",
                                      "tetrahedron_ascii.stl",
                                      "tetrahedron_binary.STL",
                                      "square_22.msh",
                                      "square_41.msh",
                                      "square_polydata.vtk",
                                      "square_unstructured.vtk"})
    log_mesh(file_name, read_surface_mesh(file_name));

  // Write only the physical triangles: mark one triangle of the tetrahedron as ghost.
  {
    SurfaceMesh mesh       = read_surface_mesh("tetrahedron_ascii.stl");
    mesh.ghost_triangle[3] = true;
    write_obj(mesh, "tetrahedron_open.obj");
    log_mesh("tetrahedron_open.obj", read_surface_mesh("tetrahedron_open.obj"));
  }

  // Broken meshes.
  write_file("nonmanifold_edge.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  write_file("flipped.obj", square_vertices + "f 1 2 3\nf 1 4 3\n");
  write_file("duplicate_vertex.obj", square_vertices + "v 1 1 0\nf 1 2 3\nf 1 5 4\n");
  write_file("unused_vertex.obj", square_vertices + "v 2 2 0\nf 1 2 3\nf 1 3 4\n");
  write_file("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  write_file("repeated_vertex.obj", square_vertices + "f 1 2 2\nf 1 3 4\n");
  write_file("duplicate_triangle.obj", square_vertices + "f 1 2 3\nf 1 3 4\nf 2 3 1\n");
  write_file("out_of_range.obj", square_vertices + "f 1 2 3\nf 1 3 5\n");
  write_file("quad.obj", square_vertices + "f 1 2 3 4\n");
  write_file("bad_number.obj", "v 0 0 0\nv 1 0,5 0\n");
  write_file("no_triangles.obj", square_vertices);
  // Two tetrahedra touching at vertex 1.
  write_file("touching.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 0 -1\nv -1 0 0\nv 0 -1 0\n"
             "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
             "f 1 6 7\nf 1 7 5\nf 1 5 6\nf 5 7 6\n");
  write_file("four_vertices.stl",
             "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
             "vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n");
  write_file("no_triangles.msh",
             "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n2\n1 0 0 0\n2 1 0 0\n$EndNodes\n"
             "$Elements\n1\n1 1 2 0 1 1 2\n$EndElements\n");
  write_file("undefined_node.msh",
             "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n"
             "$EndNodes\n$Elements\n1\n1 2 2 0 1 1 2 4\n$EndElements\n");
  write_file("square.ply", "ply\n");

  for (const std::string file_name : {"nonmanifold_edge.obj",
                                      "flipped.obj",
                                      "duplicate_vertex.obj",
                                      "unused_vertex.obj",
                                      "degenerate.obj",
                                      "repeated_vertex.obj",
                                      "duplicate_triangle.obj",
                                      "out_of_range.obj",
                                      "quad.obj",
                                      "bad_number.obj",
                                      "no_triangles.obj",
                                      "touching.obj",
                                      "four_vertices.stl",
                                      "no_triangles.msh",
                                      "undefined_node.msh",
                                      "does_not_exist.obj",
                                      "square.ply"})
    expect_read_error(file_name);

  // validate() on a mesh built in memory: an index the readers would have caught earlier.
  {
    SurfaceMesh mesh;
    mesh.vertices  = {{0., 0., 0.}, {1., 0., 0.}, {0., 1., 0.}};
    mesh.triangles = {{{0, 1, 7}}};
    expect_error("in memory", [&]() { mesh.validate("generated mesh"); });
  }
}
