// gmsh .msh reader (ASCII formats 2.x and 4.1): the 3-node triangles of a file.

#include "mesh_io_tools.h"

namespace valvefsi
{
  namespace shell
  {
    namespace mesh_io_internal
    {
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

    } // namespace mesh_io_internal
  }   // namespace shell
} // namespace valvefsi
