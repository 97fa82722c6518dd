// move_point: the tool tip toward p_goal by one chapter 3 QP step per tick (seed 3.6-3.9,
// planners' ToolTipController), with the per-tick velocity and acceleration limits as the QP's
// box bounds, keep_axis and walls as requested. The controller runs on the arm with the
// enforcer's position band, and its box holds the enforcer's velocity and acceleration limits
// around the last COMMANDED step, so its iterates are commands the enforcer passes unchanged;
// should the enforcer change one anyway, the planner continues from the command (resync).
// Walls ahead are braked for like the goal: the QP sees a wall one step ahead only.
//
// The approach decelerates: the QP's step is the whole remaining error, so without more it
// would cruise into the 3 mm tolerance sphere and stop dead in one tick. Here each joint's
// per-tick bound is also the speed from which it can still stop (at the planning acceleration)
// within its share of the remaining path, and the planner is asked for the exact goal
// (tolerance 0): this class declares convergence itself, once the tip is within the tolerance
// (and the axis, with keep_axis) AND the last step is slow enough to stop in one tick.
// Real-time safe after construction.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>

#include "config/daemon_config.hpp"
#include "controller/motion_types.hpp"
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
  }

  // One QP step within dq_lower <= dq <= dq_upper (per tick, rad: the velocity limits, the
  // acceleration limits around the last commanded step, the position limits), further limited
  // so that every joint can still brake at brake_dt2 (planning deceleration times dt^2) within
  // its share of the remaining path. q and step_prev are the last COMMAND and its step
  // (velocity times dt): the planner continues from what was sent, not from its own iterate.
  // ramp_dt2 is the acceleration bound of the box (times dt^2). When the box holds no step the
  // planner accepts (an infeasible QP, a stall, the iteration budget), the command brakes along
  // its previous direction, as a stop would; the verdict comes once it is at rest.
  PointStepStatus step(const JointVector<N>& q, const JointVector<N>& step_prev, const JointVector<N>& ramp_dt2,
                       const JointVector<N>& brake_dt2, JointVector<N> dq_lower, JointVector<N> dq_upper,
                       JointVector<N>& q_next, Reason& reason) {
    ReachStatus status = start_status_;
    const double ratio = (step_prev.cwiseAbs().array() / ramp_dt2.array()).maxCoeff();
    JointVector<N> fallback = ratio > 1.0 ? JointVector<N>(step_prev * (1.0 - 1.0 / ratio)) : JointVector<N>::Zero();
    fallback = fallback.cwiseMax(dq_lower).cwiseMin(dq_upper);
    const bool moving = ratio > 1.0;
    if (status == ReachStatus::kRunning) {
      if ((controller_.state().q.array() != q.array()).any()) {
        controller_.resync(q);
        ++resyncs_;
      }
      limit_for_braking(step_prev, brake_dt2, dq_lower, dq_upper);
      tip_before_ = controller_.state().tip;
      const double wall_before_m = controller_.state().min_wall_distance;
      status = controller_.step(dq_lower, dq_upper, fallback);
      last_tip_step_m_ = (controller_.state().tip - tip_before_).norm();
      wall_approach_m_ = std::isfinite(wall_before_m) ? wall_before_m - controller_.state().min_wall_distance : 0.0;
    }
    start_status_ = ReachStatus::kRunning;
    if (status == ReachStatus::kInvalidInput || status == ReachStatus::kStartViolatesWall) {
      q_next = q;
    } else if (status == ReachStatus::kRunning || status == ReachStatus::kConverged) {
      q_next = controller_.state().q;
    } else if (moving) {
      // No step in the box: brake, and decide at rest.
      q_next = q + fallback;
      ++braking_ticks_;
      return PointStepStatus::kRunning;
    } else {
      q_next = q;
    }
    const bool stoppable = ((q_next - q).cwiseAbs().array() <= brake_dt2.array() * (1.0 + 1e-9)).all();
    switch (status) {
      case ReachStatus::kRunning:
      case ReachStatus::kConverged:
        return within_tolerance() && stoppable ? PointStepStatus::kConverged : PointStepStatus::kRunning;
      case ReachStatus::kStalled:
      case ReachStatus::kJointLimit:
      case ReachStatus::kMaxIterations:
        // The exact goal is not reachable, but the tolerance was: that is success.
        if (within_tolerance()) return PointStepStatus::kConverged;
        [[fallthrough]];
      default: {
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
    }
  }

  // Ticks braked because the box held no acceptable step, and re-synchronisations to a
  // command the enforcer changed: both 0 in normal operation.
  int braking_ticks() const { return braking_ticks_; }
  int resyncs() const { return resyncs_; }

  double distance_to_goal_m() const { return controller_.state().distance_to_goal; }

 private:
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

  // Joint i moving |step_prev_i| a tick while the tip moves last_tip_step_m_ has about
  // |step_prev_i| * (distance / last_tip_step_m_) still to go; from speed v it stops within
  // v^2 / (2 a), so its step is kept below sqrt(2 a dt^2 travel) (one tick of acceleration at
  // least, so it can always move). A straight-line estimate: the 2x between the planning and
  // the enforcer's acceleration covers the path's curvature.
  void limit_for_braking(const JointVector<N>& step_prev, const JointVector<N>& a_dt2, JointVector<N>& lower,
                         JointVector<N>& upper) const {
    if (!(last_tip_step_m_ > 1e-12)) return;  // not moving (yet): the acceleration ramp governs
    double ticks_to_go = controller_.state().distance_to_goal / last_tip_step_m_;
    // A wall ahead is a place to stop at too: the QP sees it one step ahead only, and a joint
    // cannot stop within a tick, so the approach brakes for the nearest wall as for the goal.
    if (wall_approach_m_ > 1e-12 && std::isfinite(controller_.state().min_wall_distance)) {
      ticks_to_go = std::min(ticks_to_go, std::max(0.0, controller_.state().min_wall_distance) / wall_approach_m_);
    }
    for (int i = 0; i < N; ++i) {
      const double travel = std::abs(step_prev(i)) * ticks_to_go;
      const double bound = std::max(std::sqrt(2.0 * a_dt2(i) * travel), a_dt2(i));
      // Inside the box: a joint that must brake harder than the box allows brakes at its edge.
      const double new_lower = std::clamp(-bound, lower(i), upper(i));
      upper(i) = std::clamp(bound, lower(i), upper(i));
      lower(i) = new_lower;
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
};

}  // namespace helix::runtime
