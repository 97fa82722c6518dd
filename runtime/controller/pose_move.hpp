// move_pose: IK to the target pose, one iteration a tick while the command brakes to rest
// jerk-limited (jerk_brake.hpp, if it was moving), then a joint move (the jerk-limited
// generator) to the solution from the commanded state, starting on the tick IK converges (the
// first one with the closed-form solution).
#pragma once

#include <cstdint>
#include <optional>

#include "config/daemon_config.hpp"
#include "controller/jerk_brake.hpp"
#include "controller/joint_move.hpp"
#include "controller/motion.hpp"
#include "controller/request_validation.hpp"
#include "helix/planners/ik_solver.hpp"
#include "types/motion_names.hpp"

namespace helix::runtime {

template <int N>
class PoseMove {
 public:
  static constexpr RequestKind kKind = RequestKind::kMovePose;

  // IK stays inside the set-up's model: the arm with the enforcer's position band.
  PoseMove(const MotionRequest& request, const MotionSetup<N>& setup)
      : method_(request.ik_method),
        speed_scale_(request.speed_scale),
        solver_(make_solver(method_, setup.model, setup.config)) {
    Mat4 T_sd;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) T_sd(r, c) = request.T_target[static_cast<size_t>(4 * r + c)];
    }
    ik_init(solver_, T_sd, setup.q_now);
  }

  MotionStatus step(const MotionTick<N>& t, JointVector<N>& q_next, Reason& why) {
    if (joint_) return joint_->step(t, q_next, why);
    if (brake_ticks_ == 0) brake_.plan(t.state, t.otg);
    const IkStatus status = ik_step(solver_);
    const IkResult<N>& result = ik_result(solver_);
    if (status == IkStatus::kConverged) {
      const bool inside = (result.q.array() >= t.limits.q_min_rad.array()).all() &&
                          (result.q.array() <= t.limits.q_max_rad.array()).all();
      if (!inside) {
        set_reason(why, "IK (%s) converged in %d iterations to a q outside the limits minus the margin",
                   to_string(method_), result.iterations);
        return MotionStatus::kFailed;
      }
      joint_.emplace(result.q, speed_scale_);
      return joint_->step(t, q_next, why);
    }
    if (status != IkStatus::kRunning) {
      set_reason(why, "IK (%s) %s after %d iterations (position error %.3g m, rotation error %.3g rad)",
                 to_string(method_), to_string(status), result.iterations, result.position_error_m,
                 result.orientation_error_rad);
      return MotionStatus::kFailed;
    }
    ++brake_ticks_;
    q_next = brake_.q_at(static_cast<double>(brake_ticks_) * t.dt);  // stay put while solving
    return MotionStatus::kRunning;
  }

  double distance_to_go(const JointVector<N>& q_meas, const JointVector<N>& dq_cmd) const {
    return joint_ ? joint_->distance_to_go(q_meas, dq_cmd) : dq_cmd.norm();
  }

 private:
  // ik_max_iterations caps every method (one iteration a tick: it bounds how long a move_pose
  // may solve).
  static IkSolver<N> make_solver(IkMethod method, const ArmModel<N>& model, const config::DaemonConfig& config) {
    IkOptions options = method == IkMethod::kTranspose ? IkTranspose<N>::default_options() : IkOptions{};
    options.max_iterations = config.ik_max_iterations;
    switch (method) {
      case IkMethod::kNewton: return IkSolver<N>(std::in_place_type<IkNewton<N>>, model, options);
      case IkMethod::kTranspose: return IkSolver<N>(std::in_place_type<IkTranspose<N>>, model, options);
      case IkMethod::kRedundancy: return IkSolver<N>(std::in_place_type<IkRedundancy<N>>, model, options);
      case IkMethod::kDls: return IkSolver<N>(std::in_place_type<IkDls<N>>, model, options);
      case IkMethod::kBest: break;
    }
    IkBestOptions best;
    best.max_iterations = config.ik_max_iterations;
    return IkSolver<N>(std::in_place_type<IkBest<N>>, model, best);
  }

  IkMethod method_;
  double speed_scale_;
  IkSolver<N> solver_;
  JerkBrake<N> brake_;                 // while solving
  int64_t brake_ticks_ = 0;
  std::optional<JointMove<N>> joint_;  // once solved
};

}  // namespace helix::runtime
