// Shared by the mesh readers (mesh_io*.cc): tokenizers that keep line numbers, number parsing
// that rejects trailing garbage, and the steps every format needs. Internal to the shell module.
#ifndef valvefsi_shell_mesh_io_tools_h
#define valvefsi_shell_mesh_io_tools_h

#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/surface_mesh.h>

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
    namespace mesh_io_internal
    {
      using Point = SurfaceMesh::Point;

      inline std::string
      to_lower(std::string s)
      {
        for (char &c : s)
          c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return s;
      }

      inline std::string
      to_upper(std::string s)
      {
        for (char &c : s)
          c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        return s;
      }

      inline std::vector<std::string>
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
      inline bool
      parse_double(const std::string &s, double &x)
      {
        if (s.empty())
          return false;
        char *end = nullptr;
        x         = std::strtod(s.c_str(), &end);
        return end == s.c_str() + s.size();
      }

      inline bool
      parse_integer(const std::string &s, long long &x)
      {
        if (s.empty())
          return false;
        char *end = nullptr;
        errno     = 0;
        x         = std::strtoll(s.c_str(), &end, 10);
        return end == s.c_str() + s.size() && errno != ERANGE;
      }

      [[noreturn]] inline void
      fail_at(const std::string &file_name, const unsigned int line, const std::string &what)
      {
        throw InputError(file_name + ":" + std::to_string(line) + ": " + what);
      }

      inline std::ifstream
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
      inline bool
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

      inline std::string
      polygon_message(const std::size_t n)
      {
        return "face with " + std::to_string(n) + " vertices; only triangles are supported" +
               (n > 3 ? " (triangulate the mesh before exporting it)" : "");
      }

      // Keeps the points that triangles use, in file order; the triangles index @p points.
      inline void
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
      read_obj(const std::string &file_name);
      SurfaceMesh
      read_stl(const std::string &file_name);
      SurfaceMesh
      read_msh(const std::string &file_name);
      SurfaceMesh
      read_vtk(const std::string &file_name);
    } // namespace mesh_io_internal
  }   // namespace shell
} // namespace valvefsi

#endif
