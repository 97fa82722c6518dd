// The arm inside the daemon: the measured position follows the command with a first-order
// lag (time constant tau; 0 = perfect tracking), exactly integrated over the time between two
// reads, so runs on the simulated clock are reproducible to the bit. Real-time safe.
#pragma once

#include <vector>

#include "backend/arm_backend.hpp"

namespace helix::runtime {

class SimulatedArm : public ArmBackend {
 public:
  SimulatedArm(const std::vector<double>& q_initial_rad, double lag_time_constant_s);

  int joint_count() const override { return joint_count_; }
  BackendStatus read_state(double time_s, JointStateSample& state) override;
  BackendStatus write_command(const JointCommandSample& command) override;

 private:
  int joint_count_;
  double tau_s_;
  bool started_ = false;
  double last_time_s_ = 0.0;
  uint64_t sequence_ = 0;
  std::array<double, kMaxJoints> q_{};
  std::array<double, kMaxJoints> dq_{};
  std::array<double, kMaxJoints> q_cmd_{};
};

}  // namespace helix::runtime
