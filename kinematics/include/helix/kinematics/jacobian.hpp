// Space and body Jacobians (seed 1.2 d/e), rows [omega; v].
//
// jacobian_space_poe / jacobian_body_poe are the seed's recursions written out:
//   J_s1 = S1,  J_si = Ad(e^[S1]q1 ... e^[S(i-1)]q(i-1)) S_i
//   J_bn = Bn,  J_bi = Ad(e^-[Bn]qn ... e^-[B(i+1)]q(i+1)) B_i
// The body one runs over the body screws (rather than Ad(T^-1) J_s) so the identity
// J_s = Ad(T_sb) J_b is a real check of both. They are the reference for the fast forms below,
// which read each column off the factored chain (factored_chain.hpp): joint i's current axis z
// through point p gives [z; p x z] (revolute) or [0; z] (prismatic). Real-time safe.
#pragma once

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix {

// Space Jacobian and the pose in one pass: IK and the controllers need both.
template <int N>
void fk_jacobian_space(const ArmModel<N>& model, const JointVector<N>& q, Mat4& T_sb, Jacobian<N>& J_s) {
  SimdFrame T;
  run_factored_chain(model.chain, q.data(), T, [&](int i, const SimdFrame& joint_frame) {
    const Column4& z = joint_frame.col[2];
    if (model.chain.prismatic[static_cast<size_t>(i)]) {
      J_s.col(i) << 0.0, 0.0, 0.0, z[0], z[1], z[2];
    } else {
      const Column4 v = cross3(joint_frame.col[3], z);
      J_s.col(i) << z[0], z[1], z[2], v[0], v[1], v[2];
    }
  });
  T_sb = to_mat4(T);
}

template <int N>
Jacobian<N> jacobian_space(const ArmModel<N>& model, const JointVector<N>& q) {
  Mat4 T_sb;
  Jacobian<N> J_s;
  fk_jacobian_space(model, q, T_sb, J_s);
  return J_s;
}

// The velocity of the point p (space frame) per joint rate: p_dot = v_s + omega_s x p
// = v_s - [p] omega_s, from the space Jacobian's rows. The tool point's linear rows for IK and
// the tool-tip controllers, and the body Jacobian's before rotating.
template <int N>
Eigen::Matrix<double, 3, N> point_velocity_jacobian(const Jacobian<N>& J_s, const Vec3& p) {
  Eigen::Matrix<double, 3, N> v = J_s.template bottomRows<3>();
  v.noalias() -= skew(p) * J_s.template topRows<3>();
  return v;
}

// Body Jacobian and the pose: J_b = Ad(T_sb^-1) J_s, i.e. omega_b = R^T omega_s and
// v_b = R^T (v_s + omega_s x p) for T_sb = (R, p), applied to all columns at once.
template <int N>
void fk_jacobian_body(const ArmModel<N>& model, const JointVector<N>& q, Mat4& T_sb, Jacobian<N>& J_b) {
  Jacobian<N> J_s;
  fk_jacobian_space(model, q, T_sb, J_s);
  const Mat3 Rt = T_sb.topLeftCorner<3, 3>().transpose();
  const Eigen::Matrix<double, 3, N> v = point_velocity_jacobian(J_s, Vec3(T_sb.topRightCorner<3, 1>()));
  J_b.template topRows<3>().noalias() = Rt * J_s.template topRows<3>();
  J_b.template bottomRows<3>().noalias() = Rt * v;
}

template <int N>
Jacobian<N> jacobian_body(const ArmModel<N>& model, const JointVector<N>& q) {
  Mat4 T_sb;
  Jacobian<N> J_b;
  fk_jacobian_body(model, q, T_sb, J_b);
  return J_b;
}

template <int N>
Jacobian<N> jacobian_space_poe(const ArmModel<N>& model, const JointVector<N>& q) {
  PoeProduct product;
  Jacobian<N> J_s;
  for (int i = 0; i < N; ++i) {
    J_s.col(i) = adjoint_apply(product.R, product.p, model.S_space.col(i));
    if (i + 1 < N) product.multiply_joint(model.S_space.col(i), q(i));  // the last one is not needed
  }
  return J_s;
}

template <int N>
Jacobian<N> jacobian_body_poe(const ArmModel<N>& model, const JointVector<N>& q) {
  PoeProduct product;  // e^-[Bn]qn ... e^-[B(i+1)]q(i+1)
  Jacobian<N> J_b;
  for (int i = N - 1; i >= 0; --i) {
    J_b.col(i) = adjoint_apply(product.R, product.p, model.B_body.col(i));
    if (i > 0) product.multiply_joint(model.B_body.col(i), -q(i));
  }
  return J_b;
}

}  // namespace helix
