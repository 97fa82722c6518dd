// stop: brake to rest from the current command; completed at rest (the controller then holds).
#pragma once

#include "controller/joint_motion.hpp"
#include "controller/motion.hpp"

namespace helix::runtime {

template <int N>
class StopMove {
 public:
  MotionStatus step(const MotionTick<N>& t, JointVector<N>& q_next, Reason&) {
    const JointStep<N> s = brake<N>(t.q, t.dq, t.a_motion, t.dt);
    q_next = s.q_next;
    return s.arrived ? MotionStatus::kCompleted : MotionStatus::kRunning;
  }

  double distance_to_go(const JointVector<N>&, const JointVector<N>& dq_cmd) const { return dq_cmd.norm(); }
};

}  // namespace helix::runtime
