#include "dds/dds_arm_backend.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <cstdio>

#include "dds/qos.hpp"
#include "helix/input_error.hpp"
#include "helix/msg/JointCommandPubSubTypes.h"
#include "helix/msg/JointStatePubSubTypes.h"

namespace helix::dds {

namespace {

using eprosima::fastrtps::types::ReturnCode_t;

constexpr std::chrono::microseconds kPumpPeriod{2000};
constexpr int kDriverStateDepth = 8;  // the pump takes them all; only the newest is used

}  // namespace

DdsArmBackend::DdsArmBackend(DdsParticipant& participant, int joint_count,
                             double first_state_timeout_s, const runtime::StopFlag* stop)
    : participant_(participant), joint_count_(joint_count) {
  if (joint_count < 1 || joint_count > runtime::kMaxJoints) {
    throw InputError("", 0, "joint_count",
                     "must be in 1.." + std::to_string(runtime::kMaxJoints));
  }
  command_writer_ = participant_.publisher().create_datawriter(
      &participant_.topic<msg::JointCommandPubSubType>(kDriverCommandLeaf), stream_writer_qos());
  state_reader_ = participant_.subscriber().create_datareader(
      &participant_.topic<msg::JointStatePubSubType>(kDriverStateLeaf),
      stream_reader_qos(kDriverStateDepth), &state_listener_,
      fdds::StatusMask::data_available());
  if (command_writer_ == nullptr || state_reader_ == nullptr) {
    throw InputError("", 0, "dds", "Fast DDS could not create the driver writer or reader");
  }
  if (!wait_for_first_state(first_state_timeout_s, stop)) return;
  thread_ = std::make_unique<PumpThread>([this] { pump(); }, kPumpPeriod);
  wake_target_.store(thread_.get(), std::memory_order_release);
}

DdsArmBackend::~DdsArmBackend() {
  state_reader_->set_listener(nullptr);
  wake_target_.store(nullptr, std::memory_order_release);
  if (thread_) thread_->stop();
  participant_.subscriber().delete_datareader(state_reader_);
  participant_.publisher().delete_datawriter(command_writer_);
}

bool DdsArmBackend::wait_for_first_state(double timeout_s, const runtime::StopFlag* stop) {
  const std::string topic = topic_name(participant_.settings(), kDriverStateLeaf);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  fdds::SampleInfo info;
  while (std::chrono::steady_clock::now() < deadline) {
    if (stop != nullptr && stop->requested()) return false;
    state_reader_->wait_for_unread_message({0, 100000000});
    while (state_reader_->take_next_sample(&state_msg_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      runtime::JointStateSample state;
      if (!from_idl(state_msg_, state) || state.joint_count != joint_count_) {
        throw InputError("", 0, "backend",
                         "the external driver on " + topic + " reports " +
                             std::to_string(state_msg_.joint_count()) + " joints, the model has " +
                             std::to_string(joint_count_));
      }
      state_queue_.push(state);
      return true;
    }
  }
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%g", timeout_s);
  throw InputError("", 0, "backend",
                   "no joint state from an external driver on " + topic + " (domain " +
                       std::to_string(participant_.settings().domain_id) + ") within " + seconds +
                       " s: is helix-sim-driver or the arm's driver running?");
}

runtime::BackendStatus DdsArmBackend::read_state(double /*time_s*/,
                                                 runtime::JointStateSample& state) {
  bool got = false;
  while (state_queue_.pop(state)) got = true;
  if (!got) return runtime::BackendStatus::kNoData;
  return state.joint_count == joint_count_ ? runtime::BackendStatus::kOk
                                           : runtime::BackendStatus::kError;
}

runtime::BackendStatus DdsArmBackend::write_command(const runtime::JointCommandSample& command) {
  if (!command_queue_.push({command, monotonic_now_ns()})) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  thread_->wake();
  return runtime::BackendStatus::kOk;
}

void DdsArmBackend::pump() {
  Stamped<runtime::JointCommandSample> command;
  while (command_queue_.pop(command)) {
    to_idl(command.sample, command.stamp_monotonic_ns, command_msg_);
    command_writer_->write(&command_msg_);
  }
  fdds::SampleInfo info;
  while (state_reader_->take_next_sample(&state_msg_, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    runtime::JointStateSample state;
    if (!from_idl(state_msg_, state)) state.joint_count = 0;  // read_state reports kError
    if (!state_queue_.push(state)) dropped_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace helix::dds
