// The controller: one update() per loop tick. It reads the arm, takes requests, generates the
// motion of the active request, sends it through the limit enforcer (the only way to the
// backend) and publishes state, command, replies and status.
//
// States: idle (at rest, no request), moving (move_joints / move_pose / move_point /
// execute_trajectory / move_linear active),
// holding (after stop or hold), fault (backend error, stale state, N consecutive overruns or
// a non-finite value anywhere: the arm is braked to rest and held, and the reason kept until
// recover).
//
// Every motion begins from the commanded state (controller/commanded_state.hpp): a move taken
// over mid-motion continues the command's position, velocity and acceleration. Whatever is not
// a motion (hold, a failed or preempted motion without a successor, a fault while the arm still
// answers) brakes to rest jerk-limited (controller/jerk_brake.hpp). A FrankaSignalCheck watches
// the command stream as sent, with the model's published limits: signal_violations in the
// status, 0 in normal operation.
//
// Lifecycle: the constructor is set-up (builds the model, the solvers and their workspaces;
// may throw InputError); update() is real-time safe: fixed-size Eigen, no allocation, no lock,
// no I/O, at most one IK or QP iteration per tick.
#pragma once

#include <optional>

#include "backend/arm_backend.hpp"
#include "config/daemon_config.hpp"
#include "controller/controller_io.hpp"
#include "controller/limit_enforcer.hpp"
#include "controller/motion_variant.hpp"
#include "controller/request_validation.hpp"
#include "controller/commanded_state.hpp"
#include "controller/jerk_brake.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/planners/franka_signal_check.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"
#include "loop/fixed_rate_loop.hpp"
#include "types/motion_types.hpp"

namespace helix::runtime {

// What one tick did, for the log and the tests.
struct ControllerTick {
  ControllerState state = ControllerState::kIdle;
  uint32_t active_request_id = 0;
  RequestKind active_kind = RequestKind::kHold;
  EnforcerReport enforcer;
};

template <int N>
class Controller {
 public:
  Controller(const config::DaemonConfig& config, ArmBackend& backend, ControllerIo& io);
  ~Controller();  // waits for a trajectory or line still being planned off the loop
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // One tick; real-time safe. Returns the compute-time category.
  int update(const TickContext& context);

  ControllerState state() const { return state_; }
  const Reason& fault_reason() const { return fault_reason_; }
  uint32_t active_request_id() const { return active_ ? active_->request.id : 0; }
  const JointVector<N>& measured_q() const { return q_meas_; }
  const JointVector<N>& commanded_q() const { return enforcer_.last_q(); }
  // The state the next motion begins from (commanded_state.hpp).
  OtgState<N> commanded_state() const;
  // What the generators plan with: the model's limits less its margins, with the daemon's
  // fractions, a little inside the enforcer's (its rounding tolerance).
  const OtgLimits<N>& generator_limits() const { return otg_limits_; }
  const LimitEnforcer<N>& enforcer() const { return enforcer_; }
  const ArmModel<N>& model() const { return model_; }
  const JointLimits<N>& limits() const { return enforcer_.limits(); }
  const ControllerTick& last_tick() const { return tick_; }

 private:
  struct Active {
    MotionRequest request;
    Motion<N> motion;         // begun in place (start_active)
    bool settling = false;    // the command reached the goal: waiting for the arm
    JointVector<N> q_goal;    // while settling
    double settle_s = 0.0;    // time spent settling
    Reason note{};            // the motion's note for the completion reply (may be empty)
  };

  void read_arm(const TickContext& context);  // a problem goes to pending_fault_
  // The command against the measured q: a gap beyond tracking_error_limit_rad faults, and in
  // fault the command is set to the measured q after lost contact or such a gap.
  void guard_tracking();
  void take_requests();
  void handle_request(const MotionRequest& request);
  void start_active(const MotionRequest& request);
  JointVector<N> motion_step();
  MotionTick<N> motion_tick() const;
  void check_completion();
  void publish_status(const TickContext& context);
  // The command restarts at rest at q (start-up, recover, after lost contact).
  void restart_command_at(const JointVector<N>& q);
  void brake_to_rest();  // from the commanded state

  [[gnu::format(printf, 2, 3)]] void enter_fault(const char* format, ...);
  void reply(uint32_t id, ReplyKind kind, const Reason* reason = nullptr, bool superseded = false);
  [[gnu::format(printf, 4, 5)]] void reply_text(uint32_t id, ReplyKind kind, const char* format, ...);
  // superseded: a later request took over (MotionReply::superseded).
  void finish_active(ReplyKind kind, const char* reason_or_null, bool superseded = false);
  Vec3 tip_position(const JointVector<N>& q) const;
  double distance_to_go() const;
  int category() const;

  const config::DaemonConfig& config_;
  ArmBackend& backend_;
  ControllerIo& io_;
  ArmModel<N> model_;
  ArmModel<N> model_inside_margin_;  // the same arm with the enforcer's position band: what IK and QP see
  LimitEnforcer<N> enforcer_;
  double dt_;
  double reach_m_;  // the tool origin is never farther from the base (any q): goals beyond are refused
  int status_every_ticks_;
  int64_t stale_limit_ticks_;
  OtgLimits<N> otg_limits_;
  OtgState<N> state_now_;    // this tick's commanded state (motion_step)
  JerkBrake<N> rest_;        // what the command does without an active motion
  int64_t rest_ticks_ = 0;   // ticks into rest_
  FrankaSignalCheck<N> signal_check_;
  TrajectoryPayload trajectory_points_{};     // the execute_trajectory request's waypoints
  TrajectoryPlanning<N> trajectory_planning_;  // its plan, made off the loop
  CartesianLimits cartesian_limits_;           // move_linear's
  LinearPlanning<N> linear_planning_;          // move_linear's joint stream, made off the loop

  ControllerState state_ = ControllerState::kIdle;
  Reason fault_reason_{};
  Reason pending_fault_{};  // found while reading the arm, raised after the state is published
  std::optional<Active> active_;
  bool initialised_ = false;
  int64_t stale_ticks_ = 0;
  bool fresh_state_ = false;   // this tick's read gave a new sample
  bool lost_contact_ = false;  // stale beyond the limit or a backend error, not yet resynced: no command sent
  JointStateSample state_sample_{};
  JointCommandSample command_sample_{};
  ControllerStatus status_{};
  JointVector<N> q_meas_;
  ControllerTick tick_;
  uint64_t status_sequence_ = 0;
};

// One translation unit per joint count (controller_1.cpp ... controller_8.cpp), so they build
// in parallel.
extern template class Controller<1>;
extern template class Controller<2>;
extern template class Controller<3>;
extern template class Controller<4>;
extern template class Controller<5>;
extern template class Controller<6>;
extern template class Controller<7>;
extern template class Controller<8>;

}  // namespace helix::runtime
