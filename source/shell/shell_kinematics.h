// Kinematics of the Kirchhoff-Love shell shared by the ShellModel files (setup, assembly,
// queries): quadrature rules on the parameter triangle, the Cartesian membrane and bending
// strains of a displacement (any number type: double or hyper-dual), and their jets.
// Internal to the shell module.
#ifndef valvefsi_shell_shell_kinematics_h
#define valvefsi_shell_shell_kinematics_h

#include <valvefsi/core/exceptions.h>

#include <valvefsi/shell/shell_model.h>

#include <cmath>
#include <utility>
#include <vector>

namespace valvefsi
{
  namespace shell
  {
    namespace kinematics
    {
      // internal linkage in each ShellModel file, as when these lived in one file: GCC inlines
      // normal_change and cross into the element loop only then (3-4 % of the valve cycle)
      namespace
      {
        using HD9 = HyperDual<9>;

        // quadrature on the parameter triangle {xi1, xi2 >= 0, xi1 + xi2 <= 1}, weights sum to 1/2
        inline std::vector<std::pair<Eigen::Vector2d, double>>
        triangle_rule(const unsigned int n)
        {
          std::vector<std::pair<Eigen::Vector2d, double>> r;
          if (n == 1)
            r.push_back({Eigen::Vector2d(1. / 3., 1. / 3.), 0.5});
          else if (n == 3)
            {
              for (const auto &p : {Eigen::Vector2d(1. / 6., 1. / 6.),
                                    Eigen::Vector2d(2. / 3., 1. / 6.),
                                    Eigen::Vector2d(1. / 6., 2. / 3.)})
                r.push_back({p, 1. / 6.});
            }
          else if (n == 6)
            {
              // Dunavant degree 4
              const double a = 0.445948490915965, wa = 0.223381589678011 / 2;
              const double b = 0.091576213509771, wb = 0.109951743655322 / 2;
              for (const auto &[c, w] : {std::make_pair(a, wa), std::make_pair(b, wb)})
                {
                  r.push_back({Eigen::Vector2d(c, c), w});
                  r.push_back({Eigen::Vector2d(1 - 2 * c, c), w});
                  r.push_back({Eigen::Vector2d(c, 1 - 2 * c), w});
                }
            }
          else
            throw InputError("shell: 'quadrature points' must be 1, 3 or 6");
          return r;
        }

        template <typename Number>
        Vec3<Number>
        cross(const Eigen::Vector3d &a, const Vec3<Number> &b)
        {
          return {
            {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
        }
        template <typename Number>
        Vec3<Number>
        cross(const Vec3<Number> &a, const Eigen::Vector3d &b)
        {
          return {
            {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
        }

        /**
         * Change of the unit normal, a3 - A3, from the tangent increments d1, d2 (a_i = A_i + d_i),
         * without forming a3 and A3 separately: with N = A1 x A2, n = N + dn,
         * a3 - A3 = dn/|n| - N (|n| - |N|) / (|n| |N|), |n| - |N| = (2 N.dn + dn.dn) / (|n| + |N|).
         * Small strains on large coordinates keep their digits.
         */
        template <typename Number>
        Vec3<Number>
        normal_change(const Eigen::Vector3d &A1,
                      const Eigen::Vector3d &A2,
                      const Vec3<Number>    &d1,
                      const Vec3<Number>    &d2)
        {
          using std::sqrt;
          const Eigen::Vector3d N  = A1.cross(A2);
          const double          s0 = N.norm();
          const Vec3<Number>    c1 = cross(A1, d2), c2 = cross(d1, A2), c3 = cross(d1, d2);
          Vec3<Number>          dn;
          for (int c = 0; c < 3; ++c)
            dn[c] = c1[c] + c2[c] + c3[c];
          const Number ds2 = 2. * dot(dn, N) + dot(dn, dn);
          const Number sn  = sqrt(s0 * s0 + ds2);
          const Number k   = ds2 / ((sn + s0) * sn * s0);
          const Number inv = 1. / sn;
          Vec3<Number> r;
          for (int c = 0; c < 3; ++c)
            r[c] = dn[c] * inv - N[c] * k;
          return r;
        }

        /// Linearised change of the unit normal: (I - A3 A3) (A1 x d2 + d1 x A2) / |A1 x A2|.
        template <typename Number>
        Vec3<Number>
        linear_normal_change(const Eigen::Vector3d &A1,
                             const Eigen::Vector3d &A2,
                             const Vec3<Number>    &d1,
                             const Vec3<Number>    &d2)
        {
          const Eigen::Vector3d N  = A1.cross(A2);
          const double          s0 = N.norm();
          const Eigen::Vector3d A3 = N / s0;
          const Vec3<Number>    c1 = cross(A1, d2), c2 = cross(d1, A2);
          Vec3<Number>          dn;
          for (int c = 0; c < 3; ++c)
            dn[c] = c1[c] + c2[c];
          const Number an = dot(dn, A3);
          Vec3<Number> r;
          for (int c = 0; c < 3; ++c)
            r[c] = (dn[c] - A3[c] * an) * (1. / s0);
          return r;
        }

        /**
         * Membrane and bending strains in the Cartesian material frame of a quadrature point from
         * the displacement derivatives d[0..4] = u_1, u_2, u_11, u_22, u_12 (thesis eqs. 2.16,
         * 2.17), in increment form: E_ab = (A_a.d_b + d_a.A_b + d_a.d_b)/2 and
         * K_ab = B_ab - b_ab = -(d_ab.a3 + A_ab.(a3 - A3)). Linear kinematics drop the terms
         * quadratic in d (a3 -> A3 in the first product, linearised a3 - A3 in the second).
         */
        template <typename Number, typename QP>
        std::array<Number, 6>
        cartesian_strains(const Vec3<Number> d[5], const QP &q, const bool linear)
        {
          const auto  &A   = q.A;
          const double nl  = linear ? 0. : 1.;
          const Number e11 = dot(d[0], A[0]) + (0.5 * nl) * dot(d[0], d[0]);
          const Number e22 = dot(d[1], A[1]) + (0.5 * nl) * dot(d[1], d[1]);
          const Number e12 =
            0.5 * (dot(d[0], A[1]) + dot(d[1], A[0])) + (0.5 * nl) * dot(d[0], d[1]);
          const Vec3<Number> da3 = linear ? linear_normal_change(A[0], A[1], d[0], d[1])
                                          : normal_change(A[0], A[1], d[0], d[1]);
          Vec3<Number>       a3;
          for (int c = 0; c < 3; ++c)
            a3[c] = q.A3[c] + nl * da3[c];
          const Number k11 = -(dot(d[2], a3) + dot(da3, A[2]));
          const Number k22 = -(dot(d[3], a3) + dot(da3, A[3]));
          const Number k12 = -(dot(d[4], a3) + dot(da3, A[4]));
          const auto  &T   = q.T;
          auto rotate = [&](const Number &x11, const Number &x22, const Number &x12, Number *out) {
            out[0] =
              (T[0][0] * T[0][0]) * x11 + (2 * T[0][0] * T[0][1]) * x12 + (T[0][1] * T[0][1]) * x22;
            out[1] =
              (T[1][0] * T[1][0]) * x11 + (2 * T[1][0] * T[1][1]) * x12 + (T[1][1] * T[1][1]) * x22;
            out[2] = (T[0][0] * T[1][0]) * x11 + (T[0][0] * T[1][1] + T[0][1] * T[1][0]) * x12 +
                     (T[0][1] * T[1][1]) * x22;
          };
          std::array<Number, 6> s;
          rotate(e11, e22, e12, &s[0]);
          rotate(k11, k22, k12, &s[3]);
          return s;
        }

        /**
         * The six Cartesian strains of cartesian_strains() with their first and second derivatives
         * with respect to the 15 surface derivatives x = (u_1, u_2, u_11, u_22, u_12) of the
         * displacement, written out by hand. The membrane strains are quadratic in u_1, u_2 and the
         * curvature changes K_ab = -(a_ab.a3 - A_ab.A3) are linear in a_ab = A_ab + u_ab, so only
         * the unit normal a3(a_1, a_2) = n/|n|, n = a_1 x a_2, has second derivatives that
         * matter; they are written out too (they were hyper-dual numbers in 6 variables, a
         * third of the element time):
         *   da3/dn = P = (I - a3 a3)/|n|, dn = -[a_2]x da_1 + [a_1]x da_2,
         *   d2(v.a3)/dn2 = (3 (v.a3) a3 a3 - (v.a3) I - v a3 - a3 v)/|n|^2,
         *   d2(p.n)/da_1k da_2l = eps_mkl p_m with p = P v.
         * The value of a3 - A3 keeps the cancellation-free form of normal_change().
         * tests/shell_strain_jet.cc checks both derivatives against central differences.
         */
        class StrainJet
        {
        public:
          template <typename QP>
          StrainJet(const Eigen::Vector3d d[5], const QP &q, const bool linear)
            : nl(linear ? 0. : 1.)
          {
            const auto &A = q.A;
            const auto &T = q.T;
            R << T[0][0] * T[0][0], T[0][1] * T[0][1], 2 * T[0][0] * T[0][1], //
              T[1][0] * T[1][0], T[1][1] * T[1][1], 2 * T[1][0] * T[1][1],    //
              T[0][0] * T[1][0], T[0][1] * T[1][1], T[0][0] * T[1][1] + T[0][1] * T[1][0];
            // curvilinear strains (11, 22, 12) and their gradients
            Eigen::Vector3d              e, k;
            Eigen::Matrix<double, 3, 15> ge = Eigen::Matrix<double, 3, 15>::Zero(), gk = ge;
            e[0] = d[0].dot(A[0]) + (0.5 * nl) * d[0].dot(d[0]);
            e[1] = d[1].dot(A[1]) + (0.5 * nl) * d[1].dot(d[1]);
            e[2] = 0.5 * (d[0].dot(A[1]) + d[1].dot(A[0])) + (0.5 * nl) * d[0].dot(d[1]);
            ge.block<1, 3>(0, 0) = (A[0] + nl * d[0]).transpose();
            ge.block<1, 3>(1, 3) = (A[1] + nl * d[1]).transpose();
            ge.block<1, 3>(2, 0) = 0.5 * (A[1] + nl * d[1]).transpose();
            ge.block<1, 3>(2, 3) = 0.5 * (A[0] + nl * d[0]).transpose();
            // change of the unit normal as a function of u_1, u_2
            Vec3<double> d1, d2;
            for (int c = 0; c < 3; ++c)
              {
                d1[c] = d[0][c];
                d2[c] = d[1][c];
              }
            const Vec3<double> da3 =
              linear ? linear_normal_change(A[0], A[1], d1, d2) : normal_change(A[0], A[1], d1, d2);
            Eigen::Vector3d da3_v(da3[0], da3[1], da3[2]);
            // a_1, a_2 where the normal is differentiated (the reference ones when linear)
            const Eigen::Vector3d a1 = A[0] + nl * d[0], a2 = A[1] + nl * d[1];
            const Eigen::Vector3d n = a1.cross(a2);
            n_norm                  = n.norm();
            unit                    = n / n_norm;
            const Eigen::Matrix3d P =
              (Eigen::Matrix3d::Identity() - unit * unit.transpose()) / n_norm;
            J.leftCols<3>()          = -P * skew(a2);
            J.rightCols<3>()         = P * skew(a1);
            const Eigen::Vector3d a3 = q.A3 + nl * da3_v;
            for (int b = 0; b < 3; ++b)
              {
                // K_b = -(u_b.a3 + A_b.(a3 - A3)), b = 11, 22, 12
                k[b]                           = -(d[2 + b].dot(a3) + A[2 + b].dot(da3_v));
                c_ab[b]                        = nl * d[2 + b] + A[2 + b];
                gk.block<1, 3>(b, 3 * (2 + b)) = -a3.transpose();
                gk.block<1, 6>(b, 0)           = -(c_ab[b].transpose() * J);
              }
            Jn.leftCols<3>()         = -skew(a2);
            Jn.rightCols<3>()        = skew(a1);
            const Eigen::Vector3d se = R * e, sk = R * k;
            for (int i = 0; i < 3; ++i)
              {
                value[i]     = se[i];
                value[3 + i] = sk[i];
              }
            S.topRows<3>()    = R * ge;
            S.bottomRows<3>() = R * gk;
          }

          /// sum_i w_i d2 s_i / dx2
          Eigen::Matrix<double, 15, 15>
          weighted_hessian(const Eigen::Matrix<double, 6, 1> &w) const
          {
            const Eigen::Vector3d wm        = R.transpose() * w.head<3>(),
                                  wk        = R.transpose() * w.tail<3>();
            Eigen::Matrix<double, 15, 15> G = Eigen::Matrix<double, 15, 15>::Zero();
            const Eigen::Matrix3d         I = Eigen::Matrix3d::Identity();
            G.block<3, 3>(0, 0) += (nl * wm[0]) * I;
            G.block<3, 3>(3, 3) += (nl * wm[1]) * I;
            G.block<3, 3>(0, 3) += (0.5 * nl * wm[2]) * I;
            G.block<3, 3>(3, 0) += (0.5 * nl * wm[2]) * I;
            Eigen::Vector3d v = Eigen::Vector3d::Zero();
            for (int b = 0; b < 3; ++b)
              {
                const Eigen::Matrix<double, 3, 6> X = (-nl * wk[b]) * J;
                G.block<3, 6>(3 * (2 + b), 0) += X;
                G.block<6, 3>(0, 3 * (2 + b)) += X.transpose();
                v += wk[b] * c_ab[b];
              }
            if (nl != 0.)
              {
                // -d2(v.a3)/d(u_1, u_2)2 with v = sum_b wk_b c_ab
                const double          va = v.dot(unit);
                const Eigen::Matrix3d Hnn =
                  (3. * va * unit * unit.transpose() - va * Eigen::Matrix3d::Identity() -
                   v * unit.transpose() - unit * v.transpose()) /
                  (n_norm * n_norm);
                Eigen::Matrix<double, 6, 6> G11 = Jn.transpose() * Hnn * Jn;
                const Eigen::Vector3d       p   = (v - va * unit) / n_norm;
                // d2(p.n)/da_1 da_2 = [eps_mkl p_m]_kl = -[p]x
                const Eigen::Matrix3d Q = -skew(p);
                G11.block<3, 3>(0, 3) += Q;
                G11.block<3, 3>(3, 0) += Q.transpose();
                G.block<6, 6>(0, 0) -= G11;
              }
            return G;
          }

          std::array<double, 6>        value;
          Eigen::Matrix<double, 6, 15> S; ///< ds_i / dx

        private:
          /// [v]x w = v x w
          static Eigen::Matrix3d
          skew(const Eigen::Vector3d &v)
          {
            Eigen::Matrix3d m;
            m << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
            return m;
          }

          double                         nl;
          Eigen::Matrix3d                R;    ///< curvilinear (11, 22, 12) -> Cartesian
          Eigen::Matrix<double, 3, 6>    J;    ///< d a3 / d(u_1, u_2)
          Eigen::Matrix<double, 3, 6>    Jn;   ///< d n / d(u_1, u_2)
          Eigen::Vector3d                unit; ///< n / |n|
          double                         n_norm;
          std::array<Eigen::Vector3d, 3> c_ab; ///< nl u_ab + A_ab
        };

        /// u_1, u_2, u_11, u_22, u_12 at a quadrature point
        template <typename QP>
        void
        displacement_derivatives(const QP               &q,
                                 const std::vector<int> &vertices,
                                 const Eigen::VectorXd  &u,
                                 Vec3<double>            d[5])
        {
          for (int j = 0; j < 5; ++j)
            d[j] = {{0, 0, 0}};
          for (unsigned int i = 0; i < vertices.size(); ++i)
            for (int j = 0; j < 5; ++j)
              for (int c = 0; c < 3; ++c)
                d[j][c] += q.shape[i][j + 1] * u[3 * vertices[i] + c];
        }

        inline Eigen::Vector3d
        unit_normal(const Eigen::Vector3d &a1, const Eigen::Vector3d &a2)
        {
          return a1.cross(a2).normalized();
        }
      } // namespace
    }   // namespace kinematics
  }     // namespace shell
} // namespace valvefsi

#endif
