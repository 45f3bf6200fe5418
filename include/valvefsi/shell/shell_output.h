// ParaView output of the limit surface of a shell.
#ifndef valvefsi_shell_shell_output_h
#define valvefsi_shell_shell_output_h

#include <valvefsi/shell/shell_model.h>

#include <string>

namespace valvefsi
{
  namespace shell
  {
    /**
     * Writes the exact limit surface (not the control net): every element is sampled on a
     * lattice of 4^n sub-triangles. Point data: displacement. Cell data (element centroid values,
     * material frame): membrane strain E11/E22/E12, bending strain K11/K22/K12, major and minor
     * in-plane principal Green-Lagrange strains (MIPE), membrane forces, bending moments.
     */
    class ShellOutput
    {
    public:
      ShellOutput(const ShellModel &model, unsigned int subdivisions);
      void
      write(const std::string &vtu_path, const Eigen::VectorXd &u) const;

    private:
      struct Sample
      {
        std::vector<std::pair<int, double>> weights; // control vertex, shape value
      };
      const ShellModel               &model;
      unsigned int                    m;         // 2^subdivisions
      std::vector<Sample>             samples;   // per element, (m+1)(m+2)/2 points
      std::vector<std::array<int, 3>> triangles; // into samples
      std::vector<int>                element_of_triangle;
    };
  } // namespace shell
} // namespace valvefsi

#endif
