// move_point: the tool tip toward p_goal by one chapter 3 QP step a tick (point_motion.hpp),
// inside a per-tick box that keeps the command's velocity, acceleration and jerk inside the
// generators' limits (velocity times speed_scale; point_step_box.hpp).
#pragma once

#include "controller/motion.hpp"
#include "controller/point_motion.hpp"

namespace helix::runtime {

template <int N>
class PointMove {
 public:
  static constexpr RequestKind kKind = RequestKind::kMovePoint;

  // The QP steps inside the set-up's model: the arm with the enforcer's position band.
  PointMove(const MotionRequest& request, const MotionSetup<N>& setup)
      : speed_scale_(request.speed_scale), motion_(setup.model, setup.config) {
    motion_.begin(request, setup.q_now);
  }

  MotionStatus step(const MotionTick<N>& t, JointVector<N>& q_next, Reason& why) {
    OtgLimits<N> limits = t.otg;
    limits.v_max *= speed_scale_;
    switch (motion_.step(t, limits, q_next, why)) {
      case PointStepStatus::kConverged: return MotionStatus::kArrived;
      case PointStepStatus::kFailed: return MotionStatus::kFailed;
      case PointStepStatus::kRunning: break;
    }
    return MotionStatus::kRunning;
  }

  double distance_to_go(const JointVector<N>&, const JointVector<N>&) const { return motion_.distance_to_goal_m(); }

 private:
  double speed_scale_;
  PointMotion<N> motion_;
};

}  // namespace helix::runtime
