// Readers for OBJ, STL, gmsh and legacy VTK surface meshes, and an OBJ writer.
//
// All readers report problems as InputError "file:line: what", because the mesh file is user
// input and the message is all the user gets to fix it.

#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/mesh_io.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace valvefsi
{
  namespace shell
  {
    namespace
    {
      using Point = SurfaceMesh::Point;

      std::string
      to_lower(std::string s)
      {
        for (char &c : s)
          c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return s;
      }

      std::string
      to_upper(std::string s)
      {
        for (char &c : s)
          c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        return s;
      }

      std::vector<std::string>
      split(const std::string &line)
      {
        std::vector<std::string> tokens;
        std::istringstream       in(line);
        std::string              token;
        while (in >> token)
          tokens.push_back(token);
        return tokens;
      }

      // strtod/strtoll with a check that the whole token is a number ("1.5x" is an error).
      bool
      parse_double(const std::string &s, double &x)
      {
        if (s.empty())
          return false;
        char *end = nullptr;
        x         = std::strtod(s.c_str(), &end);
        return end == s.c_str() + s.size();
      }

      bool
      parse_integer(const std::string &s, long long &x)
      {
        if (s.empty())
          return false;
        char *end = nullptr;
        errno     = 0;
        x         = std::strtoll(s.c_str(), &end, 10);
        return end == s.c_str() + s.size() && errno != ERANGE;
      }

      [[noreturn]] void
      fail_at(const std::string &file_name, const unsigned int line, const std::string &what)
      {
        throw InputError(file_name + ":" + std::to_string(line) + ": " + what);
      }

      std::ifstream
      open_input(const std::string &file_name)
      {
        std::error_code error;
        if (!std::filesystem::exists(file_name, error))
          throw InputError(file_name + ": mesh file does not exist");
        if (std::filesystem::is_directory(file_name, error))
          throw InputError(file_name + ": is a directory, not a mesh file");
        std::ifstream in(file_name, std::ios::binary);
        if (!in)
          throw InputError(file_name + ": cannot open mesh file for reading");
        return in;
      }

      // Lines with their 1-based number; CRLF line ends are accepted.
      class LineReader
      {
      public:
        explicit LineReader(std::istream &in)
          : in(in)
        {}

        bool
        get(std::string &line)
        {
          if (!std::getline(in, line))
            return false;
          ++line_number;
          if (!line.empty() && line.back() == '\r')
            line.pop_back();
          return true;
        }

        unsigned int line_number = 0;

      private:
        std::istream &in;
      };

      // Whitespace-separated tokens regardless of line breaks (ASCII STL, VTK), each with the
      // line it came from.
      class TokenReader
      {
      public:
        TokenReader(LineReader &lines, const std::string &file_name)
          : lines(lines)
          , file_name(file_name)
        {}

        bool
        peek(std::string &token)
        {
          if (!fill())
            return false;
          token = tokens[position];
          return true;
        }

        bool
        next(std::string &token)
        {
          if (!peek(token))
            return false;
          ++position;
          return true;
        }

        std::string
        expect(const std::string &what)
        {
          std::string token;
          if (!next(token))
            fail("unexpected end of file, expected " + what);
          return token;
        }

        // Keywords are compared case-insensitively: exporters disagree on case.
        void
        expect_keyword(const std::string &keyword)
        {
          const std::string token = expect("'" + keyword + "'");
          if (to_lower(token) != to_lower(keyword))
            fail("expected '" + keyword + "', found '" + token + "'");
        }

        double
        expect_double(const std::string &what)
        {
          const std::string token = expect(what);
          double            x;
          if (!parse_double(token, x))
            fail("expected " + what + ", found '" + token + "'");
          return x;
        }

        long long
        expect_integer(const std::string &what)
        {
          const std::string token = expect(what);
          long long         x;
          if (!parse_integer(token, x))
            fail("expected " + what + ", found '" + token + "'");
          return x;
        }

        long long
        expect_count(const std::string &what)
        {
          const long long n = expect_integer(what);
          if (n < 0)
            fail(what + " must not be negative, found " + std::to_string(n));
          return n;
        }

        void
        skip_rest_of_line()
        {
          position = tokens.size();
        }

        // For VTK METADATA blocks, which end at an empty line.
        void
        skip_to_blank_line()
        {
          skip_rest_of_line();
          std::string line;
          while (lines.get(line))
            if (split(line).empty())
              break;
          current_line = lines.line_number;
        }

        unsigned int
        line() const
        {
          return current_line;
        }

        [[noreturn]] void
        fail(const std::string &what) const
        {
          fail_at(file_name, current_line, what);
        }

      private:
        bool
        fill()
        {
          while (position == tokens.size())
            {
              std::string line;
              if (!lines.get(line))
                {
                  current_line = std::max(lines.line_number, 1u);
                  return false;
                }
              tokens       = split(line);
              position     = 0;
              current_line = lines.line_number;
            }
          return true;
        }

        LineReader              &lines;
        const std::string       &file_name;
        std::vector<std::string> tokens;
        std::size_t              position     = 0;
        unsigned int             current_line = 0;
      };

      // Exporters write a triangle with a collapsed edge as "f 1 2 3 3"; accept that, but no
      // genuine polygons: triangulating them here would hide a meshing mistake.
      bool
      as_triangle(const std::vector<long long> &ids, std::array<int, 3> &triangle)
      {
        std::vector<long long> reduced;
        if (ids.size() == 3)
          reduced = ids;
        else
          {
            for (const long long id : ids)
              if (reduced.empty() || reduced.back() != id)
                reduced.push_back(id);
            while (reduced.size() > 1 && reduced.front() == reduced.back())
              reduced.pop_back();
          }
        if (reduced.size() != 3)
          return false;
        for (unsigned int c = 0; c < 3; ++c)
          triangle[c] = static_cast<int>(reduced[c]);
        return true;
      }

      std::string
      polygon_message(const std::size_t n)
      {
        return "face with " + std::to_string(n) + " vertices; only triangles are supported" +
               (n > 3 ? " (triangulate the mesh before exporting it)" : "");
      }

      // Keeps the points that triangles use, in file order; the triangles index @p points.
      void
      keep_used_points(const std::vector<Point>              &points,
                       const std::vector<std::array<int, 3>> &triangles,
                       SurfaceMesh                           &mesh)
      {
        std::vector<int> new_index(points.size(), -1);
        for (const auto &triangle : triangles)
          for (const int p : triangle)
            new_index[p] = 0;
        for (std::size_t p = 0; p < points.size(); ++p)
          if (new_index[p] == 0)
            {
              new_index[p] = mesh.vertices.size();
              mesh.vertices.push_back(points[p]);
            }
        for (const auto &triangle : triangles)
          mesh.triangles.push_back(
            {{new_index[triangle[0]], new_index[triangle[1]], new_index[triangle[2]]}});
      }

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

      // gmsh files are line oriented: every node, element and block header is one line.
      class MshReader
      {
      public:
        MshReader(std::istream &in, const std::string &file_name)
          : lines(in)
          , file_name(file_name)
        {}

        // Next non-blank line, split into tokens; false at the end of the file.
        bool
        next()
        {
          std::string line;
          while (lines.get(line))
            {
              tokens = split(line);
              if (!tokens.empty())
                return true;
            }
          tokens.clear();
          return false;
        }

        void
        next_in(const std::string &section, const unsigned int section_line)
        {
          if (!next())
            fail("unexpected end of file in the " + section + " section started at line " +
                 std::to_string(section_line));
        }

        void
        require(const std::size_t n, const std::string &what) const
        {
          if (tokens.size() < n)
            fail("expected " + what);
        }

        long long
        integer(const std::size_t i, const std::string &what) const
        {
          long long x;
          if (i >= tokens.size() || !parse_integer(tokens[i], x))
            fail("expected " + what + (i < tokens.size() ? ", found '" + tokens[i] + "'" : ""));
          return x;
        }

        long long
        count(const std::size_t i, const std::string &what) const
        {
          const long long n = integer(i, what);
          if (n < 0)
            fail(what + " must not be negative");
          return n;
        }

        double
        real(const std::size_t i, const std::string &what) const
        {
          double x;
          if (i >= tokens.size() || !parse_double(tokens[i], x))
            fail("expected " + what + (i < tokens.size() ? ", found '" + tokens[i] + "'" : ""));
          return x;
        }

        [[noreturn]] void
        fail(const std::string &what) const
        {
          fail_at(file_name, std::max(lines.line_number, 1u), what);
        }

        unsigned int
        line() const
        {
          return lines.line_number;
        }

        std::vector<std::string> tokens;

      private:
        LineReader         lines;
        const std::string &file_name;
      };

      SurfaceMesh
      read_msh(const std::string &file_name)
      {
        std::ifstream in = open_input(file_name);
        MshReader     msh(in, file_name);

        if (!msh.next() || msh.tokens[0] != "$MeshFormat")
          msh.fail("not a gmsh file: expected '$MeshFormat'");
        msh.next_in("$MeshFormat", msh.line());
        msh.require(3, "'version file-type data-size'");
        const double version = msh.real(0, "a format version");
        if (msh.integer(1, "a file type") != 0)
          msh.fail("binary gmsh files are not supported; export the mesh as ASCII");
        const bool version_2 = version >= 2 && version < 3;
        if (!version_2 && std::abs(version - 4.1) > 1e-9)
          msh.fail("gmsh format version " + msh.tokens[0] +
                   " is not supported; export the mesh in format 2.2 or 4.1");
        msh.next_in("$MeshFormat", msh.line());
        if (msh.tokens[0] != "$EndMeshFormat")
          msh.fail("expected '$EndMeshFormat', found '" + msh.tokens[0] + "'");

        std::vector<Point>                    points;
        std::unordered_map<long long, int>    point_of_tag;
        std::vector<std::array<long long, 3>> triangle_tags;
        std::vector<unsigned int>             triangle_line;
        long long                             n_second_order_triangles = 0;
        bool                                  have_nodes = false, have_elements = false;

        const auto add_node = [&](const long long tag, const Point &p) {
          if (!point_of_tag.emplace(tag, static_cast<int>(points.size())).second)
            msh.fail("node tag " + std::to_string(tag) + " is defined twice");
          points.push_back(p);
        };
        const auto read_coordinates = [&](const std::size_t first) {
          Point p;
          for (unsigned int d = 0; d < 3; ++d)
            p[d] = msh.real(first + d, "a node coordinate");
          return p;
        };
        const auto add_element =
          [&](const long long type, const std::size_t first_node, const std::size_t n_tokens) {
            if (type == 2)
              {
                if (n_tokens != first_node + 3)
                  msh.fail("a triangle (element type 2) needs exactly 3 nodes");
                triangle_tags.push_back({{msh.integer(first_node, "a node tag"),
                                          msh.integer(first_node + 1, "a node tag"),
                                          msh.integer(first_node + 2, "a node tag")}});
                triangle_line.push_back(msh.line());
              }
            else if (type == 9)
              ++n_second_order_triangles;
          };

        while (msh.next())
          {
            const std::string  section      = msh.tokens[0];
            const unsigned int section_line = msh.line();
            if (section.empty() || section[0] != '$')
              msh.fail("expected a section such as '$Nodes', found '" + section + "'");
            const std::string end = "$End" + section.substr(1);

            if (section == "$Nodes")
              {
                have_nodes = true;
                msh.next_in(section, section_line);
                if (version_2)
                  {
                    const long long n_nodes = msh.count(0, "the number of nodes");
                    for (long long i = 0; i < n_nodes; ++i)
                      {
                        msh.next_in(section, section_line);
                        msh.require(4, "'node-tag x y z'");
                        add_node(msh.integer(0, "a node tag"), read_coordinates(1));
                      }
                  }
                else
                  {
                    msh.require(4, "'numEntityBlocks numNodes minNodeTag maxNodeTag'");
                    const long long n_blocks = msh.count(0, "the number of node blocks");
                    for (long long b = 0; b < n_blocks; ++b)
                      {
                        msh.next_in(section, section_line);
                        msh.require(4, "'entityDim entityTag parametric numNodesInBlock'");
                        const long long n_in_block = msh.count(3, "the number of nodes in block");
                        std::vector<long long> tags;
                        for (long long i = 0; i < n_in_block; ++i)
                          {
                            msh.next_in(section, section_line);
                            tags.push_back(msh.integer(0, "a node tag"));
                          }
                        // Parametric coordinates, if any, follow x y z on the same line.
                        for (long long i = 0; i < n_in_block; ++i)
                          {
                            msh.next_in(section, section_line);
                            msh.require(3, "'x y z'");
                            add_node(tags[i], read_coordinates(0));
                          }
                      }
                  }
              }
            else if (section == "$Elements")
              {
                have_elements = true;
                msh.next_in(section, section_line);
                if (version_2)
                  {
                    const long long n_elements = msh.count(0, "the number of elements");
                    for (long long i = 0; i < n_elements; ++i)
                      {
                        msh.next_in(section, section_line);
                        msh.require(3, "'elm-number elm-type number-of-tags ...'");
                        const long long type   = msh.integer(1, "an element type");
                        const long long n_tags = msh.count(2, "the number of tags");
                        add_element(type, 3 + n_tags, msh.tokens.size());
                      }
                  }
                else
                  {
                    msh.require(4, "'numEntityBlocks numElements minElementTag maxElementTag'");
                    const long long n_blocks = msh.count(0, "the number of element blocks");
                    for (long long b = 0; b < n_blocks; ++b)
                      {
                        msh.next_in(section, section_line);
                        msh.require(4, "'entityDim entityTag elementType numElementsInBlock'");
                        const long long type = msh.integer(2, "an element type");
                        const long long n_in_block =
                          msh.count(3, "the number of elements in block");
                        for (long long i = 0; i < n_in_block; ++i)
                          {
                            msh.next_in(section, section_line);
                            add_element(type, 1, msh.tokens.size());
                          }
                      }
                  }
              }
            else
              {
                // $PhysicalNames, $Entities, $NodeData, ...: not needed for the surface.
                do
                  msh.next_in(section, section_line);
                while (msh.tokens[0] != end);
                continue;
              }

            msh.next_in(section, section_line);
            if (msh.tokens[0] != end)
              msh.fail("expected '" + end + "', found '" + msh.tokens[0] +
                       "' (do the counts in the " + section + " section match its entries?)");
          }

        if (!have_nodes)
          throw InputError(file_name + ": no $Nodes section");
        if (!have_elements)
          throw InputError(file_name + ": no $Elements section");
        if (triangle_tags.empty())
          throw InputError(
            file_name + ": no 3-node triangle elements (gmsh type 2)" +
            (n_second_order_triangles > 0
               ? "; second-order triangles (type 9) are not supported, export a first-order mesh"
               : ""));

        std::vector<std::array<int, 3>> triangles;
        for (std::size_t t = 0; t < triangle_tags.size(); ++t)
          {
            std::array<int, 3> triangle;
            for (unsigned int c = 0; c < 3; ++c)
              {
                const auto it = point_of_tag.find(triangle_tags[t][c]);
                if (it == point_of_tag.end())
                  fail_at(file_name,
                          triangle_line[t],
                          "triangle refers to node tag " + std::to_string(triangle_tags[t][c]) +
                            ", which is not defined in $Nodes");
                triangle[c] = it->second;
              }
            triangles.push_back(triangle);
          }
        SurfaceMesh mesh;
        keep_used_points(points, triangles, mesh);
        return mesh;
      }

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
    } // namespace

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
