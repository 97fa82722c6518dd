// The fixed frames of the "z chain" built from a helix ArmModel, computed with helix code and
// without KDL, so that bench_ik's native side can hand them to its generic KDL side as plain
// doubles (kdl_ik_runner.hpp). kdl_chain.hpp's make_z_chain turns the same frames into a
// KDL::Chain for bench_kinematics.
//   Each joint frame A_i has its z axis on the screw axis (the URDF/DH shape KDL is usually
//   fed): fixed A_1, then per joint RotZ with tip A_i^-1 A_(i+1), A_(n+1) = M.
#pragma once

#include <array>
#include <cmath>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix::bench {

// A point on the revolute axis: for unit omega, v = -omega x q gives q = omega x v (the foot of
// the perpendicular from the origin).
inline Vec3 axis_point(const Twist& S) { return S.head<3>().cross(S.tail<3>()); }

// A frame at the axis point whose z axis is omega.
inline Mat4 axis_frame(const Twist& S) {
  const Vec3 z = S.head<3>().normalized();
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = helper.cross(z).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return make_transform(R, axis_point(S));
}

// frames[0] = A_1 (fixed segment), frames[i] = A_i^-1 A_(i+1) (tip of the RotZ joint i).
template <int N>
std::array<Mat4, N + 1> z_chain_frames(const ArmModel<N>& model) {
  std::array<Mat4, N + 1> frames;
  Mat4 A_prev = axis_frame(model.S_space.col(0));
  frames[0] = A_prev;
  for (int i = 0; i < N; ++i) {
    const Mat4 A_next = i + 1 < N ? axis_frame(model.S_space.col(i + 1)) : model.M_home;
    frames[static_cast<size_t>(i) + 1] = compose(inverse_transform(A_prev), A_next);
    A_prev = A_next;
  }
  return frames;
}

}  // namespace helix::bench
