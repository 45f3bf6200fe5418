// Reading and writing triangle surface meshes (the control nets of the thin shells).
#ifndef valvefsi_shell_mesh_io_h
#define valvefsi_shell_mesh_io_h

#include <valvefsi/shell/surface_mesh.h>

#include <string>

namespace valvefsi
{
  namespace shell
  {
    /**
     * Read a triangle surface mesh. The format follows from the extension (case-insensitive):
     *
     * - `.obj`: Wavefront OBJ; `v` and `f` statements (`f a`, `a/b`, `a//c`, `a/b/c`, negative
     *   relative indices). Faces must be triangles. Normals, texture coordinates, groups,
     *   materials, polylines and points are ignored.
     * - `.stl`: ASCII or binary STL. Coincident corners (closer than 1e-10 times the bounding box
     *   diagonal) are merged into one vertex.
     * - `.msh`: gmsh ASCII format 2.x or 4.1; 3-node triangles (element type 2), all other
     *   elements are ignored.
     * - `.vtk`: legacy ASCII VTK, POLYDATA with POLYGONS or UNSTRUCTURED_GRID with triangle cells
     *   (type 5); both the classic and the VTK 5.1 (OFFSETS/CONNECTIVITY) cell layout.
     *
     * For `.msh` and `.vtk`, points that no triangle uses (nodes of lines, point elements or
     * volume cells) are dropped. The result has only physical triangles, has been validated
     * (SurfaceMesh::validate()) and has its boundary edges (default boundary id).
     *
     * Throws InputError naming the file and, for parse errors, the 1-based line.
     */
    SurfaceMesh
    read_surface_mesh(const std::string &file_name);

    /**
     * Write the physical triangles of @p mesh and the vertices they use (renumbered in their
     * original order) as a Wavefront OBJ file with round-trip precision.
     */
    void
    write_obj(const SurfaceMesh &mesh, const std::string &file_name);
  } // namespace shell
} // namespace valvefsi

#endif
