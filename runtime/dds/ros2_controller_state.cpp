#include "dds/ros2_controller_state.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "control_msgs/msg/JointTrajectoryControllerStatePubSubTypes.h"
#include "dds/qos.hpp"
#include "helix/input_error.hpp"

namespace helix::dds {

std::string ros2_controller_state_topic(const std::string& controller_name) {
  return "rt/" + controller_name + "/controller_state";
}

Ros2ControllerState::Ros2ControllerState(DdsParticipant& participant, const Ros2Settings& settings)
    : participant_(participant),
      topic_(ros2_controller_state_topic(settings.controller_name)),
      decimator_(settings.controller_state_rate_hz) {
  if (!(settings.controller_state_rate_hz > 0.0)) {
    throw InputError("", 0, "ros2.controller_state_rate_hz", "must be positive");
  }
  require_ros2_joint_names(settings);
  const size_t n = settings.joint_names.size();
  message_.header().frame_id(settings.frame_id);
  message_.joint_names(settings.joint_names);
  for (trajectory_msgs::msg::JointTrajectoryPoint* point :
       {&message_.reference(), &message_.feedback(), &message_.error(), &message_.output(), &message_.desired(),
        &message_.actual()}) {
    point->positions().resize(n);
    point->velocities().resize(n);
  }
  writer_ = participant_.publisher().create_datawriter(
      &participant_.topic_outside_prefix<control_msgs::msg::JointTrajectoryControllerStatePubSubType>(topic_),
      ros2_default_writer_qos());
  if (writer_ == nullptr && !participant_.identity()) {
    throw InputError("", 0, "ros2", "Fast DDS could not create the " + topic_ + " writer");
  }
}

Ros2ControllerState::~Ros2ControllerState() {
  if (writer_ != nullptr) participant_.publisher().delete_datawriter(writer_);
}

void Ros2ControllerState::offer_state(const runtime::JointStateSample& state, uint64_t stamp_monotonic_ns) {
  if (writer_ == nullptr || !decimator_.due(state.time_s)) return;
  if (state.joint_count != message_.joint_names().size()) return;
  if (pending_count_ == kPendingCapacity) {  // their commands are long overdue
    pending_first_ = (pending_first_ + 1) % kPendingCapacity;
    --pending_count_;
  }
  PendingState& p = pending_[(pending_first_ + pending_count_++) % kPendingCapacity];
  p.sequence = state.sequence;
  p.stamp_monotonic_ns = stamp_monotonic_ns;
  p.q = state.q;
  p.dq = state.dq;
}

void Ros2ControllerState::offer_command(const runtime::JointCommandSample& command) {
  if (command.joint_count != message_.joint_names().size()) return;
  // Every pending state up to this command's tick: its own command, or the next one when its
  // own was dropped. An older command (of a tick before the first pending) completes none.
  while (pending_count_ > 0 && pending_[pending_first_].sequence <= command.sequence) {
    publish(pending_[pending_first_], command);
    pending_first_ = (pending_first_ + 1) % kPendingCapacity;
    --pending_count_;
  }
}

void Ros2ControllerState::publish(const PendingState& state, const runtime::JointCommandSample& command) {
  set_realtime_stamp(message_.header().stamp(), state.stamp_monotonic_ns);
  trajectory_msgs::msg::JointTrajectoryPoint& reference = message_.reference();
  trajectory_msgs::msg::JointTrajectoryPoint& feedback = message_.feedback();
  for (size_t i = 0; i < message_.joint_names().size(); ++i) {
    feedback.positions()[i] = state.q[i];
    feedback.velocities()[i] = state.dq[i];
    reference.positions()[i] = command.q[i];
    reference.velocities()[i] = command.dq[i];
    message_.error().positions()[i] = command.q[i] - state.q[i];
    message_.error().velocities()[i] = command.dq[i] - state.dq[i];
  }
  message_.output() = reference;
  message_.desired() = reference;
  message_.actual() = feedback;
  // KEEP_LAST: never blocks on a slow reader.
  if (writer_->write(&message_)) written_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace helix::dds
