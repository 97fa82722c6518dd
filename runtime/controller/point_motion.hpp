// move_point: the tool tip toward p_goal by one chapter 3 QP step per tick (seed 3.6-3.9,
// planners' ToolTipController), with the per-tick velocity and acceleration limits as the QP's
// box bounds, keep_axis and walls as requested. The controller runs on the arm with the
// enforcer's position band, so its iterates are commands the enforcer passes unchanged.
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
  static constexpr bool kAvailable = true;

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
  }

  // One QP step within dq_lower <= dq <= dq_upper (per tick, rad; they must admit dq = 0),
  // further limited so that every joint can still brake at a_dt2 (planning acceleration times
  // dt^2) within its share of the remaining path. step_prev is the last command's step
  // (velocity times dt). q_next is the new iterate.
  PointStepStatus step(const JointVector<N>& q, const JointVector<N>& step_prev, const JointVector<N>& a_dt2,
                       JointVector<N> dq_lower, JointVector<N> dq_upper, JointVector<N>& q_next, Reason& reason) {
    ReachStatus status = start_status_;
    if (status == ReachStatus::kRunning) {
      limit_for_braking(step_prev, a_dt2, dq_lower, dq_upper);
      tip_before_ = controller_.state().tip;
      status = controller_.step(dq_lower, dq_upper);
      last_tip_step_m_ = (controller_.state().tip - tip_before_).norm();
    }
    start_status_ = ReachStatus::kRunning;
    q_next = status == ReachStatus::kInvalidInput || status == ReachStatus::kStartViolatesWall ||
                     status == ReachStatus::kInfeasible
                 ? q
                 : controller_.state().q;
    const bool stoppable = ((q_next - q).cwiseAbs().array() <= a_dt2.array() * (1.0 + 1e-9)).all();
    switch (status) {
      case ReachStatus::kRunning:
        return within_tolerance() && stoppable ? PointStepStatus::kConverged : PointStepStatus::kRunning;
      case ReachStatus::kConverged: return PointStepStatus::kConverged;
      case ReachStatus::kStalled:
      case ReachStatus::kJointLimit:
      case ReachStatus::kMaxIterations:
        // The exact goal is not reachable, but the tolerance was: that is success.
        if (within_tolerance()) return PointStepStatus::kConverged;
        [[fallthrough]];
      default:
        set_reason(reason, "move_point: %s after %d QP steps (tip %.4g m from the goal)", to_string(status),
                   controller_.iterations(), controller_.state().distance_to_goal);
        return PointStepStatus::kFailed;
    }
  }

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
    const double ticks_to_go = controller_.state().distance_to_goal / last_tip_step_m_;
    for (int i = 0; i < N; ++i) {
      const double travel = std::abs(step_prev(i)) * ticks_to_go;
      const double bound = std::max(std::sqrt(2.0 * a_dt2(i) * travel), a_dt2(i));
      lower(i) = std::min(0.0, std::max(lower(i), -bound));
      upper(i) = std::max(0.0, std::min(upper(i), bound));
    }
  }

  ToolTipController<N, kMaxWalls> controller_;
  double position_tolerance_m_ = ToolTipSettings{}.position_tolerance_m;
  double last_tip_step_m_ = 0.0;
  Vec3 tip_before_ = Vec3::Zero();
  int max_iterations_;
  std::array<VirtualWall, kMaxWalls> walls_{};
  int wall_count_ = 0;
  ReachStatus start_status_ = ReachStatus::kInvalidInput;
};

}  // namespace helix::runtime
