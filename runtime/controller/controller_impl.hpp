// Controller<N> member definitions; included by the .cpp files that instantiate N = 1 ... 8.
#pragma once

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <chrono>
#include <thread>

#include "controller/controller.hpp"
#include "helix/input_error.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/reach.hpp"

namespace helix::runtime {

namespace detail {

// Relative reserve between the generators' limits and the enforcer's: a sampled trajectory at
// exactly a limit computes its second and third backward differences to a few 1e-10 of it
// (positions near 3 rad at 1 kHz).
inline constexpr double kRoundingReserve = 1e-6;

template <int N>
OtgLimits<N> generator_limits(const ArmModel<N>& model, const config::DaemonConfig& config, const JointLimits<N>& l) {
  const PlanningLimits<N> p = planning_limits(model);
  OtgLimits<N> out;
  out.v_max = (p.v_max_rad_s * config.velocity_fraction).cwiseMin(l.v_max_rad_s);
  const bool model_acceleration = config.use_acceleration_limits && p.a_max_rad_s2.has_value();
  out.a_max = model_acceleration ? JointVector<N>(*p.a_max_rad_s2 * config.acceleration_fraction)
                                 : JointVector<N>::Constant(config.move_acceleration_rad_s2);
  if (l.a_max_rad_s2) out.a_max = out.a_max.cwiseMin(*l.a_max_rad_s2);
  // Without a jerk limit in the model: the acceleration reached in 10 ms.
  out.j_max = p.j_max_rad_s3 ? *p.j_max_rad_s3 : JointVector<N>(out.a_max / 0.01);
  if (l.j_max_rad_s3) out.j_max = out.j_max.cwiseMin(*l.j_max_rad_s3);
  out.v_max *= 1.0 - kRoundingReserve;
  out.a_max *= 1.0 - kRoundingReserve;
  out.j_max *= 1.0 - kRoundingReserve;
  return out;
}

// Franka's checks with the model's published limits (what the arm itself checks); a model
// without acceleration or jerk limits is checked against the generators' own.
template <int N>
FrankaSignalCheck<N> make_signal_check(const ArmModel<N>& model, const OtgLimits<N>& otg, double dt) {
  return FrankaSignalCheck<N>(model.v_max_rad_s, model.a_max_rad_s2 ? *model.a_max_rad_s2 : otg.a_max,
                              model.j_max_rad_s3 ? *model.j_max_rad_s3 : otg.j_max, dt);
}

template <int N>
ArmModel<N> inside_margin(ArmModel<N> model, double margin_rad) {
  model.q_min_rad.array() += margin_rad;
  model.q_max_rad.array() -= margin_rad;
  return model;
}

inline void copy_reason(Reason& out, const char* text) {
  std::snprintf(out.data(), out.size(), "%s", text);
}

}  // namespace detail

template <int N>
Controller<N>::Controller(const config::DaemonConfig& config, ArmBackend& backend, ControllerIo& io)
    : config_(config),
      backend_(backend),
      io_(io),
      model_(make_arm_model<N>(config.robot, config.tool)),
      model_inside_margin_(detail::inside_margin(model_, config.position_margin_rad)),
      enforcer_(JointLimits<N>::from_model(model_, config.position_margin_rad, config.velocity_fraction,
                                           config.use_acceleration_limits, config.acceleration_fraction),
                1.0 / config.rate_hz),
      dt_(1.0 / config.rate_hz),
      reach_m_(reach_radius_m(model_)),
      status_every_ticks_(std::max(1, static_cast<int>(std::lround(config.rate_hz / config.status_rate_hz)))),
      stale_limit_ticks_(std::max<int64_t>(1, std::llround(config.stale_state_timeout_s * config.rate_hz))),
      otg_limits_(detail::generator_limits(model_, config, enforcer_.limits())),
      signal_check_(detail::make_signal_check(model_, otg_limits_, dt_)),
      cartesian_limits_(CartesianLimits::franka()),
      linear_planning_(config.rate_hz) {
  if (backend.joint_count() != N) {
    throw InputError(config.source, 0, "backend",
                     "the arm backend has " + std::to_string(backend.joint_count()) +
                         " joints, the robot model " + std::to_string(N));
  }
  q_meas_.setZero();
}

template <int N>
Controller<N>::~Controller() {
  // The worker may still be writing into trajectory_planning_.
  while (trajectory_planning_.busy() || linear_planning_.busy()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

template <int N>
int Controller<N>::update(const TickContext& context) {
  tick_.enforcer = EnforcerReport{};
  pending_fault_[0] = '\0';
  read_arm(context);
  if (initialised_) {
    // Every tick, with consecutive sequence numbers; the last good sample when the read failed.
    state_sample_.sequence = context.tick;
    state_sample_.time_s = context.time_s;
    io_.publish_joint_state(state_sample_);
  }
  if (pending_fault_[0] != '\0') enter_fault("%s", pending_fault_.data());
  if (Reason why{}; io_.transport_fault(why)) enter_fault("%s", why.data());
  if (initialised_ && fresh_state_) guard_tracking();
  if (context.counters != nullptr && context.counters->consecutive_overruns >= config_.max_consecutive_overruns) {
    enter_fault("%d consecutive overruns (limit %d)", context.counters->consecutive_overruns,
                config_.max_consecutive_overruns);
  }
  if (context.counters != nullptr) {
    // One long stall is one overrun: the arm went uncommanded for all of it all the same.
    const double gap_s = static_cast<double>(context.counters->consecutive_missed_periods) * context.period_s;
    if (gap_s >= config_.max_loop_gap_s) {
      enter_fault("the loop missed %lld periods (%.3f s, limit %.3f s): the arm went uncommanded",
                  static_cast<long long>(context.counters->consecutive_missed_periods), gap_s, config_.max_loop_gap_s);
    }
  }
  if (initialised_) {
    take_requests();

    const JointVector<N> q_desired = motion_step();
    JointVector<N> q_cmd, dq_cmd;
    tick_.enforcer = enforcer_.apply(q_desired, q_cmd, dq_cmd);
    if (tick_.enforcer.non_finite) enter_fault("non-finite value in the desired command");

    command_sample_.sequence = context.tick;
    command_sample_.time_s = context.time_s;
    command_sample_.joint_count = static_cast<uint8_t>(N);
    for (int i = 0; i < N; ++i) {
      command_sample_.q[static_cast<size_t>(i)] = q_cmd(i);
      command_sample_.dq[static_cast<size_t>(i)] = dq_cmd(i);
    }
    // While contact is lost nothing is sent: a driver that comes back (perhaps restarted at
    // another pose) holds where it is until this loop has its state and has resynced to it,
    // instead of running to a command computed for the old pose.
    if (!lost_contact_) {
      signal_check_.push(q_cmd);
      if (backend_.write_command(command_sample_) == BackendStatus::kError) {
        enter_fault("backend error: the arm refused the command");
      }
    }
    io_.publish_joint_command(command_sample_);
    check_completion();
  }
  if (context.tick % static_cast<uint64_t>(status_every_ticks_) == 0) publish_status(context);

  tick_.state = state_;
  tick_.active_request_id = active_request_id();
  tick_.active_kind = active_ ? active_->request.kind : RequestKind::kHold;
  return category();
}

template <int N>
void Controller<N>::read_arm(const TickContext& context) {
  JointStateSample sample;
  const BackendStatus status = backend_.read_state(context.time_s, sample);
  fresh_state_ = false;
  if (status == BackendStatus::kError) {
    set_reason(pending_fault_, "backend error: reading the joint state failed");
    lost_contact_ = true;
    return;
  }
  if (status == BackendStatus::kNoData) {
    ++stale_ticks_;
    if (stale_ticks_ > stale_limit_ticks_) {
      lost_contact_ = true;
      set_reason(pending_fault_, "no joint state from the arm for %.1f ms (limit %.1f ms)",
                  1e3 * static_cast<double>(stale_ticks_) * dt_, 1e3 * config_.stale_state_timeout_s);
    }
    return;
  }
  stale_ticks_ = 0;
  if (sample.joint_count != N) {
    set_reason(pending_fault_, "the arm sent %u joint values, the model has %d", static_cast<unsigned>(sample.joint_count), N);
    return;
  }
  for (int i = 0; i < N; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (!std::isfinite(sample.q[k]) || !std::isfinite(sample.dq[k])) {
      set_reason(pending_fault_, "non-finite measured %s[%d] from the arm", std::isfinite(sample.q[k]) ? "dq" : "q", i);
      return;
    }
  }
  state_sample_ = sample;
  for (int i = 0; i < N; ++i) q_meas_(i) = sample.q[static_cast<size_t>(i)];
  fresh_state_ = true;
  if (!initialised_) {
    restart_command_at(q_meas_);  // the first command is where the arm is
    signal_check_.begin_motion();
    initialised_ = true;
  }
}

template <int N>
void Controller<N>::guard_tracking() {
  int joint = 0;
  const double gap = (enforcer_.last_q() - q_meas_).cwiseAbs().maxCoeff(&joint);
  const bool too_far = gap > config_.tracking_error_limit_rad;
  if (state_ != ControllerState::kFault && too_far) {
    enter_fault("measured q%d is %.4g rad from the command (limit %.4g rad): not closed by a jump",
                joint + 1, gap, config_.tracking_error_limit_rad);
  }
  // After contact was lost the arm may be anywhere (a driver restarted at another pose), and a
  // faulted command must never pull it back: the command starts again from where the arm is.
  if (state_ == ControllerState::kFault && (lost_contact_ || too_far)) {
    restart_command_at(q_meas_);
    lost_contact_ = false;
  }
}

template <int N>
void Controller<N>::take_requests() {
  MotionRequest request;
  for (int i = 0; i < config_.max_requests_per_tick; ++i) {
    if (!io_.poll_request(request)) return;
    handle_request(request);
  }
}

template <int N>
void Controller<N>::handle_request(const MotionRequest& request) {
  Reason reason{};
  const JointLimits<N>& l = enforcer_.limits();
  if (!validate_request<N>(request, l.q_min_rad, l.q_max_rad, tip_position(enforcer_.last_q()), reach_m_, reason)) {
    reply(request.id, ReplyKind::kRejected, &reason);
    return;
  }
  if (request.kind == RequestKind::kRecover) {
    if (state_ == ControllerState::kFault && lost_contact_) {
      reply_text(request.id, ReplyKind::kRejected,
                 "no joint state from the arm since the fault (%s): recover once it answers", fault_reason_.data());
      return;
    }
    reply(request.id, ReplyKind::kAccepted);
    if (state_ == ControllerState::kFault) {
      state_ = ControllerState::kIdle;
      fault_reason_ = Reason{};
      stale_ticks_ = 0;
      // Whatever the fault, motion starts again from the arm's measured pose, at rest.
      restart_command_at(q_meas_);
      reply(request.id, ReplyKind::kCompleted);
    } else {
      reply_text(request.id, ReplyKind::kCompleted, "not in fault: nothing to recover");
    }
    return;
  }
  if (state_ == ControllerState::kFault) {
    reply_text(request.id, ReplyKind::kRejected, "controller in fault (%s): send recover first", fault_reason_.data());
    return;
  }
  if (active_) {
    Reason why{};
    set_reason(why, "%s by request %u (%s)",
               uses(request.kind, kBrakes) ? "stopped" : "preempted",
               static_cast<unsigned>(request.id), to_string(request.kind));
    finish_active(ReplyKind::kFailed, why.data(), /*superseded=*/true);
  }
  reply(request.id, ReplyKind::kAccepted);
  start_active(request);
}

template <int N>
void Controller<N>::start_active(const MotionRequest& request) {
  const JointVector<N>& q_now = enforcer_.last_q();
  switch (request.kind) {
    case RequestKind::kHold:
      // Holding at once: the reply says so; the brake to rest runs without an active request.
      state_ = ControllerState::kHolding;
      reply(request.id, ReplyKind::kCompleted);
      active_.reset();
      return;
    case RequestKind::kRecover:
      return;
    default:
      break;
  }
  Active& a = active_.emplace();
  a.request = request;
  a.q_goal = q_now;
  if (uses(request.kind, kUsesWaypoints) && request.trajectory->point_count == 0) {
    a.motion.template emplace<StopMove<N>>();  // an empty trajectory stops (as ros2_control's)
  } else {
    const MotionSetup<N> setup{model_inside_margin_, config_, q_now, cartesian_limits_, linear_planning_,
                               trajectory_planning_, trajectory_points_, io_};
    begin_motion<N>(a.motion, request, setup);
  }
  a.request.trajectory = nullptr;  // the io's storage is only valid until its next poll_request
  const bool stops = std::holds_alternative<StopMove<N>>(a.motion);
  state_ = stops ? ControllerState::kHolding : ControllerState::kMoving;
}

template <int N>
OtgState<N> Controller<N>::commanded_state() const {
  return runtime::commanded_state<N>(enforcer_.last_q(), enforcer_.last_dq(), enforcer_.last_ddq(), dt_);
}

template <int N>
void Controller<N>::restart_command_at(const JointVector<N>& q) {
  enforcer_.reset(q);
  signal_check_.reset(q);
  rest_.hold(q);
  rest_ticks_ = 0;
}

template <int N>
void Controller<N>::brake_to_rest() {
  rest_.plan(commanded_state(), otg_limits_);
  rest_ticks_ = 0;
}

template <int N>
MotionTick<N> Controller<N>::motion_tick() const {
  return {enforcer_.last_q(), enforcer_.last_dq(), state_now_, otg_limits_, q_meas_, enforcer_.limits(), dt_};
}

template <int N>
JointVector<N> Controller<N>::motion_step() {
  state_now_ = commanded_state();
  const MotionTick<N> t = motion_tick();
  const auto to_rest = [&] { return rest_.q_at(static_cast<double>(++rest_ticks_) * dt_); };
  if (!active_) return to_rest();  // idle, holding, fault: to rest, stay
  Active& a = *active_;
  if (a.settling) return a.q_goal;
  JointVector<N> q_next;
  Reason why{};
  switch (step_motion(a.motion, t, q_next, why)) {
    case MotionStatus::kRunning:
      break;
    case MotionStatus::kArrived:
      a.q_goal = q_next;
      a.settling = true;
      a.note = why;
      break;
    case MotionStatus::kCompleted:  // at rest at q_next
      finish_active(ReplyKind::kCompleted, nullptr);
      rest_.hold(q_next);
      rest_ticks_ = 0;
      break;
    case MotionStatus::kFailed:
      finish_active(ReplyKind::kFailed, why.data());
      return to_rest();
  }
  return q_next;
}

template <int N>
void Controller<N>::check_completion() {
  if (!active_ || !active_->settling) return;
  Active& a = *active_;
  const double error = (q_meas_ - a.q_goal).cwiseAbs().maxCoeff();
  if (error <= config_.completion_tolerance_rad) {
    finish_active(ReplyKind::kCompleted, a.note[0] != '\0' ? a.note.data() : nullptr);
    return;
  }
  a.settle_s += dt_;
  if (a.settle_s > config_.settle_timeout_s) {
    Reason why{};
    set_reason(why, "the arm did not settle within %.3g s (joint error %.3g rad, tolerance %.3g rad)",
               config_.settle_timeout_s, error, config_.completion_tolerance_rad);
    finish_active(ReplyKind::kFailed, why.data());
  }
}

template <int N>
void Controller<N>::finish_active(ReplyKind kind, const char* reason_or_null, bool superseded) {
  if (!active_) return;
  Reason reason{};
  if (reason_or_null != nullptr) detail::copy_reason(reason, reason_or_null);
  reply(active_->request.id, kind, &reason, superseded);
  const bool was_stop = std::holds_alternative<StopMove<N>>(active_->motion);
  if (active_->settling) {
    rest_.hold(active_->q_goal);
    rest_ticks_ = 0;
  } else {
    brake_to_rest();
  }
  active_.reset();
  if (state_ == ControllerState::kMoving) state_ = ControllerState::kIdle;
  if (was_stop && state_ != ControllerState::kFault) state_ = ControllerState::kHolding;
}

template <int N>
void Controller<N>::enter_fault(const char* format, ...) {
  if (state_ == ControllerState::kFault) return;  // the first reason is the one that matters
  va_list args;
  va_start(args, format);
  std::vsnprintf(fault_reason_.data(), fault_reason_.size(), format, args);
  va_end(args);
  if (active_) {
    Reason why{};
    set_reason(why, "fault: %s", fault_reason_.data());
    reply(active_->request.id, ReplyKind::kFailed, &why);
    active_.reset();
    brake_to_rest();  // jerk-limited, where the arm still answers; nothing is sent where it does not
  }
  state_ = ControllerState::kFault;
}

template <int N>
void Controller<N>::reply(uint32_t id, ReplyKind kind, const Reason* reason, bool superseded) {
  MotionReply r;
  r.request_id = id;
  r.kind = kind;
  r.superseded = superseded;
  if (reason != nullptr) r.reason = *reason;
  io_.publish_reply(r);
}

template <int N>
void Controller<N>::reply_text(uint32_t id, ReplyKind kind, const char* format, ...) {
  MotionReply r;
  r.request_id = id;
  r.kind = kind;
  va_list args;
  va_start(args, format);
  std::vsnprintf(r.reason.data(), r.reason.size(), format, args);
  va_end(args);
  io_.publish_reply(r);
}

template <int N>
Vec3 Controller<N>::tip_position(const JointVector<N>& q) const {
  return fk(model_, q).template topRightCorner<3, 1>();
}

template <int N>
double Controller<N>::distance_to_go() const {
  if (!active_) return 0.0;
  if (active_->settling) return (active_->q_goal - q_meas_).norm();
  return motion_distance_to_go(active_->motion, q_meas_, enforcer_.last_dq());
}

template <int N>
void Controller<N>::publish_status(const TickContext& context) {
  status_.sequence = status_sequence_++;
  status_.time_s = context.time_s;
  status_.state = state_;
  status_.active_request_id = active_request_id();
  status_.distance_to_go = distance_to_go();
  status_.fault_reason = fault_reason_;
  status_.enforcer_cuts = enforcer_.cuts();
  status_.signal_violations = static_cast<uint64_t>(signal_check_.counts().total());
  if (context.counters != nullptr) status_.loop = context.counters->statistics();
  io_.publish_status(status_);
}

template <int N>
int Controller<N>::category() const {
  if (state_ == ControllerState::kFault) return kCategoryFault;
  if (!active_) return kCategoryIdle;
  return tick_category(active_->request.kind);
}

}  // namespace helix::runtime
