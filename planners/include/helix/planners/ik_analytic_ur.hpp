// Closed-form IK for ur-like arms (arm_family.hpp: axes 2, 3, 4 parallel, axes 5 and 6
// intersecting at the wrist point W), every solution (up to eight), from the screw axes (any
// link lengths, home pose and tool). The classic UR decomposition, in screw form:
//
//   P = T_sd M^-1 = e^(S1 q1) ... e^(S6 q6); W = P W0 is known. u is the direction of axes 2-4.
//   q1  rotations about axes parallel to u keep a point's coordinate along u, so
//       (W - c1) . (R1 u) = u . (W0 - c1): a cos + b sin = c, two roots (branch bit 2).
//   q5  they keep directions' angles to u too: angle(R1 u, n6) = angle(u, R5 w6) with n6 the
//       final axis-6 direction; axis 5 is perpendicular to u and to axis 6, so q5 = theta_u
//       -+ that angle (bit 1), the angle taken by atan2 of |x cross n6| and x . n6 (exact at
//       the wrist singularity sin q5 = 0, where acos would lose half the digits).
//   q6  R6^T R5^T u = R_P^T R1 u (subproblem 1 about axis 6). At the wrist singularity axis 6
//       is parallel to u and only q6 + (q2 + q3 + q4) is determined: q6 is the hint's there
//       and the parallel joints take the rest, an exact solution.
//   q3  the planar elbow: |e^(S3 q3) p4 - c2| = |Q p4 - c2| with Q = e^(-S1 q1) P e^(-S6 q6)
//       e^(-S5 q5), a distance subproblem, two roots (bit 0), discriminant as a product.
//   q2  subproblem 1 about axis 2; q4 from the sum q2 + q3 + q4, the angle of R2 R3 R4.
//
// Every returned branch is verified by FK to 1e-10.
// Real-time safe after construction: fixed-size Eigen only, no allocation, no throw.
#pragma once

#include <cmath>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/lie_group.hpp"
#include "helix/planners/arm_family.hpp"
#include "helix/planners/ik_analytic_branches.hpp"
#include "helix/planners/ik_analytic_search.hpp"
#include "helix/planners/rotation_subproblems.hpp"

namespace helix {

template <int N>
class IkAnalyticUr {
  static_assert(N == 6, "the ur-like closed form is for six joints");

 public:
  // geometry from detect_arm_family(model).ur, for a model it reported ur-like.
  IkAnalyticUr(const ArmModel<N>& model, const UrLikeGeometry& geometry) : model_(&model) {
    using arm_family_detail::axis_direction;
    using arm_family_detail::axis_point;
    for (int i = 0; i < N; ++i) {
      w_[i] = axis_direction(model, i);
      c_[i] = axis_point(model, i);
    }
    W0_ = geometry.wrist;
    u_ = w_[1];
    s3_ = w_[2].dot(u_) > 0.0 ? 1.0 : -1.0;
    s4_ = w_[3].dot(u_) > 0.0 ? 1.0 : -1.0;
    w1u_ = w_[0].dot(u_);
    u_perp1_ = u_ - w_[0] * w1u_;
    u_side1_ = w_[0].cross(u_perp1_);
    d_off_ = u_.dot(W0_ - c_[0]);
    theta_u_ = subproblem::angle_about(w_[4], w_[5], u_);
    // Elbow: rotate p4 (on axis 4) about axis 3 to a given distance from c2 (on axis 2).
    u3_ = c_[3] - c_[2];
    const Vec3 v3 = c_[1] - c_[2];
    Lu_ = (u3_ - u_ * u_.dot(u3_)).norm();
    Lv_ = (v3 - u_ * u_.dot(v3)).norm();
    h3_ = u_.dot(c_[3] - c_[1]);
    theta0_ = subproblem::angle_about(w_[2], u3_, v3);
    M_inv_ = inverse_transform(model.M_home);
  }

  // Every branch, each with its status; hint picks values among whole turns and the free q6 (or
  // q1) at a singular set.
  void solve(const Mat4& T_sd, const JointVector<N>& hint, AnalyticBranchSet<N>& out) const {
    out = AnalyticBranchSet<N>{};
    if (!hint.allFinite() || !is_rigid_transform(T_sd, 1e-6)) {
      out.valid_input = false;
      return;
    }
    RawBranches<N> raw;
    raw_branches(T_sd, 0.0, hint, raw, 0xffu, false);
    for (int k = 0; k < 8; ++k) {
      const auto i = static_cast<size_t>(k);
      finish_branch(*model_, T_sd, hint, raw.real[i], raw.singular[i], raw.q[i], out.branch[i]);
    }
  }

  AnalyticSolution<N> nearest(const Mat4& T_sd, const JointVector<N>& q_seed,
                              const AnalyticSearchOptions& options = {}) const {
    return nearest_solution(*this, *model_, T_sd, q_seed, -1, options);
  }

  int branch_of(const JointVector<N>& q) const { return helix::branch_of(*this, *model_, q, -1); }

  // The search interface (ik_analytic_search.hpp); there is no free joint, so free_value is
  // unused, and prune is not needed (a full circle of every joint is usually inside the limits).
  void raw_branches(const Mat4& T_sd, double /*free_value*/, const JointVector<N>& hint, RawBranches<N>& raw,
                    unsigned mask, bool /*prune*/) const {
    raw.real.fill(false);
    raw.singular.fill(false);
    const Mat3 R_P = T_sd.topLeftCorner<3, 3>() * M_inv_.topLeftCorner<3, 3>();
    const Vec3 p_P = T_sd.topLeftCorner<3, 3>() * M_inv_.topRightCorner<3, 1>() + T_sd.topRightCorner<3, 1>();
    const Vec3 W = R_P * W0_ + p_P;
    const Vec3 n6 = R_P * w_[5];
    const Vec3 w = W - c_[0];

    // q1: A cos q1 + B sin q1 = C.
    const double A = w.dot(u_perp1_);
    const double B = w.dot(u_side1_);
    const double C = d_off_ - w1u_ * w_[0].dot(w);
    double q1_roots[2];
    if (std::hypot(A, B) < 1e-12) {
      if (std::abs(C) > 1e-12) return;   // wrist on axis 1 but off the offset circle
      q1_roots[0] = q1_roots[1] = hint(0);  // wrist on axis 1: q1 free
    } else {
      const subproblem::CosineRoots r = subproblem::solve_cosine(A, B, C);
      if (!r.real) return;
      q1_roots[0] = r.center - r.half_width;
      q1_roots[1] = r.center + r.half_width;
    }
    for (int k1 = 0; k1 < 2; ++k1) {
      const unsigned mask1 = (mask >> (4 * k1)) & 0xfu;
      if (mask1 == 0) continue;
      const double q1 = subproblem::wrap_angle(q1_roots[k1]);
      const Mat3 R1 = subproblem::rotation_about(w_[0], q1);
      const Vec3 x = R1 * u_;
      const double beta = std::atan2(x.cross(n6).norm(), x.dot(n6));
      const Vec3 g = R_P.transpose() * x;
      for (int k5 = 0; k5 < 2; ++k5) {
        const unsigned mask5 = (mask1 >> (2 * k5)) & 0x3u;
        if (mask5 == 0) continue;
        const double q5 = subproblem::wrap_angle(k5 == 0 ? theta_u_ - beta : theta_u_ + beta);
        const Mat3 R5 = subproblem::rotation_about(w_[4], q5);
        const Vec3 r5u = R5.transpose() * u_;
        const double sin_wrist = (r5u - w_[5] * w_[5].dot(r5u)).norm();
        const double q6 = sin_wrist > 1e-12 ? -subproblem::angle_about(w_[5], r5u, g) : hint(5);
        const Mat3 R6 = subproblem::rotation_about(w_[5], q6);
        const Mat3 R234 = R1.transpose() * R_P * R6.transpose() * R5.transpose();
        const double theta234 = subproblem::angle_about(u_, w_[4], R234 * w_[4]);
        // p = Q p4, Q = e^(-S1 q1) P e^(-S6 q6) e^(-S5 q5); axes 5 and 6 both pass through W0.
        const Vec3 y = R6.transpose() * (R5.transpose() * (c_[3] - W0_)) + W0_;
        const Vec3 p = R1.transpose() * (R_P * y + p_P - c_[0]) + c_[0];
        // q3: |e^(S3 q3) p4 - c2| = |p - c2|, cos(theta0 - q3) = c.
        const Vec3 d = p - c_[1];
        const double e = std::sqrt(std::max(d.squaredNorm() - h3_ * h3_, 0.0));
        const double dL = std::abs(Lu_ - Lv_);
        const double sL = Lu_ + Lv_;
        const double twoLL = 2.0 * Lu_ * Lv_;
        const double one_minus_c = (e - dL) * (e + dL) / twoLL;
        const double one_plus_c = (sL - e) * (sL + e) / twoLL;
        constexpr double kSlack = 1e-12;
        if (one_minus_c < -kSlack || one_plus_c < -kSlack) continue;
        const double alpha =
            2.0 * std::atan2(std::sqrt(std::max(one_minus_c, 0.0)), std::sqrt(std::max(one_plus_c, 0.0)));
        for (int k3 = 0; k3 < 2; ++k3) {
          if (((mask5 >> k3) & 1u) == 0) continue;
          const double q3 = subproblem::wrap_angle(k3 == 0 ? theta0_ - alpha : theta0_ + alpha);
          const Vec3 elbow = c_[2] + subproblem::rotation_about(w_[2], q3) * u3_;
          const double q2 = subproblem::angle_about(u_, elbow - c_[1], d);
          const double q4 = s4_ * (theta234 - q2 - s3_ * q3);
          JointVector<N> q;
          q << q1, q2, q3, subproblem::wrap_angle(q4), q5, subproblem::wrap_angle(q6);
          const int index = 4 * k1 + 2 * k5 + k3;
          raw.q[static_cast<size_t>(index)] = q;
          raw.real[static_cast<size_t>(index)] = true;
        }
      }
    }
  }

 private:
  const ArmModel<N>* model_;
  Vec3 w_[N], c_[N];
  Vec3 W0_, u_, u_perp1_, u_side1_, u3_;
  double s3_ = 1.0, s4_ = 1.0, w1u_ = 0.0, d_off_ = 0.0, theta_u_ = 0.0;
  double Lu_ = 0.0, Lv_ = 0.0, h3_ = 0.0, theta0_ = 0.0;
  Mat4 M_inv_;
};

}  // namespace helix
