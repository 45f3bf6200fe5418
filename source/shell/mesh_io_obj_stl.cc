// Wavefront OBJ and STL (ASCII and binary) surface mesh readers.

#include "mesh_io_tools.h"

namespace valvefsi
{
  namespace shell
  {
    namespace mesh_io_internal
    {
      SurfaceMesh
      read_obj(const std::string &file_name)
      {
        std::ifstream in = open_input(file_name);
        LineReader    lines(in);
        SurfaceMesh   mesh;
        // Positive indices may refer to vertices defined further down; check them at the end.
        std::vector<unsigned int> face_line;

        std::string line;
        while (lines.get(line))
          {
            const unsigned int line_number = lines.line_number;
            std::string        continued;
            while (!line.empty() && line.back() == '\\' && lines.get(continued))
              line = line.substr(0, line.size() - 1) + ' ' + continued;
            if (const auto comment = line.find('#'); comment != std::string::npos)
              line.erase(comment);
            const std::vector<std::string> tokens = split(line);
            if (tokens.empty())
              continue;

            const std::string &keyword = tokens[0];
            if (keyword == "v")
              {
                // Further numbers (w, or vertex colors) are ignored.
                if (tokens.size() < 4)
                  fail_at(file_name, line_number, "vertex needs 3 coordinates");
                Point p;
                for (unsigned int d = 0; d < 3; ++d)
                  if (!parse_double(tokens[d + 1], p[d]))
                    fail_at(file_name,
                            line_number,
                            "invalid vertex coordinate '" + tokens[d + 1] + "'");
                mesh.vertices.push_back(p);
              }
            else if (keyword == "f")
              {
                std::vector<long long> ids;
                for (std::size_t i = 1; i < tokens.size(); ++i)
                  {
                    // Only the vertex part of v/vt/vn counts.
                    const std::string vertex_part = tokens[i].substr(0, tokens[i].find('/'));
                    long long         id;
                    if (!parse_integer(vertex_part, id) || id == 0)
                      fail_at(file_name,
                              line_number,
                              "invalid vertex reference '" + tokens[i] + "' in face");
                    if (id < 0)
                      {
                        id += mesh.vertices.size();
                        if (id < 0)
                          fail_at(file_name,
                                  line_number,
                                  "relative vertex reference '" + tokens[i] +
                                    "' points before the first vertex");
                      }
                    else
                      id -= 1;
                    ids.push_back(id);
                  }
                for (const long long id : ids)
                  if (id >= std::numeric_limits<int>::max())
                    fail_at(file_name, line_number, "vertex reference out of range");
                std::array<int, 3> triangle;
                if (!as_triangle(ids, triangle))
                  fail_at(file_name, line_number, polygon_message(ids.size()));
                mesh.triangles.push_back(triangle);
                face_line.push_back(line_number);
              }
            else if (keyword == "vn" || keyword == "vt" || keyword == "vp" || keyword == "g" ||
                     keyword == "o" || keyword == "s" || keyword == "usemtl" ||
                     keyword == "mtllib" || keyword == "l" || keyword == "p")
              continue;
            else
              // Free-form geometry and the like: the surface would silently lack parts.
              fail_at(file_name, line_number, "unsupported OBJ statement '" + keyword + "'");
          }

        for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
          for (const int v : mesh.triangles[t])
            if (v >= static_cast<long long>(mesh.vertices.size()))
              fail_at(file_name,
                      face_line[t],
                      "face refers to vertex " + std::to_string(v + 1) +
                        ", but the file defines only " + std::to_string(mesh.vertices.size()) +
                        " vertices");
        return mesh;
      }

      std::uint32_t
      little_endian_uint32(const unsigned char *bytes)
      {
        return static_cast<std::uint32_t>(bytes[0]) | static_cast<std::uint32_t>(bytes[1]) << 8 |
               static_cast<std::uint32_t>(bytes[2]) << 16 |
               static_cast<std::uint32_t>(bytes[3]) << 24;
      }

      float
      little_endian_float(const unsigned char *bytes)
      {
        const std::uint32_t bits = little_endian_uint32(bytes);
        float               x;
        std::memcpy(&x, &bits, sizeof(x));
        return x;
      }

      bool
      starts_with_solid(const std::string &data)
      {
        std::size_t i = 0;
        while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i])))
          ++i;
        return to_lower(data.substr(i, 5)) == "solid";
      }

      // Binary STL files may start with "solid" too; what decides is whether the size matches the
      // triangle count in the header, and then whether the facet data is text.
      bool
      is_binary_stl(const std::string &file_name, const std::string &data)
      {
        const bool solid = starts_with_solid(data);
        if (data.size() < 84)
          {
            if (solid)
              return false;
            throw InputError(file_name + ": neither an ASCII STL file (starting with 'solid') " +
                             "nor a binary STL file (at least 84 bytes)");
          }
        const std::uint64_t n_facets =
          little_endian_uint32(reinterpret_cast<const unsigned char *>(data.data()) + 80);
        const std::uint64_t expected_size = 84 + 50 * n_facets;
        if (data.size() != expected_size)
          {
            // Text has no NUL bytes; a binary file of the wrong size is truncated or corrupt.
            if (solid && data.find('\0') == std::string::npos)
              return false;
            throw InputError(file_name + ": not a valid ASCII or binary STL file: the binary " +
                             "header announces " + std::to_string(n_facets) +
                             " triangles, which need " + std::to_string(expected_size) +
                             " bytes, but the file has " + std::to_string(data.size()));
          }
        if (!solid)
          return true;
        for (std::size_t i = 84; i < data.size(); ++i)
          {
            const unsigned char c = data[i];
            if (!std::isprint(c) && !std::isspace(c))
              return true;
          }
        return false;
      }

      std::vector<Point>
      read_binary_stl_corners(const std::string &data)
      {
        const auto *bytes    = reinterpret_cast<const unsigned char *>(data.data());
        const auto  n_facets = little_endian_uint32(bytes + 80);

        std::vector<Point> corners;
        corners.reserve(3 * static_cast<std::size_t>(n_facets));
        for (std::uint32_t f = 0; f < n_facets; ++f)
          {
            // 12 bytes normal (ignored: the corner order defines the orientation), 3 corners,
            // 2 bytes attribute.
            const unsigned char *facet = bytes + 84 + 50 * static_cast<std::size_t>(f);
            for (unsigned int c = 0; c < 3; ++c)
              {
                Point p;
                for (unsigned int d = 0; d < 3; ++d)
                  p[d] = little_endian_float(facet + 12 + 12 * c + 4 * d);
                corners.push_back(p);
              }
          }
        return corners;
      }

      std::vector<Point>
      read_ascii_stl_corners(const std::string &file_name, const std::string &data)
      {
        std::istringstream in(data);
        LineReader         lines(in);
        TokenReader        tokens(lines, file_name);
        std::vector<Point> corners;

        tokens.expect_keyword("solid");
        tokens.skip_rest_of_line(); // the solid's name
        std::string token;
        // Several solids may follow each other; a missing final "endsolid" is tolerated.
        while (tokens.next(token))
          {
            const std::string keyword = to_lower(token);
            if (keyword == "solid" || keyword == "endsolid")
              {
                tokens.skip_rest_of_line();
                continue;
              }
            if (keyword != "facet")
              tokens.fail("expected 'facet' or 'endsolid', found '" + token + "'");
            tokens.expect_keyword("normal");
            for (unsigned int d = 0; d < 3; ++d)
              tokens.expect_double("a normal component");
            tokens.expect_keyword("outer");
            tokens.expect_keyword("loop");
            for (unsigned int c = 0; c < 3; ++c)
              {
                tokens.expect_keyword("vertex");
                Point p;
                for (unsigned int d = 0; d < 3; ++d)
                  p[d] = tokens.expect_double("a vertex coordinate");
                corners.push_back(p);
              }
            const std::string end = tokens.expect("'endloop'");
            if (to_lower(end) != "endloop")
              tokens.fail("expected 'endloop', found '" + end +
                          "' (STL facets must have exactly 3 vertices)");
            tokens.expect_keyword("endfacet");
          }
        return corners;
      }

      // STL stores every corner separately; merge coincident ones on a grid of cells as large as
      // the tolerance, so that only the 27 cells around a point need to be searched.
      void
      merge_corners(const std::vector<Point> &corners, SurfaceMesh &mesh)
      {
        if (corners.empty())
          return;
        Point lower = corners[0], upper = corners[0];
        for (const Point &p : corners)
          {
            lower = lower.cwiseMin(p);
            upper = upper.cwiseMax(p);
          }
        const double tolerance = 1e-10 * (upper - lower).norm();
        const double cell_size = tolerance > 0 ? tolerance : 1.;

        struct Cell
        {
          std::int64_t i, j, k;
          bool
          operator==(const Cell &o) const
          {
            return i == o.i && j == o.j && k == o.k;
          }
        };
        struct CellHash
        {
          std::size_t
          operator()(const Cell &c) const
          {
            return static_cast<std::size_t>(static_cast<std::uint64_t>(c.i) * 73856093u ^
                                            static_cast<std::uint64_t>(c.j) * 19349663u ^
                                            static_cast<std::uint64_t>(c.k) * 83492791u);
          }
        };
        const auto cell_of = [&](const Point &p) {
          const Point x = (p - lower) / cell_size;
          return Cell{static_cast<std::int64_t>(std::floor(x[0])),
                      static_cast<std::int64_t>(std::floor(x[1])),
                      static_cast<std::int64_t>(std::floor(x[2]))};
        };

        // Merged vertices of a cell as a linked list: first per cell, next per vertex.
        std::unordered_map<Cell, int, CellHash> first_in_cell;
        std::vector<int>                        next_in_cell;
        std::vector<int>                        vertex_of_corner(corners.size());
        for (std::size_t i = 0; i < corners.size(); ++i)
          {
            // Non-finite corners would break the grid; validate() reports them.
            const Cell c     = corners[i].allFinite() ? cell_of(corners[i]) : Cell{0, 0, 0};
            int        match = -1;
            for (int di = -1; di <= 1; ++di)
              for (int dj = -1; dj <= 1; ++dj)
                for (int dk = -1; dk <= 1; ++dk)
                  {
                    const auto it = first_in_cell.find(Cell{c.i + di, c.j + dj, c.k + dk});
                    if (it == first_in_cell.end())
                      continue;
                    for (int v = it->second; v >= 0; v = next_in_cell[v])
                      if ((mesh.vertices[v] - corners[i]).norm() <= tolerance &&
                          (match < 0 || v < match))
                        match = v;
                  }
            if (match < 0)
              {
                match = mesh.vertices.size();
                mesh.vertices.push_back(corners[i]);
                next_in_cell.push_back(-1);
                auto [it, inserted] = first_in_cell.emplace(c, match);
                if (!inserted)
                  {
                    next_in_cell[match] = it->second;
                    it->second          = match;
                  }
              }
            vertex_of_corner[i] = match;
          }
        for (std::size_t f = 0; f < corners.size() / 3; ++f)
          mesh.triangles.push_back(
            {{vertex_of_corner[3 * f], vertex_of_corner[3 * f + 1], vertex_of_corner[3 * f + 2]}});
      }

      SurfaceMesh
      read_stl(const std::string &file_name)
      {
        std::ifstream      in = open_input(file_name);
        std::ostringstream buffer;
        buffer << in.rdbuf();
        const std::string data = buffer.str();

        const std::vector<Point> corners = is_binary_stl(file_name, data)
                                             ? read_binary_stl_corners(data)
                                             : read_ascii_stl_corners(file_name, data);
        SurfaceMesh              mesh;
        merge_corners(corners, mesh);
        return mesh;
      }

    } // namespace mesh_io_internal
  }   // namespace shell
} // namespace valvefsi
