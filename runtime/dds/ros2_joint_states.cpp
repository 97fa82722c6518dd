#include "dds/ros2_joint_states.hpp"

#include <time.h>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "dds/qos.hpp"
#include "helix/input_error.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace helix::dds {

namespace {

int64_t clock_ns(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

// Controller times are sums of periods: a due time may come out an ulp after the tick that
// should meet it. Far below any period.
constexpr double kDueSlack_s = 1e-9;

}  // namespace

Ros2Settings ros2_settings(const config::DaemonConfig& config) {
  Ros2Settings settings;
  for (const std::string& name : config.robot.ros_joint_names) {
    settings.joint_names.push_back(config.ros2.joint_prefix + name);
  }
  settings.frame_id = config.ros2.joint_prefix + config.robot.ros_base_link;
  settings.joint_states_rate_hz = config.ros2.joint_states_rate_hz;
  settings.controller_name = config.ros2.controller_name;
  return settings;
}

Ros2JointStates::Ros2JointStates(DdsParticipant& participant, const Ros2Settings& settings)
    : participant_(participant), period_s_(1.0 / settings.joint_states_rate_hz) {
  if (!(settings.joint_states_rate_hz > 0.0)) {
    throw InputError("", 0, "ros2.joint_states_rate_hz", "must be positive");
  }
  if (settings.joint_names.empty() || settings.joint_names.size() > static_cast<size_t>(runtime::kMaxJoints)) {
    throw InputError("", 0, "ros.joint_names",
                     "needs 1.." + std::to_string(runtime::kMaxJoints) + " names, got " +
                         std::to_string(settings.joint_names.size()));
  }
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
  if (writer_ == nullptr) return;
  if (next_due_s_ >= 0.0 && sample.time_s + kDueSlack_s < next_due_s_) return;
  // The next one a period after this one was due; after a gap (dropped samples), a period
  // after this one.
  next_due_s_ = next_due_s_ < 0.0 ? sample.time_s + period_s_ : next_due_s_ + period_s_;
  if (next_due_s_ + kDueSlack_s <= sample.time_s) next_due_s_ = sample.time_s + period_s_;
  if (sample.joint_count != message_.name().size()) {
    mismatched_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // The wall-clock time of the hand-over: now on CLOCK_REALTIME less the time since then.
  const int64_t age_ns = clock_ns(CLOCK_MONOTONIC) - static_cast<int64_t>(stamp_monotonic_ns);
  const int64_t stamp_ns = clock_ns(CLOCK_REALTIME) - (age_ns > 0 ? age_ns : 0);
  message_.header().stamp().sec(static_cast<int32_t>(stamp_ns / 1'000'000'000));
  message_.header().stamp().nanosec(static_cast<uint32_t>(stamp_ns % 1'000'000'000));
  for (size_t i = 0; i < message_.name().size(); ++i) {
    message_.position()[i] = sample.q[i];
    message_.velocity()[i] = sample.dq[i];
  }
  // KEEP_LAST: never blocks on a slow reader.
  if (writer_->write(&message_)) written_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace helix::dds
