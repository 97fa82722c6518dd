// The state every motion begins from: the command stream's position, velocity and
// acceleration, consistent with its backward differences at the loop period (the way
// Franka's arm differentiates it).
//
// From the last three commands q_{k-2}, q_{k-1}, q_k (backward differences dq_k, ddq_k) it is
// the state at t_k of the parabola through them: q_k, dq_k + ddq_k dt / 2, ddq_k. A motion
// planned from that state continues the parabola with a jerk-limited trajectory that matches
// it in position, velocity and acceleration at t_k, so the stream's next backward differences
// (each takes at most the last four commands, all on that one curve) are averages of the
// curve's own velocity, acceleration and jerk: inside the limits the new motion plans with,
// whatever the previous motion was (a sampled trajectory, a QP step, a cut). Planning from the
// backward differences themselves would instead start half a tick behind in velocity: at an
// acceleration a that steps the stream's acceleration by a / 2 in one tick (a jerk of a / (2 dt),
// Franka's whole jerk limit at 10 rad/s^2).
#pragma once

#include "helix/kinematics/arm_model.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"

namespace helix::runtime {

template <int N>
OtgState<N> commanded_state(const JointVector<N>& q, const JointVector<N>& dq_backward,
                            const JointVector<N>& ddq_backward, double dt) {
  OtgState<N> s;
  s.q = q;
  s.dq = dq_backward + (0.5 * dt) * ddq_backward;
  s.ddq = ddq_backward;
  return s;
}

}  // namespace helix::runtime
