// Legacy ASCII VTK reader: POLYDATA polygons or UNSTRUCTURED_GRID triangles.

#include "mesh_io_tools.h"

namespace valvefsi
{
  namespace shell
  {
    namespace mesh_io_internal
    {
      // Cells of a legacy VTK file (POLYGONS, CELLS, ...), each with the line it starts on.
      struct VtkCells
      {
        std::vector<std::vector<long long>> ids;
        std::vector<unsigned int>           line;
      };

      VtkCells
      read_vtk_cells(TokenReader &tokens, const std::string &keyword)
      {
        const long long n    = tokens.expect_count("the number of " + keyword);
        const long long size = tokens.expect_count("the size of " + keyword);
        VtkCells        cells;

        std::string next;
        if (tokens.peek(next) && to_upper(next) == "OFFSETS")
          {
            // VTK 5.1 layout: n offsets (one more than cells), then size connectivity entries.
            tokens.next(next);
            tokens.expect("the OFFSETS data type");
            std::vector<long long> offsets;
            for (long long i = 0; i < n; ++i)
              offsets.push_back(tokens.expect_count("an offset"));
            tokens.expect_keyword("CONNECTIVITY");
            tokens.expect("the CONNECTIVITY data type");
            std::vector<long long>    connectivity;
            std::vector<unsigned int> connectivity_line;
            for (long long i = 0; i < size; ++i)
              {
                connectivity.push_back(tokens.expect_integer("a point index"));
                connectivity_line.push_back(tokens.line());
              }
            if (n > 0 && (offsets.front() != 0 || offsets.back() != size ||
                          !std::is_sorted(offsets.begin(), offsets.end())))
              tokens.fail("the " + keyword + " offsets must rise from 0 to " +
                          std::to_string(size));
            for (long long c = 0; c + 1 < n; ++c)
              {
                cells.ids.emplace_back(connectivity.begin() + offsets[c],
                                       connectivity.begin() + offsets[c + 1]);
                cells.line.push_back(offsets[c] < size ? connectivity_line[offsets[c]]
                                                       : tokens.line());
              }
          }
        else
          {
            long long n_numbers = 0;
            for (long long c = 0; c < n; ++c)
              {
                const long long k = tokens.expect_count("the number of points of a cell");
                cells.line.push_back(tokens.line());
                std::vector<long long> ids;
                for (long long i = 0; i < k; ++i)
                  ids.push_back(tokens.expect_integer("a point index"));
                cells.ids.push_back(ids);
                n_numbers += k + 1;
              }
            if (n_numbers != size)
              tokens.fail(keyword + " announces " + std::to_string(size) +
                          " numbers, but its cells have " + std::to_string(n_numbers));
          }
        return cells;
      }

      // FIELD data: name numArrays, then per array: name numComponents numTuples dataType values.
      void
      skip_vtk_field(TokenReader &tokens)
      {
        tokens.expect("a field name");
        const long long n_arrays = tokens.expect_count("the number of field arrays");
        for (long long a = 0; a < n_arrays; ++a)
          {
            tokens.expect("an array name");
            const long long n_components = tokens.expect_count("the number of components");
            const long long n_tuples     = tokens.expect_count("the number of tuples");
            tokens.expect("a data type");
            for (long long i = 0; i < n_components * n_tuples; ++i)
              tokens.expect("an array value");
          }
      }

      SurfaceMesh
      read_vtk(const std::string &file_name)
      {
        std::ifstream in = open_input(file_name);
        LineReader    lines(in);
        std::string   line;
        if (!lines.get(line) || line.rfind("# vtk DataFile", 0) != 0)
          fail_at(file_name,
                  1,
                  "not a legacy VTK file: the first line must start with "
                  "'# vtk DataFile Version'");
        if (!lines.get(line))
          fail_at(file_name, 2, "missing title line");

        TokenReader       tokens(lines, file_name);
        const std::string encoding = to_upper(tokens.expect("'ASCII' or 'BINARY'"));
        if (encoding == "BINARY")
          tokens.fail("binary VTK files are not supported; write the mesh as ASCII");
        if (encoding != "ASCII")
          tokens.fail("expected 'ASCII' or 'BINARY', found '" + encoding + "'");
        tokens.expect_keyword("DATASET");
        const std::string dataset = to_upper(tokens.expect("a dataset type"));
        if (dataset != "POLYDATA" && dataset != "UNSTRUCTURED_GRID")
          tokens.fail("dataset type '" + dataset +
                      "' is not supported; use POLYDATA or UNSTRUCTURED_GRID");
        const bool polydata = dataset == "POLYDATA";

        std::vector<Point>     points;
        bool                   have_points = false, have_cells = false;
        VtkCells               cells;
        std::vector<long long> cell_types;
        unsigned int           cell_types_line = 0;
        std::string            token;
        while (tokens.next(token))
          {
            const std::string keyword = to_upper(token);
            if (keyword == "POINTS")
              {
                have_points       = true;
                const long long n = tokens.expect_count("the number of points");
                tokens.expect("the POINTS data type");
                for (long long i = 0; i < n; ++i)
                  {
                    Point p;
                    for (unsigned int d = 0; d < 3; ++d)
                      p[d] = tokens.expect_double("a point coordinate");
                    points.push_back(p);
                  }
              }
            else if ((polydata && keyword == "POLYGONS") || (!polydata && keyword == "CELLS"))
              {
                have_cells = true;
                cells      = read_vtk_cells(tokens, keyword);
              }
            else if (polydata && (keyword == "VERTICES" || keyword == "LINES"))
              read_vtk_cells(tokens, keyword);
            else if (polydata && keyword == "TRIANGLE_STRIPS")
              tokens.fail("TRIANGLE_STRIPS are not supported; write POLYGONS");
            else if (!polydata && keyword == "CELL_TYPES")
              {
                cell_types_line   = tokens.line();
                const long long n = tokens.expect_count("the number of cell types");
                cell_types.clear();
                for (long long i = 0; i < n; ++i)
                  cell_types.push_back(tokens.expect_integer("a cell type"));
              }
            else if (keyword == "FIELD")
              skip_vtk_field(tokens);
            else if (keyword == "METADATA")
              tokens.skip_to_blank_line();
            else if (keyword == "POINT_DATA" || keyword == "CELL_DATA")
              break; // only attributes follow
            else
              tokens.fail("unexpected keyword '" + token + "' in a " + dataset + " dataset");
          }

        if (!have_points)
          throw InputError(file_name + ": no POINTS section");
        if (!have_cells)
          throw InputError(file_name + (polydata ? ": no POLYGONS section" : ": no CELLS section"));
        if (!polydata && cell_types.size() != cells.ids.size())
          fail_at(file_name,
                  std::max(cell_types_line, 1u),
                  "CELL_TYPES lists " + std::to_string(cell_types.size()) + " types for " +
                    std::to_string(cells.ids.size()) + " cells");

        std::vector<std::array<int, 3>> triangles;
        for (std::size_t c = 0; c < cells.ids.size(); ++c)
          {
            if (!polydata && cell_types[c] != 5)
              continue; // not a triangle: vertices, lines, volume cells
            for (const long long id : cells.ids[c])
              if (id < 0 || id >= static_cast<long long>(points.size()))
                fail_at(file_name,
                        cells.line[c],
                        "cell refers to point " + std::to_string(id) + ", but there are only " +
                          std::to_string(points.size()) + " points (0-based)");
            std::array<int, 3> triangle;
            if (!polydata && cells.ids[c].size() != 3)
              fail_at(file_name,
                      cells.line[c],
                      "triangle cell (type 5) with " + std::to_string(cells.ids[c].size()) +
                        " points");
            if (!as_triangle(cells.ids[c], triangle))
              fail_at(file_name, cells.line[c], polygon_message(cells.ids[c].size()));
            triangles.push_back(triangle);
          }
        if (triangles.empty())
          throw InputError(file_name +
                           (polydata ? ": no polygons" : ": no triangle cells (VTK type 5)"));

        SurfaceMesh mesh;
        keep_used_points(points, triangles, mesh);
        return mesh;
      }
    } // namespace mesh_io_internal
  }   // namespace shell
} // namespace valvefsi
