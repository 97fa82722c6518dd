// Space and body Jacobians (seed 1.2 d/e), rows [omega; v]:
//   J_s1 = S1,  J_si = Ad(e^[S1]q1 ... e^[S(i-1)]q(i-1)) S_i
//   J_bn = Bn,  J_bi = Ad(e^-[Bn]qn ... e^-[B(i+1)]q(i+1)) B_i
// The body form runs its own recursion over the body screws (rather than Ad(T^-1) J_s) so the
// identity J_s = Ad(T_sb) J_b is a real check of both. Real-time safe.
#pragma once

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix {

// Space Jacobian and the space-form pose in one pass: IK and the controllers need both, and
// the products of exponentials are shared.
template <int N>
void fk_jacobian_space(const ArmModel<N>& model, const JointVector<N>& q, Mat4& T_sb,
                       Jacobian<N>& J_s) {
  PoeProduct product;
  for (int i = 0; i < N; ++i) {
    J_s.col(i) = adjoint_apply(product.R, product.p, model.S_space.col(i));
    product.multiply_joint(model.S_space.col(i), q(i));
  }
  T_sb = compose(make_transform(product.R, product.p), model.M_home);
}

template <int N>
Jacobian<N> jacobian_space(const ArmModel<N>& model, const JointVector<N>& q) {
  PoeProduct product;
  Jacobian<N> J_s;
  for (int i = 0; i < N; ++i) {
    J_s.col(i) = adjoint_apply(product.R, product.p, model.S_space.col(i));
    if (i + 1 < N) product.multiply_joint(model.S_space.col(i), q(i));  // the last one is not needed
  }
  return J_s;
}

template <int N>
Jacobian<N> jacobian_body(const ArmModel<N>& model, const JointVector<N>& q) {
  PoeProduct product;  // e^-[Bn]qn ... e^-[B(i+1)]q(i+1)
  Jacobian<N> J_b;
  for (int i = N - 1; i >= 0; --i) {
    J_b.col(i) = adjoint_apply(product.R, product.p, model.B_body.col(i));
    if (i > 0) product.multiply_joint(model.B_body.col(i), -q(i));
  }
  return J_b;
}

}  // namespace helix
