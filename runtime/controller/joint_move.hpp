// move_joints: a straight line in joint space to q_goal (joint_motion.hpp's move_to), at
// speed_scale times the velocity limits.
#pragma once

#include "controller/joint_motion.hpp"
#include "controller/motion.hpp"

namespace helix::runtime {

template <int N>
class JointMove {
 public:
  JointMove(const JointVector<N>& q_goal, double speed_scale) : q_goal_(q_goal), speed_scale_(speed_scale) {}

  static JointVector<N> goal_of(const MotionRequest& request) {
    JointVector<N> q;
    for (int i = 0; i < N; ++i) q(i) = request.q_target[static_cast<size_t>(i)];
    return q;
  }

  MotionStatus step(const MotionTick<N>& t, JointVector<N>& q_next, Reason&) {
    const JointStep<N> s = move_to<N>(t.q, t.dq, q_goal_, t.limits.v_max_rad_s * speed_scale_, t.a_motion, t.dt);
    q_next = s.q_next;
    return s.arrived ? MotionStatus::kArrived : MotionStatus::kRunning;
  }

  double distance_to_go(const JointVector<N>& q_meas, const JointVector<N>&) const {
    return (q_goal_ - q_meas).norm();
  }

 private:
  JointVector<N> q_goal_;
  double speed_scale_;
};

}  // namespace helix::runtime
