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
// where that brake ends. Every brake here is the synchronised one (all joints at rest at the
// same instant, JerkBrake::plan_synchronised), so the tip keeps its tangent while it stops; an
// unsynchronised brake leaves the path by the joints' different stopping distances, up to 1 cm
// at the seed's z = 0.29 wall. A step is taken only if that brake from the state it leads to
// keeps the tip on the allowed side of every wall (the QP sees a wall one step ahead only);
// the QP's wall rows are a velocity damper whose rate comes from the same brake's duration, so
// its steps mostly pass. When no step passes (an infeasible QP, a stall, the iteration budget,
// a step too fast toward a wall), the command follows the brake of the last accepted state,
// already checked, and the planner tries again the next tick; the verdict comes at rest.
// Real-time safe after construction.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "config/daemon_config.hpp"
#include "controller/commanded_state.hpp"
#include "controller/jerk_brake.hpp"
#include "controller/motion.hpp"
#include "controller/point_step_box.hpp"
#include "controller/request_validation.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/planners/tool_tip_controller.hpp"
#include "types/motion_types.hpp"

namespace helix::runtime {

enum class PointStepStatus : uint8_t { kRunning, kConverged, kFailed };

template <int N>
class PointMotion {
 public:
  PointMotion(const ArmModel<N>& model, const config::DaemonConfig& config)
      : model_(model), controller_(model, settings(config)), max_iterations_(config.point_max_iterations) {}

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
    braking_ = false;
    fallback_ticks_ = 0;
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
    }
    if (within_tolerance()) return begin_brake(t, q_next);
    JointVector<N> up, down;
    travel(t, up, down);
    const StepBox<N> box = jerk_limited_step_box<N>(t.q, t.dq, t.state.ddq, up, down, t.limits.q_min_rad,
                                                    t.limits.q_max_rad, limits, t.dt);
    // The fallback follows the synchronised brake from this state, which was checked clear of
    // the walls when the state was accepted; while the planner finds no step it stays on that
    // one brake rather than re-planning from a state the brake only passes near.
    if (!braking_ || static_cast<double>(fallback_ticks_) * t.dt >= brake_.duration_s()) {
      brake_.plan_synchronised(t.state, t.otg, t.limits.q_min_rad, t.limits.q_max_rad);
      fallback_ticks_ = 0;
    }
    const double brake_left_s = brake_.duration_s() - static_cast<double>(fallback_ticks_) * t.dt;
    controller_.settings().wall_approach_fraction = wall_approach_fraction(brake_left_s, t.dt);
    // Not clipped to the box: the brake is inside the velocity, acceleration and jerk limits by
    // itself, and the box's travel shares (each joint's own shortest brake) would cut the
    // stretched joints' steps and take the tip off the path that was checked.
    const JointVector<N> fallback = (brake_.q_at(static_cast<double>(fallback_ticks_ + 1) * t.dt) - t.q)
                                        .cwiseMax(t.limits.q_min_rad - t.q)
                                        .cwiseMin(t.limits.q_max_rad - t.q);
    tip_before_ = controller_.state().tip;
    const double wall_before_m = controller_.state().min_wall_distance;
    status = controller_.step(box.lower, box.upper, fallback);
    bool stepped = status == ReachStatus::kRunning || status == ReachStatus::kConverged;
    if (stepped) stepped = clear_step(t, fallback, q_next);
    last_tip_step_m_ = (controller_.state().tip - tip_before_).norm();
    wall_approach_m_ = std::isfinite(wall_before_m) ? wall_before_m - controller_.state().min_wall_distance : 0.0;
    if (stepped) {
      braking_ = false;
      return PointStepStatus::kRunning;
    }
    switch (status) {
      case ReachStatus::kStalled:
      case ReachStatus::kJointLimit:
      case ReachStatus::kMaxIterations:
        // The exact goal is not reachable, but the tolerance was: that is success.
        if (within_tolerance()) return begin_brake(t, q_next);
        break;
      default:
        break;
    }
    // No step in the box that the brake can still stop from (an infeasible QP at a wall, a
    // stall, every step heading into a wall too fast): brake this tick, jerk-limited, and try
    // again the next; the verdict comes at rest.
    if (brake_left_s > 0.0) {
      q_next = t.q + fallback;
      controller_.resync(q_next);
      braking_ = true;
      ++fallback_ticks_;
      return PointStepStatus::kRunning;
    }
    q_next = t.q;
    return fail(status == ReachStatus::kRunning || status == ReachStatus::kConverged ? ReachStatus::kStalled : status,
                reason);
  }

  double distance_to_goal_m() const { return controller_.state().distance_to_goal; }

 private:
  enum class Phase : uint8_t { kReaching, kArriving };

  static ToolTipSettings settings(const config::DaemonConfig& config) {
    ToolTipSettings s;
    s.max_iterations = config.point_max_iterations;
    s.line_search_on_objective = true;  // the per-tick box makes the seed's tip-only rule stall
    s.wall_clearance_m = kWallClearanceM;
    return s;
  }

  bool within_tolerance() const {
    const ReachState<N>& st = controller_.state();
    if (st.distance_to_goal > position_tolerance_m_) return false;
    return !controller_.settings().keep_axis || st.axis_change <= controller_.settings().axis_tolerance;
  }

  PointStepStatus begin_brake(const MotionTick<N>& t, JointVector<N>& q_next) {
    phase_ = Phase::kArriving;
    brake_.plan_synchronised(t.state, t.otg, t.limits.q_min_rad, t.limits.q_max_rad);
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

  // The planner's step, or the nearest point toward it from the fallback (halving), whose
  // synchronised brake stays on the allowed side of every wall; false when none of a few is.
  bool clear_step(const MotionTick<N>& t, const JointVector<N>& fallback, JointVector<N>& q_next) {
    const JointVector<N> planned = controller_.state().q - t.q;
    double alpha = 1.0;
    for (int k = 0; k < kClearTries; ++k, alpha *= 0.5) {
      q_next = t.q + fallback + alpha * (planned - fallback);
      if (brake_stays_clear(t, q_next)) {
        if (k > 0) controller_.resync(q_next);
        return true;
      }
    }
    controller_.resync(t.q);
    return false;
  }

  // Whether the synchronised brake from the state the stream is in after commanding q_next keeps
  // the tool tip on the allowed side of every wall (sampled along the brake; the tip approaches
  // a wall monotonically while the joints brake, so the end is where it comes closest).
  bool brake_stays_clear(const MotionTick<N>& t, const JointVector<N>& q_next) {
    if (wall_count_ == 0) return true;
    const JointVector<N> dq_next = (q_next - t.q) / t.dt;
    const JointVector<N> ddq_next = (dq_next - t.dq) / t.dt;
    check_brake_.plan_synchronised(commanded_state<N>(q_next, dq_next, ddq_next, t.dt), t.otg, t.limits.q_min_rad,
                                   t.limits.q_max_rad);
    const double T = check_brake_.duration_s();
    for (int k = 1; k <= kBrakeSamples; ++k) {
      const JointVector<N> q = check_brake_.q_at(T * static_cast<double>(k) / kBrakeSamples);
      const Vec3 tip = fk(model_, q).template topRightCorner<3, 1>();
      for (int w = 0; w < controller_.wall_count(); ++w) {
        if (controller_.wall_normal(w).dot(tip) < controller_.wall_offset(w)) return false;
      }
    }
    return true;
  }

  // The QP's wall damper from the synchronised brake's duration T: the tip approaching at a per
  // tick stops within about a T / (2 dt), so the next tick's approach is kept below the distance
  // left after it times 2 dt / T (a <= (d - a) 2 dt / T).
  double wall_approach_fraction(double brake_s, double dt) const {
    if (!(brake_s > 0.0)) return 1.0;
    const double r = 2.0 * dt / brake_s;
    return std::min(1.0, r / (1.0 + r));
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

  // Candidates toward the planner's step tried per tick, and points along a brake checked.
  static constexpr int kClearTries = 4;
  static constexpr int kBrakeSamples = 8;
  // The QP plans 0.1 mm off every wall: a braking tip leaves the line it was planned along by
  // its path's curvature (micrometres over a brake), and this is the room for that.
  static constexpr double kWallClearanceM = 1e-4;
  ArmModel<N> model_;
  JerkBrake<N> check_brake_;
  bool braking_ = false;  // the last command was a fallback step of brake_
  int64_t fallback_ticks_ = 0;
  ToolTipController<N, kMaxWalls> controller_;
  double position_tolerance_m_ = ToolTipSettings{}.position_tolerance_m;
  double last_tip_step_m_ = 0.0;
  double wall_approach_m_ = 0.0;  // last tick's decrease of the distance to the nearest wall
  Vec3 tip_before_ = Vec3::Zero();
  int max_iterations_;
  std::array<VirtualWall, kMaxWalls> walls_{};
  int wall_count_ = 0;
  ReachStatus start_status_ = ReachStatus::kInvalidInput;
  Phase phase_ = Phase::kReaching;
  JerkBrake<N> brake_;  // the fallback, then the brake to rest
  int64_t brake_ticks_ = 0;
};

}  // namespace helix::runtime
