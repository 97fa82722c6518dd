// move_point: the tool tip toward p_goal by one chapter 3 QP step per tick (seed 3.6-3.9,
// planners' ToolTipController), with the per-tick velocity and acceleration limits as the QP's
// box bounds, keep_axis and walls as requested. The controller runs on the arm with the
// enforcer's position band, so its iterates are commands the enforcer passes unchanged.
// Real-time safe after construction.
#pragma once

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
    wall_count_ = std::min<int>(request.wall_count, kMaxWalls);
    for (int k = 0; k < wall_count_; ++k) {
      const Wall& w = request.walls[static_cast<size_t>(k)];
      walls_[static_cast<size_t>(k)].normal = Vec3(w.normal[0], w.normal[1], w.normal[2]);
      walls_[static_cast<size_t>(k)].point_m = Vec3(w.point[0], w.point[1], w.point[2]);
    }
    const Vec3 goal(request.p_goal[0], request.p_goal[1], request.p_goal[2]);
    start_status_ = controller_.start(q, goal, std::span<const VirtualWall>(walls_.data(), static_cast<size_t>(wall_count_)));
  }

  // One QP step within dq_lower <= dq <= dq_upper; q_next is the new iterate.
  PointStepStatus step(const JointVector<N>& q, const JointVector<N>& dq_lower, const JointVector<N>& dq_upper,
                       JointVector<N>& q_next, Reason& reason) {
    ReachStatus status = start_status_;
    if (status == ReachStatus::kRunning) status = controller_.step(dq_lower, dq_upper);
    start_status_ = ReachStatus::kRunning;
    q_next = status == ReachStatus::kInvalidInput || status == ReachStatus::kStartViolatesWall ||
                     status == ReachStatus::kInfeasible
                 ? q
                 : controller_.state().q;
    switch (status) {
      case ReachStatus::kRunning: return PointStepStatus::kRunning;
      case ReachStatus::kConverged: return PointStepStatus::kConverged;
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
    return s;
  }

  ToolTipController<N, kMaxWalls> controller_;
  int max_iterations_;
  std::array<VirtualWall, kMaxWalls> walls_{};
  int wall_count_ = 0;
  ReachStatus start_status_ = ReachStatus::kInvalidInput;
};

}  // namespace helix::runtime
