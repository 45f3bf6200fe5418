// Equality constraints on the unknown of an implicit step, enforced with Lagrange multipliers.
#ifndef valvefsi_shell_step_constraint_h
#define valvefsi_shell_step_constraint_h

#include <Eigen/Core>

#include <functional>
#include <tuple>
#include <utility>
#include <vector>

namespace valvefsi
{
  namespace shell
  {
    /**
     * One constraint g(u) = 0 on the displacements at the end of a step, linearised where it
     * is evaluated: its value g and gradient (global dof, dg/du_dof). Its multiplier mu is the
     * force mu dg/du on the dofs (a contact force for mu > 0 when g is a gap).
     */
    struct StepConstraint
    {
      std::vector<std::pair<int, double>> gradient;
      double                              value = 0.;
      /// Second derivatives d^2 g / du_i du_j (global dofs; may be empty): with the multiplier
      /// mu they add -mu d^2 g / du^2 to the tangent.
      std::vector<std::tuple<int, int, double>> curvature;
    };

    /// The constraints of a step at displacements u (the same set, in the same order, at
    /// every Newton iteration of the step).
    using StepConstraints =
      std::function<void(const Eigen::VectorXd &u, std::vector<StepConstraint> &rows)>;
  } // namespace shell
} // namespace valvefsi

#endif
