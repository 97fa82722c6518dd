#include "dds/ros2_joint_states.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "dds/qos.hpp"
#include "helix/input_error.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace helix::dds {

Ros2Settings ros2_settings(const config::DaemonConfig& config) {
  Ros2Settings settings;
  for (const std::string& name : config.robot.ros_joint_names) {
    settings.joint_names.push_back(config.ros2.joint_prefix + name);
  }
  settings.frame_id = config.ros2.joint_prefix + config.robot.ros_base_link;
  settings.joint_states_rate_hz = config.ros2.joint_states_rate_hz;
  settings.controller_state_rate_hz = config.ros2.controller_state_rate_hz;
  settings.controller_name = config.ros2.controller_name;
  return settings;
}

void require_ros2_joint_names(const Ros2Settings& settings) {
  if (settings.joint_names.empty() || settings.joint_names.size() > static_cast<size_t>(runtime::kMaxJoints)) {
    throw InputError("", 0, "ros.joint_names",
                     "needs 1.." + std::to_string(runtime::kMaxJoints) + " names, got " +
                         std::to_string(settings.joint_names.size()));
  }
}

Ros2JointStates::Ros2JointStates(DdsParticipant& participant, const Ros2Settings& settings)
    : participant_(participant), decimator_(settings.joint_states_rate_hz) {
  if (!(settings.joint_states_rate_hz > 0.0)) {
    throw InputError("", 0, "ros2.joint_states_rate_hz", "must be positive");
  }
  require_ros2_joint_names(settings);
  message_.header().frame_id(settings.frame_id);
  message_.name(settings.joint_names);
  message_.position().resize(settings.joint_names.size());
  message_.velocity().resize(settings.joint_names.size());
  writer_ = participant_.publisher().create_datawriter(
      &participant_.topic_outside_prefix<sensor_msgs::msg::JointStatePubSubType>(kRos2JointStatesTopic),
      ros2_default_writer_qos());
  // Under DDS Security its permissions decide which topics helixd may write: without a grant
  // for rt/joint_states nothing is written there (helixd says so at start), helix's topics run on.
  if (writer_ == nullptr && !participant_.identity()) {
    throw InputError("", 0, "ros2", std::string("Fast DDS could not create the ") + kRos2JointStatesTopic + " writer");
  }
}

Ros2JointStates::~Ros2JointStates() {
  if (writer_ != nullptr) participant_.publisher().delete_datawriter(writer_);
}

void Ros2JointStates::offer(const runtime::JointStateSample& sample, uint64_t stamp_monotonic_ns) {
  if (writer_ == nullptr || !decimator_.due(sample.time_s)) return;
  if (sample.joint_count != message_.name().size()) {
    mismatched_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  set_realtime_stamp(message_.header().stamp(), stamp_monotonic_ns);
  for (size_t i = 0; i < message_.name().size(); ++i) {
    message_.position()[i] = sample.q[i];
    message_.velocity()[i] = sample.dq[i];
  }
  // KEEP_LAST: never blocks on a slow reader.
  if (writer_->write(&message_)) written_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace helix::dds
