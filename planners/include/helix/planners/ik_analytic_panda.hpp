// Closed-form IK for panda-like arms (arm_family.hpp) with q7 as the free parameter, after
// Yanhao He and Steven Liu, "Analytical Inverse Kinematics for Franka Emika Panda - a
// Geometrical Solver for 7-DOF Manipulators with Unconventional Design", ICCMA 2021: fixing q7
// leaves a six-joint problem with up to eight solutions. This is our own construction from the
// screw axes (any link lengths, home pose and tool), not the paper's formulas:
//
//   1. P6 = T_sd M^-1 e^(-S7 q7) = e^(S1 q1) ... e^(S6 q6) is known, so is the wrist point
//      W = P6 W0 (on axes 5 and 6) and the final direction n of axis 6.
//   2. Joints 1-3 turn about the shoulder point S, joints 5-6 leave W in place, so |W - S|
//      depends on q4 alone: a distance subproblem on axis 4, two roots (branch bit 2).
//   3. R123 = R1 R2 R3 must carry a = W4 - S onto b = W - S and the axis-5 direction m (after
//      q4) onto a v with v.n = cos(angle of axes 5 and 6): v on two cones, two roots (bit 1).
//      R123 = F(b, v) F(a, m)^T for the frames F built from those pairs.
//   4. R123 is a Z-Y-Z product in the shoulder's frame: two roots (bit 0, the sign of q2 +
//      the axis-3 angle). q1 from atan2 of the axis-3 direction; q3 from the sum (or, past
//      90 degrees, the difference) of q1 and q3, read from entries that stay well conditioned
//      as q2 -> 0 where axes 1 and 3 align. There q1 alone is undetermined (a continuum with
//      q1 + q3 fixed): then q1 is the hint's and q3 follows, an exact solution, not a snap.
//   5. R5 R6 = R4^T R123^T R_P6: q5 and q6 by subproblem 1 each (axes 5 and 6 never parallel).
//
// Where two roots meet (elbow stretched or folded: step 2; axis 6 in the arm plane: step 3)
// the roots are double and the discriminants are taken as products, so no digits are lost
// that the target does not already lack. Every returned branch is verified by FK to 1e-10.
//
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
class IkAnalyticPanda {
  static_assert(N == 7, "the panda-like closed form is for seven joints");

 public:
  static constexpr int kFreeJoint = 6;

  // geometry from detect_arm_family(model).panda, for a model it reported panda-like.
  IkAnalyticPanda(const ArmModel<N>& model, const PandaLikeGeometry& geometry) : model_(&model) {
    using arm_family_detail::axis_direction;
    using arm_family_detail::axis_point;
    for (int i = 0; i < N; ++i) w_[i] = axis_direction(model, i);
    S_ = geometry.shoulder;
    W0_ = geometry.wrist;
    phi_ = geometry.axis3_angle_rad;
    c4_ = axis_point(model, 3);
    u4_ = W0_ - c4_;
    const Vec3 v4 = S_ - c4_;
    const Vec3 u_perp = u4_ - w_[3] * w_[3].dot(u4_);
    const Vec3 v_perp = v4 - w_[3] * w_[3].dot(v4);
    Lu_ = u_perp.norm();
    Lv_ = v_perp.norm();
    h4_ = w_[3].dot(W0_ - S_);
    theta0_ = subproblem::angle_about(w_[3], u4_, v4);
    cos_theta0_ = std::cos(theta0_);
    sin_theta0_ = std::sin(theta0_);
    F_.col(0) = w_[1].cross(w_[0]);
    F_.col(1) = w_[1];
    F_.col(2) = w_[0];
    G_ = subproblem::rotation_about(w_[1], phi_) * F_;
    M_inv_ = inverse_transform(model.M_home);
    b7_w_ = model.B_body.col(6).template head<3>();
    b7_r_ = b7_w_.cross(Vec3(model.B_body.col(6).template tail<3>()));
    c56_ = w_[4].dot(w_[5]);
    s56_ = w_[4].cross(w_[5]).norm();
    t6_ = (w_[4] - w_[5] * c56_).normalized();
  }

  // Every branch at q7 (any value; limits are checked after), each with its status. hint picks
  // a joint's value among whole turns and q1 where it is free (q2 + axis-3 angle = 0 or pi).
  void solve(const Mat4& T_sd, double q7, const JointVector<N>& hint, AnalyticBranchSet<N>& out) const {
    out = AnalyticBranchSet<N>{};
    if (!std::isfinite(q7) || !hint.allFinite() || !is_rigid_transform(T_sd, 1e-6)) {
      out.valid_input = false;
      return;
    }
    RawBranches<N> raw;
    raw_branches(T_sd, q7, hint, raw, 0xffu, false);
    for (int k = 0; k < 8; ++k) {
      const auto i = static_cast<size_t>(k);
      finish_branch(*model_, T_sd, hint, raw.real[i], raw.singular[i], raw.q[i], out.branch[i]);
    }
  }

  // The solution nearest q_seed (Euclidean in joint space) over q7's range, inside all limits.
  AnalyticSolution<N> nearest(const Mat4& T_sd, const JointVector<N>& q_seed,
                              const AnalyticSearchOptions& options = {}) const {
    return nearest_solution(*this, *model_, T_sd, q_seed, kFreeJoint, options);
  }

  int branch_of(const JointVector<N>& q) const { return helix::branch_of(*this, *model_, q, kFreeJoint); }

  // The raw roots of the branches in `mask` (bit k: branch k) at q7, joint values in (-pi, pi]
  // and q7 as given. prune: skip a branch as soon as q4 or q2 has no value inside its limits
  // (for searches; the branch is then reported without a root).
  void raw_branches(const Mat4& T_sd, double q7, const JointVector<N>& hint, RawBranches<N>& raw, unsigned mask,
                    bool prune) const {
    raw.real.fill(false);
    raw.singular.fill(false);
    // P6 = T_sd e^(-B7 q7) M^-1 (e^(S7 q7) M = M e^(B7 q7)).
    const double c7 = std::cos(q7);
    const double s7 = std::sin(q7);
    const Mat3 R_E = subproblem::rotation_about(b7_w_, c7, -s7);
    const Vec3 p_E = b7_r_ - R_E * b7_r_;
    const Mat3 R_T = T_sd.topLeftCorner<3, 3>();
    const Vec3 p_T = T_sd.topRightCorner<3, 1>();
    const Mat3 R_TE = R_T * R_E;
    const Mat3 R_P = R_TE * M_inv_.topLeftCorner<3, 3>();
    const Vec3 p_P = R_TE * M_inv_.topRightCorner<3, 1>() + R_T * p_E + p_T;
    const Vec3 W = R_P * W0_ + p_P;
    const Vec3 n = R_P * w_[5];
    const Vec3 b = W - S_;
    const double b_norm = b.norm();
    if (!(b_norm > 1e-12)) return;  // wrist on the shoulder: no arm of this family gets there

    // Step 2: |e^(S4 q4) W0 - S| = |b|. cos(theta0 - q4) = c, with 1 - c and 1 + c as products.
    const double e = std::sqrt(std::max(b_norm * b_norm - h4_ * h4_, 0.0));
    const double dL = std::abs(Lu_ - Lv_);
    const double sL = Lu_ + Lv_;
    const double twoLL = 2.0 * Lu_ * Lv_;
    const double one_minus_c = (e - dL) * (e + dL) / twoLL;
    const double one_plus_c = (sL - e) * (sL + e) / twoLL;
    constexpr double kSlack = 1e-12;
    if (one_minus_c < -kSlack || one_plus_c < -kSlack) return;  // out of reach for every q7
    const double omc = std::max(one_minus_c, 0.0);
    const double opc = std::max(one_plus_c, 0.0);
    const double alpha = 2.0 * std::atan2(std::sqrt(omc), std::sqrt(opc));
    // cos and sin of alpha from the same products (1 - c, 1 + c), for R4 without trigonometry.
    const double cos_alpha = 0.5 * (opc - omc);
    const double sin_alpha = std::sqrt(omc * opc);
    const Vec3 b_hat = b / b_norm;
    const double g = b_hat.dot(n);
    const double den = 1.0 - g * g;

    for (int k4 = 0; k4 < 2; ++k4) {
      const unsigned mask4 = (mask >> (4 * k4)) & 0xfu;
      if (mask4 == 0) continue;
      const double q4 = subproblem::wrap_angle(k4 == 0 ? theta0_ - alpha : theta0_ + alpha);
      if (prune && !has_value_within(3, q4)) continue;
      const double sign = k4 == 0 ? -1.0 : 1.0;  // q4 = theta0 + sign alpha
      const Mat3 R4 = subproblem::rotation_about(w_[3], cos_theta0_ * cos_alpha - sign * sin_theta0_ * sin_alpha,
                                                 sin_theta0_ * cos_alpha + sign * cos_theta0_ * sin_alpha);
      const Vec3 a = c4_ + R4 * u4_ - S_;
      const Vec3 m = R4 * w_[4];
      const Vec3 a_hat = a.normalized();
      // Step 3: v = alpha b + beta n + gamma (b x n)/|b x n|, |v| = 1, v.b = m.a, v.n = c56.
      Mat3 Fa;
      if (!(den > 1e-14) || !subproblem::frame_from(a_hat, m, Fa)) {
        for (int j = 0; j < 4; ++j) raw.singular[static_cast<size_t>(4 * k4 + j)] = ((mask4 >> j) & 1u) != 0;
        continue;
      }
      const double k = m.dot(a_hat);
      const double al = (k - g * c56_) / den;
      const double be = (c56_ - g * k) / den;
      // gamma^2 = 1 - |al b + be n|^2 = ((1 - k^2)(1 - c56^2) - (g - k c56)^2) / |b x n|^2, taken
      // as (P - Q)(P + Q) with P = |a x m| |w5 x w6| and Q = |g - k c56|, every factor computed
      // directly: it keeps its digits at the double root (axis 6 in the arm plane).
      const double sin_bn = std::sqrt(den);
      const double P = a_hat.cross(m).norm() * s56_;
      const double Q = std::abs(g - k * c56_);
      const double gamma2 = (P - Q) * (P + Q) / den;
      if (gamma2 < -kSlack) continue;
      const double gamma = std::sqrt(std::max(gamma2, 0.0));
      const Vec3 e_hat = b_hat.cross(n) / sin_bn;
      for (int kg = 0; kg < 2; ++kg) {
        const unsigned mask2 = (mask4 >> (2 * kg)) & 0x3u;
        if (mask2 == 0) continue;
        const Vec3 v = al * b_hat + be * n + (kg == 0 ? gamma : -gamma) * e_hat;
        Mat3 Fb;
        const int base = 4 * k4 + 2 * kg;
        if (!subproblem::frame_from(b_hat, v, Fb)) {
          raw.singular[static_cast<size_t>(base)] = (mask2 & 1u) != 0;
          raw.singular[static_cast<size_t>(base + 1)] = (mask2 & 2u) != 0;
          continue;
        }
        const Mat3 R123 = Fb * Fa.transpose();
        // Step 5 first (it does not depend on the shoulder branch).
        const Mat3 X = R4.transpose() * R123.transpose() * R_P;
        const subproblem::AngleAbout a5 = subproblem::angle_about_with_cs(w_[4], w_[5], X * w_[5]);
        const double q5 = a5.angle;
        const Mat3 R5 = subproblem::rotation_about(w_[4], a5.c, a5.s);
        const double q6 = subproblem::angle_about(w_[5], t6_, R5.transpose() * (X * t6_));
        if (prune && (!has_value_within(4, q5) || !has_value_within(5, q6))) continue;
        // Step 4: Z = Rz(q1) Ry(q2 + phi) Rz(q3) in the shoulder frame.
        const Mat3 Z = F_.transpose() * R123 * G_;
        const double sin_b = std::sqrt(Z(0, 2) * Z(0, 2) + Z(1, 2) * Z(1, 2));
        const double beta = std::atan2(sin_b, Z(2, 2));
        double q1 = 0.0;
        if (sin_b > 1e-12) {
          q1 = std::atan2(Z(1, 2), Z(0, 2));
        } else {
          q1 = hint(0);
        }
        double q3 = 0.0;
        if (Z(2, 2) >= 0.0) {
          q3 = std::atan2(Z(1, 0) - Z(0, 1), Z(0, 0) + Z(1, 1)) - q1;  // q1 + q3
        } else {
          q3 = q1 - std::atan2(-(Z(1, 0) + Z(0, 1)), Z(1, 1) - Z(0, 0));  // q1 - q3
        }
        for (int ks = 0; ks < 2; ++ks) {
          if (((mask2 >> ks) & 1u) == 0) continue;
          JointVector<N> q;
          if (ks == 0) {
            q << q1, beta - phi_, q3, q4, q5, q6, q7;
          } else {
            q << q1 + subproblem::kPi, -beta - phi_, q3 + subproblem::kPi, q4, q5, q6, q7;
          }
          for (int i = 0; i < 6; ++i) q(i) = subproblem::wrap_angle(q(i));
          if (prune && (!has_value_within(0, q(0)) || !has_value_within(1, q(1)) || !has_value_within(2, q(2)))) {
            continue;
          }
          raw.q[static_cast<size_t>(base + ks)] = q;
          raw.real[static_cast<size_t>(base + ks)] = true;
        }
      }
    }
  }

 private:
  // Some whole-turn shift of angle x lies inside joint i's limits.
  bool has_value_within(int i, double x) const {
    constexpr double kTurn = 2.0 * subproblem::kPi;
    const double lo = model_->q_min_rad(i);
    const double hi = model_->q_max_rad(i);
    const double shifted = x + kTurn * std::ceil((lo - x) / kTurn);  // smallest shift >= lo
    return shifted <= hi;
  }

  const ArmModel<N>* model_;
  Vec3 w_[N];
  Vec3 S_, W0_, c4_, u4_;
  double phi_ = 0.0;
  double Lu_ = 0.0, Lv_ = 0.0, h4_ = 0.0, theta0_ = 0.0, cos_theta0_ = 1.0, sin_theta0_ = 0.0;
  Mat3 F_, G_;
  Mat4 M_inv_;
  Vec3 b7_w_, b7_r_, t6_;
  double c56_ = 0.0, s56_ = 1.0;
};

}  // namespace helix
