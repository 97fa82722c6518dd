// execute_trajectory: a joint trajectory of up to 256 waypoints (planners' JointTrajectory:
// timed as ros2_control's JointTrajectoryController interpolates it, or untimed and timed here,
// jerk-limited, through every waypoint), planned and checked in full before the arm follows it.
//
// Planning and checking a long trajectory takes milliseconds (bench_trajectory: about 10 ms to
// time 256 waypoints, 3.6 ms to check 29 s of them), so it runs off the loop
// (ControllerIo::run_off_loop). Meanwhile the command brakes to rest, jerk-limited, from the
// commanded state (at once done when it already is at rest), and the trajectory is planned
// from that rest: its start is known before the planning begins, whatever the planning takes,
// and a trajectory that replaces a running motion begins without a jump in position,
// velocity or acceleration. A refusal (a sample beyond the position, velocity, acceleration or
// jerk limits, a first waypoint not reachable in its time, an end not at rest) fails the
// request with the waypoint and the joint before the arm has followed any of it.
//
// An untimed trajectory with a blend tolerance passes its interior waypoints within it instead
// of exactly (trajectory_blend.hpp); the completion reply says how many and how close.
//
// Two trajectory buffers (TrajectoryPlanning): the worker fills one while the loop may still
// sample the other; a plan that succeeded becomes the executing one when its move begins. The
// loop hands over the waypoints; the worker builds the trajectory from them.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>

#include "controller/controller_io.hpp"
#include "controller/joint_move.hpp"
#include "controller/motion.hpp"
#include "controller/planned_start.hpp"
#include "controller/request_validation.hpp"
#include "helix/planners/joint_trajectory.hpp"
#include "helix/planners/trajectory_blend.hpp"
#include "loop/off_loop_job.hpp"
#include "types/trajectory_payload.hpp"

namespace helix::runtime {

template <int N>
class TrajectoryPlanning final : public OffLoopJob {
 public:
  using Trajectory = JointTrajectory<N, kMaxTrajectoryPoints>;
  static constexpr double kCheckAllowance = 1e-6;

  // The loop, while !busy(): the waypoints, the state they start from and the limits to plan
  // and check with. Copies the points in use into the planning buffer (about 50 bytes a joint
  // a waypoint).
  void set_problem(const TrajectoryPayload& points, const OtgState<N>& start, const OtgLimits<N>& limits,
                   const JointVector<N>& q_min, const JointVector<N>& q_max, double dt) {
    point_count_ = std::min<int>(points.point_count, kMaxTrajectoryPoints);
    blend_tolerance_ = points.blend_tolerance_rad;
    for (int k = 0; k < point_count_; ++k) {
      const size_t u = static_cast<size_t>(k);
      JointWaypoint<N> w;
      for (int i = 0; i < N; ++i) w.q(i) = points.q[u][static_cast<size_t>(i)];
      if (points.has_velocities) {
        w.dq.emplace();
        for (int i = 0; i < N; ++i) (*w.dq)(i) = points.dq[u][static_cast<size_t>(i)];
      }
      if (points.has_accelerations) {
        w.ddq.emplace();
        for (int i = 0; i < N; ++i) (*w.ddq)(i) = points.ddq[u][static_cast<size_t>(i)];
      }
      if (points.has_times) w.time_from_start_s = points.time_from_start_s[u];
      waypoints_[u] = w;
    }
    start_ = start;
    limits_ = limits;
    q_min_ = q_min;
    q_max_ = q_max;
    dt_ = dt;
  }

  // Valid once !busy() after a hand-over.
  const TrajectoryResult& result() const { return result_; }
  const BlendReport& blend_report() const { return blend_report_; }
  const Trajectory& planned() const { return buffers_[1 - executing_]; }
  // The planned trajectory becomes the executing one (the loop, after a successful plan).
  void promote() { executing_ = 1 - executing_; }
  const Trajectory& executing() const { return buffers_[executing_]; }

 protected:
  void run() override {
    result_ = plan_blended(waypoints_.data(), point_count_, blend_tolerance_, start_, limits_, q_min_, q_max_, dt_,
                           planning(), blend_report_);
    // Checked against the limits the plan was made with less the generators' rounding reserve
    // (the enforcer's, below the model's): a profile at exactly a limit has backward
    // differences a few 1e-10 of it beyond (controller_impl.hpp, kRoundingReserve).
    OtgLimits<N> check = limits_;
    check.v_max *= 1.0 + kCheckAllowance;
    check.a_max *= 1.0 + kCheckAllowance;
    check.j_max *= 1.0 + kCheckAllowance;
    if (result_.ok()) result_ = planning().check(check, q_min_, q_max_, dt_);
    // A blended trajectory that fails its check is judged as the exact one instead (a refusal
    // then names the request's own waypoint).
    if (!result_.ok() && blend_report_.blended > 0) {
      result_ = plan_blended(waypoints_.data(), point_count_, 0.0, start_, limits_, q_min_, q_max_, dt_, planning(),
                             blend_report_);
      if (result_.ok()) result_ = planning().check(check, q_min_, q_max_, dt_);
    }
  }

 private:
  Trajectory& planning() { return buffers_[1 - executing_]; }

  Trajectory buffers_[2];
  int executing_ = 0;
  std::array<JointWaypoint<N>, kMaxTrajectoryPoints> waypoints_{};  // the request's, all of them
  int point_count_ = 0;
  double blend_tolerance_ = 0.0;
  BlendReport blend_report_{};
  OtgState<N> start_{};
  OtgLimits<N> limits_{};
  JointVector<N> q_min_ = JointVector<N>::Zero();
  JointVector<N> q_max_ = JointVector<N>::Zero();
  double dt_ = 0.001;
  TrajectoryResult result_{};
};

// Why a trajectory was refused, naming the waypoint (1-based, as a file's rows count them) and
// the joint.
inline void describe_refusal(const TrajectoryResult& r, int point_count, Reason& why) {
  char where[96] = "";
  int n = 0;
  if (r.segment >= 0) n = std::snprintf(where, sizeof where, " at waypoint %d of %d", r.segment + 1, point_count);
  if (r.joint >= 0 && n >= 0 && static_cast<size_t>(n) < sizeof where) {
    n += std::snprintf(where + n, sizeof where - static_cast<size_t>(n), ", joint %d", r.joint + 1);
  }
  if (r.value != 0.0 || r.limit != 0.0) {
    set_reason(why, "trajectory refused before moving: %s%s (%.6g against %.6g, t = %.4f s)", to_string(r.status),
               where, r.value, r.limit, r.t_s);
  } else {
    set_reason(why, "trajectory refused before moving: %s%s", to_string(r.status), where);
  }
}

template <int N>
class TrajectoryMove {
 public:
  static constexpr RequestKind kKind = RequestKind::kExecuteTrajectory;

  // The request's waypoints are only valid until the io's next poll: they are copied into the
  // set-up's storage, the controller's, kept until the next trajectory.
  TrajectoryMove(const MotionRequest& request, const MotionSetup<N>& setup)
      : points_(setup.trajectory_points),
        speed_scale_(request.speed_scale),
        planning_(setup.trajectory_planning),
        io_(setup.io) {
    copy_points(*request.trajectory, setup.trajectory_points);
  }

  MotionStatus step(const MotionTick<N>& t, JointVector<N>& q_next, Reason& why) {
    const StartStep start = start_.step(
        t, planning_, io_,
        [&](const JointVector<N>& rest_q) {
          OtgState<N> rest;
          rest.q = rest_q;
          rest.dq.setZero();
          rest.ddq.setZero();
          // An untimed trajectory is timed with the speed scale (joint_move.hpp); a timed one
          // keeps the times it was given and is checked against the full limits.
          const OtgLimits<N> limits = points_.has_times ? t.otg : scaled_in_time(t.otg, speed_scale_);
          planning_.set_problem(points_, rest, limits, t.limits.q_min_rad, t.limits.q_max_rad, t.dt);
        },
        [&] { return planning_.result().ok(); }, q_next);
    switch (start) {
      case StartStep::kBraking:
        return MotionStatus::kRunning;
      case StartStep::kRefused:
        describe_refusal(planning_.result(), points_.point_count, why);
        return MotionStatus::kFailed;
      case StartStep::kStarted:
        planning_.promote();  // the plan becomes the executing buffer only once it is followed
        break;
      case StartStep::kMoving:
        break;
    }
    const auto& tr = planning_.executing();
    const double time_s = static_cast<double>(start_.moving_ticks()) * t.dt;
    if (time_s >= tr.duration()) {
      q_next = tr.at(tr.duration()).q;
      const BlendReport& blend = planning_.blend_report();
      if (blend.blended > 0) {
        set_reason(why, "%d waypoints in %.4f s (timed by helix, jerk-limited; %d blended, within %.3g rad of each)",
                   points_.point_count, tr.duration(), blend.blended, blend.max_distance);
      } else {
        set_reason(why, "%d waypoints in %.4f s (%s)", tr.size(), tr.duration(),
                   tr.timed() ? "as timed" : "timed by helix, jerk-limited");
      }
      return MotionStatus::kArrived;
    }
    q_next = tr.at(time_s).q;
    return MotionStatus::kRunning;
  }

  double distance_to_go(const JointVector<N>& q_meas, const JointVector<N>& dq_cmd) const {
    if (!start_.started()) return dq_cmd.norm();
    const auto& tr = planning_.executing();
    return (tr.at(tr.duration()).q - q_meas).norm();
  }

 private:
  const TrajectoryPayload& points_;
  double speed_scale_;
  TrajectoryPlanning<N>& planning_;
  ControllerIo& io_;
  PlannedStart<N> start_;
};

}  // namespace helix::runtime
