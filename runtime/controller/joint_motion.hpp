// Joint-space motion generation, one tick at a time, from wherever the last command is:
//   - move_to: a straight line in joint space to the target with a trapezoidal speed profile
//     (every joint starts and ends together because they share one path parameter), at
//     speed_scale times the velocity limits and within the acceleration the caller gives;
//   - brake: decelerate the current velocity to rest, keeping its direction.
// Both are computed from the enforcer's last command (q, dq), so a step the enforcer shortened
// is simply continued from where the arm was really sent. Real-time safe.
//
// move_to starts from the current velocity, which need not point at the target (a move
// preempted by one in another direction, a move_point taken over): while the velocity the
// trapezoid asks for is more than twice the planning acceleration away (what the enforcer
// allows when its limits are on), the velocity turns toward it at that rate instead, so the
// arm curves onto the new line rather than the enforcer cutting the step.
#pragma once

#include <cmath>
#include <limits>

#include "helix/kinematics/arm_model.hpp"

namespace helix::runtime {

template <int N>
struct JointStep {
  JointVector<N> q_next;
  bool arrived = false;  // q_next is the target (move_to) or the arm is at rest (brake)
};

// One tick of the trapezoid toward q_target.
template <int N>
JointStep<N> move_to(const JointVector<N>& q, const JointVector<N>& dq, const JointVector<N>& q_target,
                     const JointVector<N>& v_max, const JointVector<N>& a_max, double dt) {
  JointStep<N> out;
  const JointVector<N> delta = q_target - q;
  const double distance = delta.norm();
  if (distance < 1e-12) {
    out.q_next = q_target;
    out.arrived = true;
    return out;
  }
  const JointVector<N> u = delta / distance;
  // Path speed and acceleration limits: the tightest joint, through |u_i|.
  double speed_max = std::numeric_limits<double>::infinity();
  double accel = std::numeric_limits<double>::infinity();
  for (int i = 0; i < N; ++i) {
    const double ui = std::abs(u(i));
    if (ui < 1e-15) continue;
    speed_max = std::min(speed_max, v_max(i) / ui);
    accel = std::min(accel, a_max(i) / ui);
  }
  const double speed = std::max(0.0, dq.dot(u));
  double speed_next = std::min(speed + accel * dt, speed_max);
  speed_next = std::min(speed_next, std::sqrt(2.0 * accel * distance));  // braking distance
  const double step = speed_next * dt;
  const bool arriving = step >= distance;
  const JointVector<N> dq_wanted = arriving ? JointVector<N>(delta / dt) : JointVector<N>(u * speed_next);
  // On the line the change is at most accel dt along u, up to 2x in the ramp's last ticks.
  const JointVector<N> change = dq_wanted - dq;
  const double turn_ratio = (change.cwiseAbs().array() / (a_max.array() * dt)).maxCoeff();
  if (turn_ratio > 2.0) {
    out.q_next = q + (dq + change * (2.0 / turn_ratio)) * dt;
    return out;
  }
  if (arriving) {
    out.q_next = q_target;
    out.arrived = true;
  } else {
    out.q_next = q + u * step;
  }
  return out;
}

// One tick of braking at a_max (the whole velocity vector scaled, direction kept).
template <int N>
JointStep<N> brake(const JointVector<N>& q, const JointVector<N>& dq, const JointVector<N>& a_max, double dt) {
  JointStep<N> out;
  const double ratio = (dq.cwiseAbs().array() / (a_max.array() * dt)).maxCoeff();
  if (!(ratio > 1.0)) {  // one tick's deceleration stops it (also: NaN-safe)
    out.q_next = q;
    out.arrived = true;
    return out;
  }
  out.q_next = q + dq * (1.0 - 1.0 / ratio) * dt;
  return out;
}

}  // namespace helix::runtime
