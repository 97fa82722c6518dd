#include "backend/simulated_arm.hpp"

#include <cmath>

#include "helix/input_error.hpp"

namespace helix::runtime {

SimulatedArm::SimulatedArm(const std::vector<double>& q_initial_rad, double lag_time_constant_s)
    : joint_count_(static_cast<int>(q_initial_rad.size())), tau_s_(lag_time_constant_s) {
  if (joint_count_ < 1 || joint_count_ > kMaxJoints) {
    throw InputError("", 0, "simulated_arm", "joint count must be 1.." + std::to_string(kMaxJoints));
  }
  for (int i = 0; i < joint_count_; ++i) {
    q_[static_cast<size_t>(i)] = q_initial_rad[static_cast<size_t>(i)];
    q_cmd_[static_cast<size_t>(i)] = q_initial_rad[static_cast<size_t>(i)];
  }
}

BackendStatus SimulatedArm::read_state(double time_s, JointStateSample& state) {
  const double dt = started_ ? time_s - last_time_s_ : 0.0;
  started_ = true;
  last_time_s_ = time_s;
  if (dt > 0.0) {
    // Exact solution of tau dq/dt = q_cmd - q with q_cmd constant over the interval.
    const double blend = tau_s_ > 0.0 ? 1.0 - std::exp(-dt / tau_s_) : 1.0;
    for (int i = 0; i < joint_count_; ++i) {
      const size_t k = static_cast<size_t>(i);
      const double step = blend * (q_cmd_[k] - q_[k]);
      q_[k] += step;
      dq_[k] = step / dt;
    }
  }
  state.sequence = sequence_++;
  state.time_s = time_s;
  state.joint_count = static_cast<uint8_t>(joint_count_);
  state.q = q_;
  state.dq = dq_;
  return BackendStatus::kOk;
}

BackendStatus SimulatedArm::write_command(const JointCommandSample& command) {
  if (command.joint_count != joint_count_) return BackendStatus::kError;
  for (int i = 0; i < joint_count_; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (!std::isfinite(command.q[k])) return BackendStatus::kError;
    q_cmd_[k] = command.q[k];
  }
  return BackendStatus::kOk;
}

}  // namespace helix::runtime
