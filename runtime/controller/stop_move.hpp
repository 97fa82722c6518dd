// stop: time-optimal jerk-limited braking from the commanded state (jerk_brake.hpp: each joint
// in its own shortest time); completed at rest (the controller then holds).
#pragma once

#include <cstdint>

#include "controller/jerk_brake.hpp"
#include "controller/motion.hpp"

namespace helix::runtime {

template <int N>
class StopMove {
 public:
  static constexpr RequestKind kKind = RequestKind::kStop;

  StopMove() = default;
  StopMove(const MotionRequest&, const MotionSetup<N>&) {}

  MotionStatus step(const MotionTick<N>& t, JointVector<N>& q_next, Reason&) {
    if (ticks_ == 0) brake_.plan(t.state, t.otg);
    ++ticks_;
    const double time_s = static_cast<double>(ticks_) * t.dt;
    q_next = brake_.q_at(time_s);
    return time_s >= brake_.duration_s() ? MotionStatus::kCompleted : MotionStatus::kRunning;
  }

  double distance_to_go(const JointVector<N>&, const JointVector<N>& dq_cmd) const { return dq_cmd.norm(); }

 private:
  JerkBrake<N> brake_;
  int64_t ticks_ = 0;
};

}  // namespace helix::runtime
