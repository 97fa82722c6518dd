// move_point: the tool tip toward p_goal by one chapter 3 QP step a tick (point_motion.hpp),
// inside a per-tick box built from the limits and the last command.
#pragma once

#include "controller/motion.hpp"
#include "controller/point_motion.hpp"

namespace helix::runtime {

template <int N>
class PointMove {
 public:
  // model: the arm with the enforcer's position band.
  PointMove(const MotionRequest& request, const ArmModel<N>& model, const config::DaemonConfig& config,
            const JointVector<N>& q_now)
      : speed_scale_(request.speed_scale), motion_(model, config) {
    motion_.begin(request, q_now);
  }

  MotionStatus step(const MotionTick<N>& t, JointVector<N>& q_next, Reason& why) {
    // The QP's box, per tick: the velocity limits, the acceleration limits around the last
    // COMMANDED step (so the enforcer has nothing to cut) and the position limits, which win
    // when they conflict. It need not contain 0: a moving joint cannot stop within a tick.
    const JointLimits<N>& l = t.limits;
    const JointVector<N> v_dt = l.v_max_rad_s * (speed_scale_ * t.dt);
    const JointVector<N> step_prev = t.dq * t.dt;
    const JointVector<N> ramp_dt2 = t.a_point * (t.dt * t.dt);
    JointVector<N> lower = (-v_dt).cwiseMax(step_prev - ramp_dt2).cwiseMax(l.q_min_rad - t.q);
    JointVector<N> upper = v_dt.cwiseMin(step_prev + ramp_dt2).cwiseMin(l.q_max_rad - t.q);
    lower = lower.cwiseMin(upper);
    const PointStepStatus status =
        motion_.step(t.q, step_prev, ramp_dt2, t.a_motion * (t.dt * t.dt), lower, upper, q_next, why);
    switch (status) {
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
