// Forward kinematics by the Product of Exponentials (seed 1.1):
//   space form  T(q) = e^[S1]q1 ... e^[Sn]qn M     fk_space_poe
//   body form   T(q) = M e^[B1]q1 ... e^[Bn]qn     fk_body_poe
// and fk(), the same pose from the model's pre-factored chain (factored_chain.hpp) with one
// batched sin/cos: what the loop, IK and the tools call. The _poe forms are the seed's formulas
// written out, the reference fk() is tested against. Real-time safe: no allocation, no I/O.
#pragma once

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/factored_chain.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix {

// e^[S] theta for a joint screw S with |omega| = 1 (revolute) or omega = 0 (prismatic).
// Cheaper than exp6 because the angle is theta itself: one sin/cos pair, no norm, no series.
inline void exp_joint(const Twist& S, double theta, Mat3& R, Vec3& p) {
  const Vec3 w = S.head<3>();
  const Vec3 v = S.tail<3>();
  if (w.squaredNorm() < 0.5) {  // prismatic
    R.setIdentity();
    p = v * theta;
    return;
  }
  const double s = std::sin(theta);
  const double c = std::cos(theta);
  // R = I + s W + (1 - c) W^2 and p = (theta I + (1 - c) W + (theta - s) W^2) v, written with
  // W^2 = w w^T - I (unit w) so no 3x3 products are needed.
  const double one_c = 1.0 - c;
  R.noalias() = one_c * (w * w.transpose());
  R.diagonal().array() += c;
  R(0, 1) -= s * w.z();
  R(1, 0) += s * w.z();
  R(0, 2) += s * w.y();
  R(2, 0) -= s * w.y();
  R(1, 2) -= s * w.x();
  R(2, 1) += s * w.x();
  const Vec3 wxv = w.cross(v);
  const double wv = w.dot(v);
  p = s * v + one_c * wxv + (theta - s) * wv * w;
}

// The running product e^[S1]q1 ... e^[Si]qi kept as (R, p): the loop every PoE algorithm here
// shares (FK in both forms, both Jacobians, joint frames). Start it at M for the body form.
struct PoeProduct {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();

  void multiply_joint(const Twist& S, double theta) {
    Mat3 Ri;
    Vec3 pi;
    exp_joint(S, theta, Ri, pi);
    p += R * pi;
    R = R * Ri;
  }
};

template <int N>
Mat4 fk_space_poe(const ArmModel<N>& model, const JointVector<N>& q) {
  PoeProduct product;
  for (int i = 0; i < N; ++i) product.multiply_joint(model.S_space.col(i), q(i));
  return compose(make_transform(product.R, product.p), model.M_home);
}

template <int N>
Mat4 fk_body_poe(const ArmModel<N>& model, const JointVector<N>& q) {
  PoeProduct product{model.M_home.template topLeftCorner<3, 3>(), model.M_home.template topRightCorner<3, 1>()};
  for (int i = 0; i < N; ++i) product.multiply_joint(model.B_body.col(i), q(i));
  return make_transform(product.R, product.p);
}

template <int N>
Mat4 fk(const ArmModel<N>& model, const JointVector<N>& q) {
  SimdFrame T;
  run_factored_chain(model.chain, q.data(), T, [](int, const SimdFrame&) {});
  return to_mat4(T);
}

}  // namespace helix
