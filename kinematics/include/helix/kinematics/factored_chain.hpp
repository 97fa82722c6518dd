// The product of exponentials rewritten as a chain of constant links and elementary joint
// motions, built once from the screw axes so that the hot path does less arithmetic.
//
// For each joint pick a frame G_i (at home, in the space frame) whose z axis is the joint axis
// and whose origin lies on it. Then e^[S_i]q = G_i Z(q) G_i^-1, with Z(q) the rotation about z
// by q (revolute) or the translation along z by q (prismatic), and the product telescopes:
//
//   e^[S1]q1 ... e^[Sn]qn M = G_1 Z(q1) (G_1^-1 G_2) Z(q2) ... Z(qn) (G_n^-1 M)
//                           = L_0 Z(q1) L_1 Z(q2) ... Z(qn) L_n
//
// Z(q) L_i only mixes two rows of L_i (revolute) or moves its origin (prismatic), so each
// joint costs one 3x4 product instead of a Rodrigues formula plus a 3x4 product. The running
// product before Z(qi) is joint i's frame at q: its z column is the current axis and its
// origin a point on it, which is what the space Jacobian column needs. Same numbers as the
// literal PoE (fk_space_poe, fk_body_poe) to round-off; tests/kinematics/test_factored_chain.cpp
// checks that on 10,000 configurations per tool.
#pragma once

#include <Eigen/Core>
#include <array>

#include "helix/kinematics/lie_group.hpp"
#include "helix/kinematics/simd_frame.hpp"
#include "helix/kinematics/sincos.hpp"

namespace helix {

template <int N>
struct FactoredChain {
  SimdFrame L_base;                                 // G_1
  std::array<SimdFrame, static_cast<size_t>(N)> L;  // L[i] = G_i^-1 G_(i+1); L[N-1] = G_N^-1 M
  std::array<bool, static_cast<size_t>(N)> prismatic{};
};

// A frame whose z axis is the unit vector z, origin o (any completion of z to a right-handed
// basis works: the choice cancels in L_i).
inline Mat4 frame_with_z_axis(const Vec3& z, const Vec3& o) {
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = (helper - helper.dot(z) * z).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return make_transform(R, o);
}

// S_space columns [omega; v] (unit omega with omega . v = 0 for revolute, omega = 0 and unit v
// for prismatic, as the model loader guarantees) and the tool's home pose M.
template <int N>
FactoredChain<N> factor_chain(const Eigen::Matrix<double, 6, N>& S_space, const Mat4& M_home) {
  FactoredChain<N> chain;
  std::array<Mat4, static_cast<size_t>(N)> G;
  for (size_t i = 0; i < static_cast<size_t>(N); ++i) {
    const Vec3 w = S_space.col(static_cast<int>(i)).template head<3>();
    const Vec3 v = S_space.col(static_cast<int>(i)).template tail<3>();
    chain.prismatic[i] = w.squaredNorm() < 0.5;
    // For a revolute joint v = -w x o for any point o on the axis; w x v is the one nearest 0.
    G[i] = chain.prismatic[i] ? frame_with_z_axis(v.normalized(), Vec3::Zero())
                              : frame_with_z_axis(w.normalized(), w.cross(v));
  }
  chain.L_base = simd_frame(G[0]);
  for (size_t i = 0; i + 1 < static_cast<size_t>(N); ++i) {
    chain.L[i] = simd_frame(compose(inverse_transform(G[i]), G[i + 1]));
  }
  chain.L[static_cast<size_t>(N) - 1] = simd_frame(compose(inverse_transform(G[static_cast<size_t>(N) - 1]), M_home));
  return chain;
}

// Runs the chain at q: calls at_joint(i, F) with joint i's frame F at q (before its own motion)
// for every joint, and leaves the tool pose in T. The joint motions are folded into the links
// first (M_i = Z(q_i) L_i, all independent), so the dependent chain is one compose per joint.
template <int N, typename AtJoint>
void run_factored_chain(const FactoredChain<N>& chain, const double* q, SimdFrame& T, AtJoint&& at_joint) {
  double sin_q[N];
  double cos_q[N];
  sincos_batch<N>(q, sin_q, cos_q);
  SimdFrame M[N];
  for (size_t i = 0; i < static_cast<size_t>(N); ++i) {
    if (chain.prismatic[i]) {
      translate_z_then(chain.L[i], q[i], M[i]);
    } else {
      rotate_z_then(chain.L[i], sin_q[i], cos_q[i], M[i]);
    }
  }
  T = chain.L_base;
  for (int i = 0; i < N; ++i) {
    at_joint(i, static_cast<const SimdFrame&>(T));
    SimdFrame next;
    compose(T, M[i], next);
    T = next;
  }
}

}  // namespace helix
