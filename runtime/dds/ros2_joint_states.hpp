// helixd's measured joint state as ROS 2 sees it: sensor_msgs/msg/JointState on the DDS topic
// "rt/joint_states" (ROS 2's /joint_states: ROS 2 puts "rt" in front of a topic's name), type
// sensor_msgs::msg::dds_::JointState_ (fastddsgen -typeros2 from idl/ros2/), ROS 2's default
// QoS. Names come from the robot model's ros: block with ros2.joint_prefix in front; position
// and velocity are the measured q and dq, effort is empty; header.stamp is CLOCK_REALTIME at
// the moment the loop handed the sample over, frame_id the model's base link (prefixed too).
// Runs on the DDS thread only: DdsControllerIo offers it every joint state it forwards and it
// publishes those due at joint_states_rate_hz (ros2_publish_clock.hpp). The loop never sees it.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "dds/dds_participant.hpp"
#include "dds/ros2_publish_clock.hpp"
#include "sensor_msgs/msg/JointState.h"
#include "types/motion_types.hpp"

namespace helix::dds {

inline constexpr const char* kRos2JointStatesTopic = "rt/joint_states";

struct Ros2Settings {
  std::vector<std::string> joint_names;  // joint order, prefix included
  std::string frame_id;
  double joint_states_rate_hz = 250.0;
  double controller_state_rate_hz = 50.0;  // /<controller>/controller_state
  std::string controller_name = "joint_trajectory_controller";  // /<controller>/joint_trajectory
};

// From helixd.yaml's ros2: block and the robot model's ros: names.
Ros2Settings ros2_settings(const config::DaemonConfig& config);

// Set-up of a ROS 2 publisher: throws InputError unless there are 1..kMaxJoints names.
void require_ros2_joint_names(const Ros2Settings& settings);

class Ros2JointStates {
 public:
  // Set-up: creates the writer; throws InputError. On a secure participant whose permissions
  // grant no rt/joint_states, writes nothing instead (writing() false).
  Ros2JointStates(DdsParticipant& participant, const Ros2Settings& settings);
  ~Ros2JointStates();
  Ros2JointStates(const Ros2JointStates&) = delete;
  Ros2JointStates& operator=(const Ros2JointStates&) = delete;

  // DDS thread: writes the sample if it is due. A sample with another joint count than the
  // names is not written (counted in mismatched()).
  void offer(const runtime::JointStateSample& sample, uint64_t stamp_monotonic_ns);

  // Any thread.
  bool writing() const { return writer_ != nullptr; }
  uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  uint64_t mismatched() const { return mismatched_.load(std::memory_order_relaxed); }

 private:
  DdsParticipant& participant_;
  fdds::DataWriter* writer_ = nullptr;
  Ros2RateDecimator decimator_;
  sensor_msgs::msg::JointState message_;  // names and sizes set once: no allocation per sample
  std::atomic<uint64_t> written_{0};
  std::atomic<uint64_t> mismatched_{0};
};

}  // namespace helix::dds
