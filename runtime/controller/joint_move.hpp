// move_joints: the jerk-limited generator (planners' JerkLimitedTrajectory) from the commanded
// state to q_goal, planned once on the first tick and sampled every tick after: time-optimal
// for the slowest joint, every joint finishing with it, inside the position range.
//
// speed_scale s slows the whole motion down in time: the generator plans with v_max s,
// a_max s^2 and j_max s^3, which is the full-speed motion played 1/s times slower (for a move
// from rest: the same path, duration T / s). Scaling the velocity alone would keep the full
// acceleration and jerk, so a cautious s = 0.1 would still start and stop as hard as s = 1.
#pragma once

#include <cstdint>

#include "controller/motion.hpp"
#include "controller/request_validation.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"
#include "types/motion_names.hpp"

namespace helix::runtime {

template <int N>
OtgLimits<N> scaled_in_time(const OtgLimits<N>& l, double speed_scale) {
  const double s = speed_scale;
  return {l.v_max * s, l.a_max * (s * s), l.j_max * (s * s * s)};
}

template <int N>
class JointMove {
 public:
  static constexpr RequestKind kKind = RequestKind::kMoveJoints;

  JointMove(const MotionRequest& request, const MotionSetup<N>&) : JointMove(goal_of(request), request.speed_scale) {}
  // The joint move of another motion (move_pose's, to its IK solution).
  JointMove(const JointVector<N>& q_goal, double speed_scale) : q_goal_(q_goal), speed_scale_(speed_scale) {}

  static JointVector<N> goal_of(const MotionRequest& request) {
    JointVector<N> q;
    for (int i = 0; i < N; ++i) q(i) = request.q_target[static_cast<size_t>(i)];
    return q;
  }

  MotionStatus step(const MotionTick<N>& t, JointVector<N>& q_next, Reason& why) {
    if (ticks_ == 0) {
      const OtgStatus status = trajectory_.plan(t.state, q_goal_, scaled_in_time(t.otg, speed_scale_),
                                                t.limits.q_min_rad, t.limits.q_max_rad);
      if (status != OtgStatus::kOk) {
        set_reason(why, "the jerk-limited generator refused the move: %s", to_string(status));
        return MotionStatus::kFailed;
      }
    }
    ++ticks_;
    const double time_s = static_cast<double>(ticks_) * t.dt;
    if (time_s >= trajectory_.duration()) {
      q_next = q_goal_;
      return MotionStatus::kArrived;
    }
    q_next = trajectory_.at(time_s).q;
    return MotionStatus::kRunning;
  }

  double distance_to_go(const JointVector<N>& q_meas, const JointVector<N>&) const {
    return (q_goal_ - q_meas).norm();
  }

  // The planned duration (0 before the first step).
  double duration_s() const { return ticks_ == 0 ? 0.0 : trajectory_.duration(); }

 private:
  JointVector<N> q_goal_;
  double speed_scale_;
  int64_t ticks_ = 0;  // ticks since the plan
  JerkLimitedTrajectory<N> trajectory_;
};

}  // namespace helix::runtime
