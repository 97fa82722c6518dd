// helixd driven from ROS 2: trajectory_msgs/msg/JointTrajectory on the DDS topic
// "rt/<controller>/joint_trajectory" (ROS 2's /<controller>/joint_trajectory, the topic
// ros2_control's JointTrajectoryController listens on; ros2.controller_name), ROS 2's default
// QoS. Each message becomes an execute_trajectory request, so the limits, checks and refusals
// are those of helixctl run-trajectory:
//   - joints matched by name in any order (ros2.joint_prefix + the model's ros: names); an
//     unknown, repeated or missing name refuses the message;
//   - every point's positions for every joint, velocities and accelerations all or none;
//     time_from_start as given (ROS 2 trajectories are always timed);
//   - header.stamp zero (or not in the future) starts now; a start in the future is refused
//     (not supported);
//   - an empty trajectory stops, a new one replaces the running one.
// A topic has no reply: refusals (here, or by the controller) are printed on helixd's stderr
// and counted (controller_status: ros2 trajectories refused). Runs on the DDS thread only.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "dds/dds_participant.hpp"
#include "dds/ros2_joint_states.hpp"
#include "trajectory_msgs/msg/JointTrajectory.h"
#include "types/trajectory_payload.hpp"

namespace eprosima::fastdds::dds {
class DataReaderListener;
}

namespace helix::dds {

// "rt/" + controller + "/joint_trajectory".
std::string ros2_joint_trajectory_topic(const std::string& controller_name);

// The message as waypoints in the model's joint order; false with why when it is refused.
// now_realtime_ns: CLOCK_REALTIME, against which header.stamp is judged.
bool to_payload(const trajectory_msgs::msg::JointTrajectory& in, const std::vector<std::string>& joint_names,
                int64_t now_realtime_ns, runtime::TrajectoryPayload& out, std::string& why);

class Ros2JointTrajectory {
 public:
  // Set-up: creates the reader (wake: its data-available listener); throws InputError. Under
  // DDS Security without a grant for the topic, reads nothing (reading() false).
  Ros2JointTrajectory(DdsParticipant& participant, const Ros2Settings& settings,
                      eprosima::fastdds::dds::DataReaderListener* wake);
  ~Ros2JointTrajectory();
  Ros2JointTrajectory(const Ros2JointTrajectory&) = delete;
  Ros2JointTrajectory& operator=(const Ros2JointTrajectory&) = delete;

  enum class Take { kNone, kTrajectory };
  // DDS thread: the next message that converts, into out (messages refused on the way are
  // counted and printed); kNone when none is waiting.
  Take take(runtime::TrajectoryPayload& out);
  // DDS thread: a request from this topic that the daemon refused (rejected or failed).
  void refused(const char* reason);
  // DDS thread: a request from this topic that a later request replaced or a stop ended (not a
  // refusal, not printed: a planner streaming trajectories replaces each with the next).
  void superseded() { supersessions_.fetch_add(1, std::memory_order_relaxed); }

  bool reading() const { return reader_ != nullptr; }
  const std::string& topic() const { return topic_; }
  uint64_t refusals() const { return refusals_.load(std::memory_order_relaxed); }
  uint64_t supersessions() const { return supersessions_.load(std::memory_order_relaxed); }

 private:
  DdsParticipant& participant_;
  std::string topic_;
  std::vector<std::string> joint_names_;
  fdds::DataReader* reader_ = nullptr;
  trajectory_msgs::msg::JointTrajectory message_;
  std::atomic<uint64_t> refusals_{0};
  std::atomic<uint64_t> supersessions_{0};
};

}  // namespace helix::dds
