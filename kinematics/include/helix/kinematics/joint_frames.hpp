// Where the joints are at a configuration (seed 1.2 b): the frame of each link, for drawing the
// arm. A screw axis fixes a line, not a point on it, so the caller gives one point per axis at
// home (the model file's optional `origin`).
//
//   T_s_joint[i] = e^[S1]q1 ... e^[Si]qi * Trans(origin_home_i)
//
// Its position is the home origin carried by the joints before i (joint i's own exponential
// leaves a point on its axis where it is); its rotation is that of link i, equal to the space
// frame's at home. Real-time safe: no allocation, no I/O.
#pragma once

#include <array>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix {

template <int N>
using JointPoints = Eigen::Matrix<double, 3, N>;  // one point (m) per column

template <int N>
void joint_frames_space(const ArmModel<N>& model, const JointVector<N>& q,
                        const JointPoints<N>& origins_home,
                        std::array<Mat4, static_cast<size_t>(N)>& T_s_joint) {
  PoeProduct product;
  for (int i = 0; i < N; ++i) {
    product.multiply_joint(model.S_space.col(i), q(i));
    T_s_joint[static_cast<size_t>(i)] = make_transform(product.R, product.R * origins_home.col(i) + product.p);
  }
}

}  // namespace helix
