// The reach of an arm: a sphere about the base origin that holds the tool frame's origin for
// every q (joint limits ignored), so a goal outside it is refused at once instead of after an
// IK or QP run that cannot succeed.
//
// Rotation about joint i's axis leaves every point of that axis fixed, so the distance from a
// point on axis i to a point on axis i+1 (both carried by link i) is the same for every q; the
// triangle inequality then bounds |p_tool - 0| by the sum of those distances from the base
// origin through one point on each axis to the tool origin, plus the stroke of each prismatic
// joint (which slides everything after it). Each axis point is the one nearest the previous
// point, which keeps the sum short (exact for a planar arm stretched out at home).
#pragma once

#include <algorithm>
#include <cmath>

#include "helix/kinematics/arm_model.hpp"

namespace helix {

template <int N>
double reach_radius_m(const ArmModel<N>& model) {
  Vec3 anchor = Vec3::Zero();
  double radius = 0.0;
  for (int i = 0; i < N; ++i) {
    const Vec3 w = model.S_space.col(i).template head<3>();
    const Vec3 v = model.S_space.col(i).template tail<3>();
    if (model.chain.prismatic[static_cast<size_t>(i)]) {
      radius += std::max(std::abs(model.q_min_rad(i)), std::abs(model.q_max_rad(i)));
      continue;
    }
    const Vec3 on_axis = w.cross(v);  // v = -w x p for a point p on the axis, |w| = 1
    const Vec3 nearest = on_axis + w * w.dot(anchor - on_axis);
    radius += (nearest - anchor).norm();
    anchor = nearest;
  }
  return radius + (model.M_home.template topRightCorner<3, 1>() - anchor).norm();
}

}  // namespace helix
