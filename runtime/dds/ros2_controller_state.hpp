// helixd's joint trajectory controller state as ROS 2 sees it: control_msgs/msg/
// JointTrajectoryControllerState on the DDS topic "rt/<controller>/controller_state" (ROS 2's
// /<controller>/controller_state, what ros2_control's JointTrajectoryController publishes;
// ros2.controller_name), ROS 2's default QoS, at ros2.controller_state_rate_hz (default 50):
//   - reference: the command the loop sent on that tick (position and velocity), which is
//     helix's set point (helix commands its jerk-limited reference itself, with no feedback
//     controller between), and output, the same command;
//   - feedback: the measured position and velocity of that tick;
//   - error: reference - feedback;
//   - desired and actual (the message's deprecated names) repeat reference and feedback, for
//     tools that still read them; the multi-DOF fields are empty (helix has no such joints).
// header.stamp is the tick's hand-over on CLOCK_REALTIME. A due tick is published once both its
// state and its command have arrived (the loop sends them in that order; a tick whose command
// was dropped is published with the next command). Runs on the DDS thread only.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "control_msgs/msg/JointTrajectoryControllerState.h"
#include "dds/dds_participant.hpp"
#include "dds/ros2_joint_states.hpp"
#include "dds/ros2_publish_clock.hpp"
#include "types/motion_types.hpp"

namespace helix::dds {

// "rt/" + controller + "/controller_state".
std::string ros2_controller_state_topic(const std::string& controller_name);

class Ros2ControllerState {
 public:
  // Set-up: creates the writer; throws InputError. Under DDS Security without a grant for the
  // topic, writes nothing (writing() false).
  Ros2ControllerState(DdsParticipant& participant, const Ros2Settings& settings);
  ~Ros2ControllerState();
  Ros2ControllerState(const Ros2ControllerState&) = delete;
  Ros2ControllerState& operator=(const Ros2ControllerState&) = delete;

  // DDS thread, in the loop's order: a tick's state, then its command.
  void offer_state(const runtime::JointStateSample& state, uint64_t stamp_monotonic_ns);
  void offer_command(const runtime::JointCommandSample& command);

  // Any thread.
  bool writing() const { return writer_ != nullptr; }
  const std::string& topic() const { return topic_; }
  uint64_t written() const { return written_.load(std::memory_order_relaxed); }

 private:
  DdsParticipant& participant_;
  std::string topic_;
  fdds::DataWriter* writer_ = nullptr;
  Ros2RateDecimator decimator_;
  // Due ticks' states waiting for their commands, oldest first: the DDS thread may take several
  // ticks' states before their commands. Beyond the capacity the oldest is dropped.
  struct PendingState {
    uint64_t sequence = 0;
    uint64_t stamp_monotonic_ns = 0;
    std::array<double, runtime::kMaxJoints> q{};
    std::array<double, runtime::kMaxJoints> dq{};
  };
  static constexpr size_t kPendingCapacity = 16;
  std::array<PendingState, kPendingCapacity> pending_{};
  size_t pending_first_ = 0;
  size_t pending_count_ = 0;
  void publish(const PendingState& state, const runtime::JointCommandSample& command);
  control_msgs::msg::JointTrajectoryControllerState message_;  // sizes set once
  std::atomic<uint64_t> written_{0};
};

}  // namespace helix::dds
