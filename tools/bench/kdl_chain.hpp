// Orocos KDL chains built from a helix ArmModel, for the side-by-side benchmarks only (the
// library never needs KDL). Both chains compute exactly helix's pose:
//   screw chain: per joint a Joint(origin = point on the axis, axis = omega, RotAxis) on a
//                segment with an identity tip, so the chain product is e^[S1]q1 ... e^[Sn]qn,
//                then a fixed segment M. The literal PoE.
//   z chain:     each joint frame A_i has its z axis on the screw axis (the URDF/DH shape KDL is
//                usually fed): fixed A_1, then per joint RotZ with tip A_i^-1 A_(i+1), A_(n+1) = M
//                (frames from z_chain_frames.hpp). KDL's fastest path (RotZ needs no axis-angle
//                rotation); the fair comparison.
// bench_kinematics includes this header in its native build (it uses KDL's FK and Jacobian
// solvers only); bench_ik does not: its KDL side is kdl_ik_runner.cpp, compiled generic.
// KDL twists and Jacobians are [v; omega] with the reference point at the tool, expressed in
// the base frame; convert with to_space_jacobian below.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/lie_group.hpp"
#include "z_chain_frames.hpp"

namespace helix::bench {

inline KDL::Frame to_kdl(const Mat4& T) {
  return KDL::Frame(KDL::Rotation(T(0, 0), T(0, 1), T(0, 2), T(1, 0), T(1, 1), T(1, 2), T(2, 0), T(2, 1), T(2, 2)),
                    KDL::Vector(T(0, 3), T(1, 3), T(2, 3)));
}

inline Mat4 from_kdl(const KDL::Frame& F) {
  Mat4 T = Mat4::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T(r, c) = F.M(r, c);
    T(r, 3) = F.p(r);
  }
  return T;
}

template <int N>
KDL::Chain make_screw_chain(const ArmModel<N>& model) {
  KDL::Chain chain;
  for (int i = 0; i < N; ++i) {
    const Twist S = model.S_space.col(i);
    const Vec3 q = axis_point(S);
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Vector(q.x(), q.y(), q.z()),
                                             KDL::Vector(S(0), S(1), S(2)), KDL::Joint::RotAxis),
                                  KDL::Frame::Identity()));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), to_kdl(model.M_home)));
  return chain;
}

template <int N>
KDL::Chain make_z_chain(const ArmModel<N>& model) {
  const std::array<Mat4, N + 1> frames = z_chain_frames(model);
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), to_kdl(frames[0])));
  for (size_t i = 1; i < frames.size(); ++i) {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), to_kdl(frames[i])));
  }
  return chain;
}

template <int N>
KDL::JntArray to_kdl(const JointVector<N>& q) {
  KDL::JntArray out(N);
  for (int i = 0; i < N; ++i) out(i) = q(i);
  return out;
}

// KDL's Jacobian (rows [v; omega], reference point p = tool origin, base frame) to helix's
// space Jacobian (rows [omega; v], reference point = base origin): v_s = v_p + p x omega.
template <int N>
Jacobian<N> to_space_jacobian(const KDL::Jacobian& J, const Vec3& p_tool) {
  Jacobian<N> J_s;
  for (int i = 0; i < N; ++i) {
    const Vec3 v(J(0, i), J(1, i), J(2, i));
    const Vec3 w(J(3, i), J(4, i), J(5, i));
    J_s.col(i).template head<3>() = w;
    J_s.col(i).template tail<3>() = v + p_tool.cross(w);
  }
  return J_s;
}

}  // namespace helix::bench
