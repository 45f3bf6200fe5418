// ShellModel: residual and tangent of the strain energy (hyper-dual numbers, OpenMP threads),
// the penalty supports of edges and points, and the accepted state.
#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/shell_model.h>
#include <valvefsi/shell/sparse_direct.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "shell_kinematics.h"
#include <omp.h>

namespace valvefsi
{
  namespace shell
  {
    using namespace kinematics;

    void
    ShellModel::add_block_matrix(const std::vector<int> &vertices,
                                 const std::vector<int> &block_offset,
                                 const Eigen::MatrixXd  &k,
                                 double                 *values) const
    {
      const unsigned int n     = vertices.size();
      const int         *outer = pattern.outerIndexPtr();
      for (unsigned int J = 0; J < n; ++J)
        for (int d = 0; d < 3; ++d)
          {
            const int col = 3 * vertices[J] + d;
            for (unsigned int I = 0; I < n; ++I)
              {
                double *x = values + outer[col] + block_offset[I * n + J];
                for (int c = 0; c < 3; ++c)
                  x[c] += k(3 * I + c, 3 * J + d);
              }
          }
    }

    void
    ShellModel::assemble(const Eigen::VectorXd       &u,
                         const double                 lambda,
                         Eigen::VectorXd             &R,
                         Eigen::SparseMatrix<double> *K,
                         Eigen::VectorXd             *R_lambda,
                         double                      *force_scale) const
    {
      R.setZero(n_dofs());
      Eigen::VectorXd internal, loads; // only for force_scale
      if (force_scale)
        {
          internal.setZero(n_dofs());
          loads.setZero(n_dofs());
        }
      if (R_lambda)
        R_lambda->setZero(n_dofs());
      if (K)
        *K = pattern; // values zero
      double *const values = K ? K->valuePtr() : nullptr;
      const double  h      = settings.thickness;

      // elements: a fixed number of lanes, each a contiguous range of elements summed into
      // its own vectors and matrix values, merged in lane order; threads take whole lanes.
      // The sums are then the same for any number of threads (with one partial sum per
      // thread, a run on 1 and on 2 threads differed in the last digit, which a chaotic
      // collapse such as the hemisphere's folding amplifies).
      const bool  want_lambda = R_lambda != nullptr;
      std::string failure;
      const int   n_lanes = std::min<std::size_t>(4, std::max<std::size_t>(1, elements.size()));
      struct Lane
      {
        Eigen::VectorXd     R, Rl, internal, loads;
        std::vector<double> values;
      };
      std::vector<Lane> lanes(n_lanes);
#pragma omp parallel for schedule(dynamic, 1)
      for (int l = 0; l < n_lanes; ++l)
        {
          Lane &lane = lanes[l];
          lane.R.setZero(n_dofs());
          if (want_lambda)
            lane.Rl.setZero(n_dofs());
          if (force_scale)
            {
              lane.internal.setZero(n_dofs());
              lane.loads.setZero(n_dofs());
            }
          lane.values.assign(K ? pattern.nonZeros() : 0, 0.);
          Eigen::VectorXd &R_t = lane.R, &Rl_t = lane.Rl, &internal_t = lane.internal,
                          &loads_t      = lane.loads;
          std::vector<double> &values_t = lane.values;
          const std::size_t    first    = elements.size() * l / n_lanes;
          const std::size_t    last     = elements.size() * (l + 1) / n_lanes;
          // scratch of the lane, sized by the largest element met so far
          Eigen::VectorXd                          re;
          Eigen::MatrixXd                          ke;
          Eigen::Matrix<double, 5, Eigen::Dynamic> D, T;
          std::array<Eigen::MatrixXd, 6>           kb; // blocks (c, d), c <= d
          std::array<Eigen::MatrixXd, 9>           kf; // follower pressure, all (c, d)
          static constexpr std::array<int, 6>      pair_c   = {{0, 0, 0, 1, 1, 2}};
          static constexpr std::array<int, 6>      pair_d   = {{0, 1, 2, 1, 2, 2}};
          const bool                               follower = K && settings.pressure != 0.;
          for (std::size_t k = first; k < last; ++k)
            {
              try
                {
                  const auto        &e = elements[k];
                  const unsigned int n = e.vertices.size();
                  re.setZero(3 * n);
                  if (K)
                    {
                      D.resize(5, n);
                      T.resize(5, n);
                      for (auto &b : kb)
                        b.setZero(n, n);
                      if (follower)
                        for (auto &b : kf)
                          b.setZero(n, n);
                    }
                  for (const auto &q : e.qp)
                    {
                      // displacement derivatives d_j; current surface derivatives a_j = A_j + d_j
                      Eigen::Vector3d d[5], a[5];
                      for (auto &x : d)
                        x.setZero();
                      for (unsigned int i = 0; i < n; ++i)
                        {
                          const auto ui = u.segment<3>(3 * e.vertices[i]);
                          for (int j = 0; j < 5; ++j)
                            d[j] += q.shape[i][j + 1] * ui;
                        }
                      for (int j = 0; j < 5; ++j)
                        a[j] = q.A[j] + d[j];
                      // strains and their derivatives in the 15 surface derivatives
                      const StrainJet  jet(d, q, settings.linear_kinematics);
                      Material::Values W;
                      material->evaluate(jet.value, h, W);
                      W.value *= q.modulus;
                      W.gradient *= q.modulus;
                      W.hessian *= q.modulus;
                      // chain rule: dW/da = S^T g, d2W/da2 = S^T H S + sum_i g_i d2s_i/da2
                      const Eigen::Matrix<double, 6, 15> &S    = jet.S;
                      const Eigen::Matrix<double, 15, 1>  grad = S.transpose() * W.gradient;
                      for (unsigned int i = 0; i < n; ++i)
                        for (int j = 0; j < 5; ++j)
                          {
                            re.segment<3>(3 * i) +=
                              (q.jxw * q.shape[i][j + 1]) * grad.segment<3>(3 * j);
                            if (force_scale)
                              internal_t.segment<3>(3 * e.vertices[i]) +=
                                (q.jxw * q.shape[i][j + 1]) * grad.segment<3>(3 * j);
                          }

                      // follower pressure p a3 da = p (a1 x a2) dxi
                      const Eigen::Vector3d n12 = a[0].cross(a[1]);
                      if (settings.pressure != 0.)
                        for (unsigned int i = 0; i < n; ++i)
                          {
                            const Eigen::Vector3d f =
                              (q.weight * settings.pressure * q.shape[i][0]) * n12;
                            re.segment<3>(3 * i) -= lambda * f;
                            if (force_scale)
                              loads_t.segment<3>(3 * e.vertices[i]) += lambda * f;
                            if (want_lambda)
                              Rl_t.segment<3>(3 * e.vertices[i]) -= f;
                          }
                      if (settings.body_force.squaredNorm() > 0.)
                        for (unsigned int i = 0; i < n; ++i)
                          {
                            const Eigen::Vector3d f =
                              (q.jxw * h * q.shape[i][0]) * settings.body_force;
                            re.segment<3>(3 * i) -= lambda * f;
                            if (force_scale)
                              loads_t.segment<3>(3 * e.vertices[i]) += lambda * f;
                            if (want_lambda)
                              Rl_t.segment<3>(3 * e.vertices[i]) -= f;
                          }

                      if (settings.surface_load)
                        for (unsigned int i = 0; i < n; ++i)
                          {
                            const Eigen::Vector3d f = (q.jxw * q.shape[i][0]) * q.load;
                            re.segment<3>(3 * i) -= lambda * f;
                            if (force_scale)
                              loads_t.segment<3>(3 * e.vertices[i]) += lambda * f;
                            if (want_lambda)
                              Rl_t.segment<3>(3 * e.vertices[i]) -= f;
                          }

                      if (!K)
                        continue;
                      const Eigen::Matrix<double, 6, 15> WS = W.hessian.lazyProduct(S);
                      Eigen::Matrix<double, 15, 15>      H =
                        S.transpose().lazyProduct(WS) + jet.weighted_hessian(W.gradient);
                      H *= q.jxw;
                      // k_(I c),(J d) = sum_st D_sI H_(s c),(t d) D_tJ: for each pair (c, d) the
                      // n x n block D^T H_cd D; H is symmetric, so block (d, c) is the
                      // transpose of block (c, d) and six of the nine are computed
                      for (unsigned int i = 0; i < n; ++i)
                        for (int s = 0; s < 5; ++s)
                          D(s, i) = q.shape[i][s + 1];
                      for (int p = 0; p < 6; ++p)
                        {
                          Eigen::Matrix<double, 5, 5> Hp;
                          for (int s = 0; s < 5; ++s)
                            for (int t = 0; t < 5; ++t)
                              Hp(s, t) = H(3 * s + pair_c[p], 3 * t + pair_d[p]);
                          // coefficient-wise products: Eigen's blocked GEMM costs more than
                          // it saves at these sizes (n ~ 12)
                          T.noalias() = Hp.lazyProduct(D);
                          kb[p].noalias() += D.transpose().lazyProduct(T);
                        }
                      if (follower)
                        {
                          // d(a1 x a2) = da1 x a2 + a1 x da2 = -[a2]x da1 + [a1]x da2
                          const double c        = lambda * q.weight * settings.pressure;
                          const double S1[3][3] = {{0, a[1][2], -a[1][1]},
                                                   {-a[1][2], 0, a[1][0]},
                                                   {a[1][1], -a[1][0], 0}};
                          const double S2[3][3] = {{0, -a[0][2], a[0][1]},
                                                   {a[0][2], 0, -a[0][0]},
                                                   {-a[0][1], a[0][0], 0}};
                          for (int cc = 0; cc < 3; ++cc)
                            for (int dd = 0; dd < 3; ++dd)
                              {
                                if (cc == dd)
                                  continue;
                                const double     s1 = c * S1[cc][dd], s2 = c * S2[cc][dd];
                                Eigen::MatrixXd &b = kf[3 * cc + dd];
                                for (unsigned int J = 0; J < n; ++J)
                                  {
                                    const double r = s1 * D(0, J) + s2 * D(1, J);
                                    for (unsigned int I = 0; I < n; ++I)
                                      b(I, J) -= q.shape[I][0] * r;
                                  }
                              }
                        }
                    }
                  for (unsigned int i = 0; i < n; ++i)
                    R_t.segment<3>(3 * e.vertices[i]) += re.segment<3>(3 * i);
                  if (K)
                    {
                      ke.resize(3 * n, 3 * n);
                      for (int p = 0; p < 6; ++p)
                        {
                          const int c = pair_c[p], dd = pair_d[p];
                          for (unsigned int J = 0; J < n; ++J)
                            for (unsigned int I = 0; I < n; ++I)
                              {
                                ke(3 * I + c, 3 * J + dd) = kb[p](I, J);
                                ke(3 * J + dd, 3 * I + c) = kb[p](I, J);
                              }
                        }
                      if (follower)
                        for (int cd = 0; cd < 9; ++cd)
                          for (unsigned int J = 0; J < n; ++J)
                            for (unsigned int I = 0; I < n; ++I)
                              ke(3 * I + cd / 3, 3 * J + cd % 3) += kf[cd](I, J);
                      add_block_matrix(e.vertices, e.block_offset, ke, values_t.data());
                    }
                }
              catch (const std::exception &e)
                {
                  // an exception must not leave the parallel region: keep the first, throw later
#pragma omp critical(valvefsi_shell_assembly_failure)
                  if (failure.empty())
                    failure = e.what();
                }
            }
        }
      // merge in lane order: the sums depend neither on timing nor on the thread count
      for (const auto &lane : lanes)
        {
          R += lane.R;
          if (want_lambda)
            *R_lambda += lane.Rl;
          if (force_scale)
            {
              internal += lane.internal;
              loads += lane.loads;
            }
          for (std::size_t i = 0; i < lane.values.size(); ++i)
            values[i] += lane.values[i];
        }

      if (!failure.empty())
        throw SolverError(failure);

      // boundary edges: penalty supports and edge loads, energies of x, a1, a2 at edge points
      for (const auto &p : edge_points)
        {
          const unsigned int n = p.vertices.size();
          // displacement U and tangent increments d1, d2 are the variables: no cancellation
          // between reference and current quantities
          Eigen::Vector3d x = Eigen::Vector3d::Zero(), d1 = x, d2 = x;
          for (unsigned int i = 0; i < n; ++i)
            {
              const auto ui = u.segment<3>(3 * p.vertices[i]);
              x += p.shape[i][0] * ui;
              d1 += p.shape[i][1] * ui;
              d2 += p.shape[i][2] * ui;
            }
          Vec3<HD9> X, D1, D2;
          for (int c = 0; c < 3; ++c)
            {
              X[c]  = HD9::variable(c, x[c]);
              D1[c] = HD9::variable(3 + c, d1[c]);
              D2[c] = HD9::variable(6 + c, d2[c]);
            }
          const Vec3<HD9> da3 = settings.linear_kinematics
                                  ? linear_normal_change(p.A1, p.A2, D1, D2)
                                  : normal_change(p.A1, p.A2, D1, D2);
          Vec3<HD9>       a3;
          for (int c = 0; c < 3; ++c)
            a3[c] = p.A3[c] + da3[c];

          HD9                         energy(0.);
          Eigen::Matrix<double, 9, 1> energy_lambda = Eigen::Matrix<double, 9, 1>::Zero();
          if (p.support >= 0)
            {
              // penalty beta/2 g^2 for every constraint gap g
              std::vector<HD9> g;
              double           beta;
              support_gaps(p, X, da3, g, beta);
              for (unsigned int k = 0; k < g.size(); ++k)
                energy += (0.5 * beta) * g[k] * g[k];
            }
          if (p.load >= 0)
            {
              const auto &load = settings.edge_loads[p.load];
              for (int c = 0; c < 3; ++c)
                {
                  energy += (-lambda * load.force_per_length[c]) * X[c];
                  energy_lambda[c] += -load.force_per_length[c];
                }
              if (load.moment_per_length != 0.)
                {
                  // rotation of the normal about the reference edge tangent, unwrapped from the
                  // last accepted state so that it can exceed pi
                  const Vec3<HD9> ref = {{p.a3_accepted[0], p.a3_accepted[1], p.a3_accepted[2]}};
                  Vec3<HD9>       rc  = cross(ref, a3);
                  const HD9       sn  = dot(rc, p.tangent);
                  const HD9       cs  = dot(ref, a3);
                  const HD9 theta = settings.linear_kinematics ? dot(cross(p.A3, da3), p.tangent)
                                                               : p.theta_accepted + atan2(sn, cs);
                  energy += (-lambda * load.moment_per_length) * theta;
                  energy_lambda += -load.moment_per_length * theta.g;
                }
            }
          energy *= p.weight;
          energy_lambda *= p.weight;
          if (force_scale && p.load >= 0)
            for (unsigned int i = 0; i < n; ++i)
              for (int j = 0; j < 3; ++j)
                loads.segment<3>(3 * p.vertices[i]) -=
                  lambda * p.shape[i][j] * energy_lambda.segment<3>(3 * j);
          for (unsigned int i = 0; i < n; ++i)
            {
              const int v = p.vertices[i];
              for (int j = 0; j < 3; ++j)
                {
                  R.segment<3>(3 * v) += p.shape[i][j] * energy.g.segment<3>(3 * j);
                  if (R_lambda)
                    R_lambda->segment<3>(3 * v) += p.shape[i][j] * energy_lambda.segment<3>(3 * j);
                }
            }
          if (K)
            {
              Eigen::MatrixXd kp(3 * n, 3 * n);
              for (unsigned int I = 0; I < n; ++I)
                for (unsigned int J = 0; J < n; ++J)
                  {
                    Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
                    for (int s = 0; s < 3; ++s)
                      for (int t = 0; t < 3; ++t)
                        k += (p.shape[I][s] * p.shape[J][t]) * energy.h.block<3, 3>(3 * s, 3 * t);
                    kp.block<3, 3>(3 * I, 3 * J) = k;
                  }
              add_block_matrix(p.vertices, p.block_offset, kp, values);
            }
        }

      for (const auto &[v, f] : point_forces)
        for (const auto &[w, weight] : limit_stencil[v])
          {
            R.segment<3>(3 * w) -= lambda * weight * f;
            if (force_scale)
              loads.segment<3>(3 * w) += lambda * weight * f;
            if (R_lambda)
              R_lambda->segment<3>(3 * w) -= weight * f;
          }

      // point supports: energy beta/2 |x|^2 of the limit point displacement x = sum w_k u_k
      const double beta_point = settings.penalty_factor * material->reference_modulus() * h;
      for (const auto &p : point_supports)
        {
          const unsigned int n = p.vertices.size();
          Eigen::Vector3d    x = Eigen::Vector3d::Zero();
          for (unsigned int i = 0; i < n; ++i)
            x += p.weights[i] * u.segment<3>(3 * p.vertices[i]);
          x = x.cwiseProduct(p.held);
          for (unsigned int i = 0; i < n; ++i)
            R.segment<3>(3 * p.vertices[i]) += (beta_point * p.weights[i]) * x;
          if (K)
            {
              Eigen::MatrixXd kp = Eigen::MatrixXd::Zero(3 * n, 3 * n);
              for (unsigned int I = 0; I < n; ++I)
                for (unsigned int J = 0; J < n; ++J)
                  kp.block<3, 3>(3 * I, 3 * J).diagonal() =
                    (beta_point * p.weights[I] * p.weights[J]) * p.held;
              add_block_matrix(p.vertices, p.block_offset, kp, values);
            }
        }

      if (force_scale)
        *force_scale = std::max(internal.norm(), loads.norm());
    }

    template <typename Number>
    void
    ShellModel::support_gaps(const EdgePoint     &p,
                             const Vec3<Number>  &U,
                             const Vec3<Number>  &da3,
                             std::vector<Number> &g,
                             double              &beta) const
    {
      const auto  &sup     = settings.supports[p.support];
      const double modulus = material->reference_modulus(), h = settings.thickness;
      g.clear();
      if (p.terms == 1) // displacement
        {
          beta = settings.penalty_factor * modulus * h / p.length_scale;
          if (sup.kind == ShellSettings::Support::symmetry)
            g.push_back(dot(U, sup.plane_normal));
          else
            for (int c = 0; c < 3; ++c)
              if (sup.components[c])
                g.push_back(U[c]);
        }
      else // rotation
        {
          beta = settings.penalty_factor * modulus * h * h * h / (12. * p.length_scale);
          if (sup.kind == ShellSettings::Support::symmetry)
            g.push_back(dot(da3, sup.plane_normal));
          else
            // rotation about the edge tangent only ((a3 - A3) along the in-plane edge normal);
            // the twist about that normal follows from the displacement trace, constraining it
            // twice locks
            g.push_back(dot(da3, Eigen::Vector3d(p.A3.cross(p.tangent))));
        }
    }

    void
    ShellModel::accept_state(const Eigen::VectorXd &u)
    {
      for (auto &p : edge_points)
        {
          if (p.load < 0 || settings.edge_loads[p.load].moment_per_length == 0.)
            continue;
          Eigen::Vector3d a1 = Eigen::Vector3d::Zero(), a2 = a1;
          for (unsigned int i = 0; i < p.vertices.size(); ++i)
            {
              const Eigen::Vector3d x =
                mesh.vertices[p.vertices[i]] + u.segment<3>(3 * p.vertices[i]);
              a1 += p.shape[i][1] * x;
              a2 += p.shape[i][2] * x;
            }
          const Eigen::Vector3d a3 = unit_normal(a1, a2);
          p.theta_accepted +=
            std::atan2(p.a3_accepted.cross(a3).dot(p.tangent), p.a3_accepted.dot(a3));
          p.a3_accepted = a3;
        }
    }

  } // namespace shell
} // namespace valvefsi
