// move_point: the tool tip toward p_goal by one chapter 3 QP step per tick (seed 3.6-3.9,
// planners' ToolTipController), keep_axis and walls as requested, inside a per-tick box of
// joint steps (point_step_box.hpp) that keeps the command stream's backward-difference
// velocity, acceleration and jerk inside the limits and lets every joint still brake,
// jerk-limited, within its share of the remaining path. The controller runs on the arm with the
// enforcer's position band, and the box is built around the last COMMANDED step, so its
// iterates are commands the enforcer passes unchanged; should the enforcer change one anyway,
// the planner continues from the command (resync).
//
// The approach decelerates: joint i moving |step_i| a tick while the tip moves s a tick has
// about |step_i| * (distance / s) still to go, and that is its travel in the box (a wall ahead
// is a place to stop at too: the QP sees a wall one step ahead only, so the approach brakes for
// the nearest wall as for the goal; a joint's position limit likewise). The planner is asked
// for the exact goal (tolerance 0); once the tip is within the tolerance (and the axis, with
// keep_axis) the command brakes to rest jerk-limited (jerk_brake.hpp) and the move has arrived
// where that brake ends. When the box holds no step the planner accepts (an infeasible QP, a
// stall, the iteration budget), the command takes that tick's step of the same brake and the
// planner tries again the next tick; the verdict comes at rest.
// Real-time safe after construction.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "config/daemon_config.hpp"
#include "controller/jerk_brake.hpp"
#include "controller/motion.hpp"
#include "controller/motion_types.hpp"
#include "controller/point_step_box.hpp"
#include "controller/request_validation.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/planners/tool_tip_controller.hpp"

namespace helix::runtime {

enum class PointStepStatus : uint8_t { kRunning, kConverged, kFailed };

template <int N>
class PointMotion {
 public:
  PointMotion(const ArmModel<N>& model, const config::DaemonConfig& config)
      : controller_(model, settings(config)), max_iterations_(config.point_max_iterations) {}

  void begin(const MotionRequest& request, const JointVector<N>& q) {
    ToolTipSettings& s = controller_.settings();
    s.keep_axis = request.keep_axis;
    s.max_iterations = max_iterations_;
    s.position_tolerance_m = 0.0;  // convergence is decided here (see the top of the file)
    wall_count_ = std::min<int>(request.wall_count, kMaxWalls);
    for (int k = 0; k < wall_count_; ++k) {
      const Wall& w = request.walls[static_cast<size_t>(k)];
      walls_[static_cast<size_t>(k)].normal = Vec3(w.normal[0], w.normal[1], w.normal[2]);
      walls_[static_cast<size_t>(k)].point_m = Vec3(w.point[0], w.point[1], w.point[2]);
    }
    const Vec3 goal(request.p_goal[0], request.p_goal[1], request.p_goal[2]);
    start_status_ = controller_.start(q, goal, std::span<const VirtualWall>(walls_.data(), static_cast<size_t>(wall_count_)));
    last_tip_step_m_ = 0.0;
    wall_approach_m_ = 0.0;
    braking_ticks_ = 0;
    resyncs_ = 0;
    phase_ = Phase::kReaching;
  }

  // One tick: the next command from the last one (t.q, its backward differences t.dq and
  // t.state.ddq) within `limits` (the generators' limits, velocity scaled by speed_scale).
  PointStepStatus step(const MotionTick<N>& t, const OtgLimits<N>& limits, JointVector<N>& q_next, Reason& reason) {
    if (phase_ != Phase::kReaching) return brake_step(t, q_next);
    ReachStatus status = start_status_;
    start_status_ = ReachStatus::kRunning;
    if (status == ReachStatus::kInvalidInput || status == ReachStatus::kStartViolatesWall) {
      q_next = t.q;
      return fail(status, reason);
    }
    if ((controller_.state().q.array() != t.q.array()).any()) {
      controller_.resync(t.q);
      ++resyncs_;
    }
    if (within_tolerance()) return begin_brake(t, q_next);
    JointVector<N> up, down;
    travel(t, up, down);
    const StepBox<N> box = jerk_limited_step_box<N>(t.q, t.dq, t.state.ddq, up, down, t.limits.q_min_rad,
                                                    t.limits.q_max_rad, limits, t.dt);
    // The line search backtracks toward a step inside the box: the jerk-limited brake's.
    brake_.plan(t.state, t.otg);
    const JointVector<N> fallback = (brake_.q_at(t.dt) - t.q).cwiseMax(box.lower).cwiseMin(box.upper);
    tip_before_ = controller_.state().tip;
    const double wall_before_m = controller_.state().min_wall_distance;
    status = controller_.step(box.lower, box.upper, fallback);
    last_tip_step_m_ = (controller_.state().tip - tip_before_).norm();
    wall_approach_m_ = std::isfinite(wall_before_m) ? wall_before_m - controller_.state().min_wall_distance : 0.0;
    switch (status) {
      case ReachStatus::kRunning:
      case ReachStatus::kConverged:
        q_next = controller_.state().q;
        return PointStepStatus::kRunning;
      case ReachStatus::kStalled:
      case ReachStatus::kJointLimit:
      case ReachStatus::kMaxIterations:
        // The exact goal is not reachable, but the tolerance was: that is success.
        if (within_tolerance()) return begin_brake(t, q_next);
        [[fallthrough]];
      default:
        // No step in the box (an infeasible QP at a wall, a stall): brake this tick, jerk-
        // limited, and try again the next; the verdict comes at rest.
        if (brake_.duration_s() > 0.0) {
          q_next = t.q + fallback;
          ++braking_ticks_;
          return PointStepStatus::kRunning;
        }
        q_next = t.q;
        return fail(status, reason);
    }
  }

  // Ticks braked because the box held no acceptable step, and re-synchronisations to a
  // command the enforcer changed: both 0 in normal operation.
  int braking_ticks() const { return braking_ticks_; }
  int resyncs() const { return resyncs_; }

  double distance_to_goal_m() const { return controller_.state().distance_to_goal; }

 private:
  enum class Phase : uint8_t { kReaching, kArriving };

  static ToolTipSettings settings(const config::DaemonConfig& config) {
    ToolTipSettings s;
    s.max_iterations = config.point_max_iterations;
    s.line_search_on_objective = true;  // the per-tick box makes the seed's tip-only rule stall
    return s;
  }

  bool within_tolerance() const {
    const ReachState<N>& st = controller_.state();
    if (st.distance_to_goal > position_tolerance_m_) return false;
    return !controller_.settings().keep_axis || st.axis_change <= controller_.settings().axis_tolerance;
  }

  PointStepStatus begin_brake(const MotionTick<N>& t, JointVector<N>& q_next) {
    phase_ = Phase::kArriving;
    brake_.plan(t.state, t.otg);
    brake_ticks_ = 0;
    return brake_step(t, q_next);
  }

  PointStepStatus brake_step(const MotionTick<N>& t, JointVector<N>& q_next) {
    ++brake_ticks_;
    const double time_s = static_cast<double>(brake_ticks_) * t.dt;
    q_next = brake_.q_at(time_s);
    return time_s < brake_.duration_s() ? PointStepStatus::kRunning : PointStepStatus::kConverged;
  }

  PointStepStatus fail(ReachStatus status, Reason& reason) const {
    const double past_wall_m = std::max(0.0, -controller_.state().min_wall_distance);
    if (past_wall_m > 0.0) {
      set_reason(reason, "move_point: %s after %d QP steps (tip %.4g m from the goal, %.3g m past a wall)",
                 to_string(status), controller_.iterations(), controller_.state().distance_to_goal, past_wall_m);
    } else {
      set_reason(reason, "move_point: %s after %d QP steps (tip %.4g m from the goal)", to_string(status),
                 controller_.iterations(), controller_.state().distance_to_goal);
    }
    return PointStepStatus::kFailed;
  }

  // Each joint's travel before it must be at rest, per direction (see the top of the file).
  void travel(const MotionTick<N>& t, JointVector<N>& up, JointVector<N>& down) const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double ticks_to_go = kInf;
    if (last_tip_step_m_ > 1e-12) ticks_to_go = controller_.state().distance_to_goal / last_tip_step_m_;
    if (wall_approach_m_ > 1e-12 && std::isfinite(controller_.state().min_wall_distance)) {
      ticks_to_go = std::min(ticks_to_go, std::max(0.0, controller_.state().min_wall_distance) / wall_approach_m_);
    }
    for (int i = 0; i < N; ++i) {
      // One tick of jerk from rest is always allowed, so that a joint at rest can start.
      const otg::AxisLimits l{t.otg.v_max(i), t.otg.a_max(i), t.otg.j_max(i)};
      const double j_dt = l.j_max * t.dt;
      const double minimum = 2.0 * detail::stopping_displacement(j_dt * t.dt, j_dt, l) + j_dt * t.dt * t.dt;
      const double along = std::isfinite(ticks_to_go) ? std::abs(t.dq(i)) * t.dt * ticks_to_go : kInf;
      const double share = std::max(along, minimum);
      up(i) = std::min(share, std::max(0.0, t.limits.q_max_rad(i) - t.q(i)));
      down(i) = std::min(share, std::max(0.0, t.q(i) - t.limits.q_min_rad(i)));
    }
  }

  ToolTipController<N, kMaxWalls> controller_;
  double position_tolerance_m_ = ToolTipSettings{}.position_tolerance_m;
  double last_tip_step_m_ = 0.0;
  double wall_approach_m_ = 0.0;  // last tick's decrease of the distance to the nearest wall
  Vec3 tip_before_ = Vec3::Zero();
  int max_iterations_;
  std::array<VirtualWall, kMaxWalls> walls_{};
  int wall_count_ = 0;
  int braking_ticks_ = 0;
  int resyncs_ = 0;
  ReachStatus start_status_ = ReachStatus::kInvalidInput;
  Phase phase_ = Phase::kReaching;
  JerkBrake<N> brake_;  // the fallback, then the brake to rest
  int64_t brake_ticks_ = 0;
};

}  // namespace helix::runtime
