#include "dds/dds_controller_io.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "dds/qos.hpp"
#include "helix/input_error.hpp"
#include "helix/msg/ControllerStatusPubSubTypes.h"
#include "helix/msg/JointCommandPubSubTypes.h"
#include "helix/msg/JointStatePubSubTypes.h"
#include "helix/msg/MotionReplyPubSubTypes.h"
#include "helix/msg/MotionRequestPubSubTypes.h"
#include "helix/msg/TrajectoryRequestPubSubTypes.h"

namespace helix::dds {

namespace {

using eprosima::fastrtps::types::ReturnCode_t;

// The DDS thread also wakes on its own this often, so nothing waits long for a missed wake.
constexpr std::chrono::microseconds kPumpPeriod{2000};
// Requests taken per pump. Each may cost a reliable write (its rejection); 32 of them take well
// under a tick, in which the loop hands over at most a few replies (the reply queue holds 256).
constexpr int kRequestsPerPump = 32;
// Trajectories per pump: each is a conversion of up to 256 waypoints (a few microseconds).
constexpr int kTrajectoriesPerPump = 4;

template <typename T>
T* checked(T* entity, const std::string& what) {
  if (entity == nullptr) throw InputError("", 0, "dds", "Fast DDS could not create " + what);
  return entity;
}

}  // namespace

DdsControllerIo::DdsControllerIo(DdsParticipant& participant, const Ros2Settings* ros2)
    : participant_(participant) {
  set_reason(queue_full_, "busy, request queue full (capacity " +
                              std::to_string(kRequestQueueCapacity) + ")");
  auto& publisher = participant_.publisher();
  state_writer_ = checked(
      publisher.create_datawriter(&participant_.topic<msg::JointStatePubSubType>("joint_state"),
                                  stream_writer_qos()),
      "the joint_state writer");
  command_writer_ = checked(publisher.create_datawriter(
                                &participant_.topic<msg::JointCommandPubSubType>("joint_command"),
                                stream_writer_qos()),
                            "the joint_command writer");
  status_writer_ = checked(
      publisher.create_datawriter(
          &participant_.topic<msg::ControllerStatusPubSubType>("controller_status"),
          stream_writer_qos()),
      "the controller_status writer");
  reply_writer_ = checked(
      publisher.create_datawriter(&participant_.topic<msg::MotionReplyPubSubType>("motion_reply"),
                                  reply_writer_qos(), &reply_readers_,
                                  fdds::StatusMask::publication_matched()),
      "the motion_reply writer");
  request_reader_ = checked(participant_.subscriber().create_datareader(
                                &participant_.topic<msg::MotionRequestPubSubType>("motion_request"),
                                request_reader_qos(), &request_listener_,
                                fdds::StatusMask::data_available()),
                            "the motion_request reader");
  set_reason(reserved_id_, "request ids from " + std::to_string(kRos2FirstRequestId) +
                               " on are helixd's own (ROS 2 trajectories): pick a smaller one");
  set_reason(slots_full_, "busy, " + std::to_string(kTrajectorySlots) + " trajectories wait for the loop");
  trajectory_reader_ = checked(
      participant_.subscriber().create_datareader(
          &participant_.topic<msg::TrajectoryRequestPubSubType>("trajectory_request"), trajectory_reader_qos(),
          &request_listener_, fdds::StatusMask::data_available()),
      "the trajectory_request reader");
  self_ = participant_.participant().guid().guidPrefix;
  set_reason(rival_reason_, "another helixd publishes on domain " +
                                std::to_string(participant_.settings().domain_id) + ", topics " +
                                participant_.settings().topic_prefix + "/...: two daemons would both move the arm");
  // Null when DDS Security's permissions do not let this daemon read its own status topic:
  // then they decide who may publish it, and no watch runs.
  rival_watch_ = participant_.subscriber().create_datareader(
      &participant_.topic<msg::ControllerStatusPubSubType>("controller_status"), stream_reader_qos(),
      &status_writers_, fdds::StatusMask::subscription_matched());
  if (ros2 != nullptr) {
    ros2_joint_states_ = std::make_unique<Ros2JointStates>(participant_, *ros2);
    ros2_controller_state_ = std::make_unique<Ros2ControllerState>(participant_, *ros2);
    ros2_joint_trajectory_ = std::make_unique<Ros2JointTrajectory>(participant_, *ros2, &request_listener_);
  }
  thread_ = std::make_unique<PumpThread>([this] { pump(); }, kPumpPeriod);
  wake_target_.store(thread_.get(), std::memory_order_release);
}

DdsControllerIo::~DdsControllerIo() {
  request_reader_->set_listener(nullptr);
  trajectory_reader_->set_listener(nullptr);
  reply_writer_->set_listener(nullptr);
  wake_target_.store(nullptr, std::memory_order_release);
  thread_->stop();
  auto& publisher = participant_.publisher();
  if (rival_watch_ != nullptr) rival_watch_->set_listener(nullptr);
  participant_.subscriber().delete_datareader(request_reader_);
  participant_.subscriber().delete_datareader(trajectory_reader_);
  if (rival_watch_ != nullptr) participant_.subscriber().delete_datareader(rival_watch_);
  publisher.delete_datawriter(state_writer_);
  publisher.delete_datawriter(command_writer_);
  publisher.delete_datawriter(status_writer_);
  publisher.delete_datawriter(reply_writer_);
  ros2_joint_states_.reset();
  ros2_controller_state_.reset();
  ros2_joint_trajectory_.reset();
}

bool DdsControllerIo::transport_fault(runtime::Reason& why) {
  if (other_daemons_.load(std::memory_order_acquire) == 0) return false;
  why = rival_reason_;
  return true;
}

bool DdsControllerIo::poll_request(runtime::MotionRequest& request) {
  if (holding_trajectory_) {  // the controller has copied what it needed from that slot
    holding_trajectory_ = false;
    trajectories_released_.fetch_add(1, std::memory_order_release);
  }
  if (!request_queue_.pop(request)) return false;
  holding_trajectory_ = runtime::uses(request.kind, runtime::kUsesWaypoints);
  return true;
}

void DdsControllerIo::publish_reply(const runtime::MotionReply& reply) {
  if (!reply_queue_.push(reply)) dropped_.fetch_add(1, std::memory_order_relaxed);
  thread_->wake();
}

void DdsControllerIo::publish_joint_state(const runtime::JointStateSample& state) {
  if (!state_queue_.push({state, monotonic_now_ns()})) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  thread_->wake();
}

void DdsControllerIo::publish_joint_command(const runtime::JointCommandSample& command) {
  if (!command_queue_.push({command, monotonic_now_ns()})) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  thread_->wake();
}

void DdsControllerIo::publish_status(const runtime::ControllerStatus& status) {
  if (!status_queue_.push(status)) dropped_.fetch_add(1, std::memory_order_relaxed);
  thread_->wake();
}

void DdsControllerIo::write_reply(const runtime::MotionReply& reply) {
  to_idl(reply, reply_msg_);
  // KEEP_LAST: never blocks; a failure (Fast DDS out of resources) counts as a dropped sample.
  if (!reply_writer_->write(&reply_msg_)) dropped_.fetch_add(1, std::memory_order_relaxed);
}

void DdsControllerIo::reject(uint32_t request_id, const Reason& reason) {
  rejected_.fetch_add(1, std::memory_order_relaxed);
  MotionReply reply;
  reply.request_id = request_id;
  reply.kind = ReplyKind::kRejected;
  reply.reason = reason;
  write_reply(reply);
}

void DdsControllerIo::forward_loop_samples() {
  Stamped<runtime::JointStateSample> state;
  while (state_queue_.pop(state)) {
    to_idl(state.sample, state.stamp_monotonic_ns, state_msg_);
    state_writer_->write(&state_msg_);
    if (ros2_joint_states_) ros2_joint_states_->offer(state.sample, state.stamp_monotonic_ns);
    if (ros2_controller_state_) ros2_controller_state_->offer_state(state.sample, state.stamp_monotonic_ns);
  }
  Stamped<runtime::JointCommandSample> command;
  while (command_queue_.pop(command)) {
    to_idl(command.sample, command.stamp_monotonic_ns, command_msg_);
    command_writer_->write(&command_msg_);
    if (ros2_controller_state_) ros2_controller_state_->offer_command(command.sample);
  }
  runtime::ControllerStatus status;
  while (status_queue_.pop(status)) {
    fdds::SampleRejectedStatus refused;
    if (request_reader_->get_sample_rejected_status(refused) == ReturnCode_t::RETCODE_OK) {
      refused_.store(static_cast<uint64_t>(refused.total_count), std::memory_order_relaxed);
    }
    const uint64_t ros2_refused = ros2_joint_trajectory_ ? ros2_joint_trajectory_->refusals() : 0;
    const uint64_t ros2_superseded = ros2_joint_trajectory_ ? ros2_joint_trajectory_->supersessions() : 0;
    to_idl(status, {dropped_samples(), rejected_requests(), refused_requests(), ros2_refused, ros2_superseded},
           status_msg_);
    status_writer_->write(&status_msg_);
  }
  runtime::MotionReply reply;
  while (reply_queue_.pop(reply)) {
    const bool ended_early = reply.kind == ReplyKind::kRejected || reply.kind == ReplyKind::kFailed;
    if (ros2_joint_trajectory_ && ended_early && reply.request_id >= kRos2FirstRequestId) {
      // A trajectory replaced by the next one (a planner streaming) or stopped was not refused.
      if (reply.superseded) {
        ros2_joint_trajectory_->superseded();
      } else {
        ros2_joint_trajectory_->refused(reply.reason.data());
      }
    }
    write_reply(reply);
  }
}

void DdsControllerIo::answer_ping(const msg::MotionRequest& wire,
                                  const GuidPrefix& client) {
  // A pong proves to the client that this writer reaches its reader; written before the match
  // it would prove nothing and be lost, so an unmatched client's ping is dropped (it pings again).
  if (!reply_readers_.has_reader_of(client)) return;
  reply_msg_.request_id(wire.id());
  reply_msg_.kind(msg::REPLY_PONG);
  reply_msg_.reason("");
  if (!reply_writer_->write(&reply_msg_)) dropped_.fetch_add(1, std::memory_order_relaxed);
}

void DdsControllerIo::admit(const msg::MotionRequest& wire, const GuidPrefix& client) {
  if (wire.kind() == msg::REQUEST_PING) {
    answer_ping(wire, client);
    return;
  }
  runtime::MotionRequest request;
  Reason why{};
  if (wire.id() >= kRos2FirstRequestId) {
    reject(wire.id(), reserved_id_);
  } else if (!from_idl(wire, request, why)) {
    reject(wire.id(), why);
  } else if (!request_queue_.push(request)) {
    reject(request.id, queue_full_);
  }
}

void DdsControllerIo::park(const msg::MotionRequest& wire, const GuidPrefix& client) {
  parked_[parked_count_++] = {wire, client, std::chrono::steady_clock::now()};
}

bool DdsControllerIo::parked_from(const GuidPrefix& client) const {
  for (size_t i = 0; i < parked_count_; ++i) {
    if (parked_[i].client == client) return true;
  }
  return false;
}

void DdsControllerIo::release_parked() {
  const auto now = std::chrono::steady_clock::now();
  size_t kept = 0;
  for (size_t i = 0; i < parked_count_; ++i) {
    Parked& p = parked_[i];
    if (reply_readers_.has_reader_of(p.client) || now - p.since >= kMatchWait) {
      admit(p.wire, p.client);
    } else {
      if (kept != i) parked_[kept] = p;
      ++kept;
    }
  }
  parked_count_ = kept;
}

bool DdsControllerIo::take_requests(int at_most) {
  if (parked_count_ > 0) release_parked();
  fdds::SampleInfo info;
  for (int taken = 0; taken < at_most; ++taken) {
    // With every parking place taken, nothing more is taken from the reader until one frees
    // (a match, or kMatchWait): a request taken then could only be answered out of order or
    // before its client can hear the answer. The rest wait in the reader's history.
    if (parked_count_ == kParkedCapacity) return false;
    if (request_reader_->take_next_sample(&request_msg_, &info) != ReturnCode_t::RETCODE_OK) {
      return false;
    }
    if (!info.valid_data) continue;
    // A client's requests stay in order: behind its parked ones, or parked while its reply
    // reader is unmatched.
    const GuidPrefix& client = info.sample_identity.writer_guid().guidPrefix;
    if (parked_from(client) || !reply_readers_.has_reader_of(client)) {
      park(request_msg_, client);
    } else {
      admit(request_msg_, client);
    }
  }
  return true;
}

bool DdsControllerIo::trajectory_slot_free() const {
  return trajectories_queued_ - trajectories_released_.load(std::memory_order_acquire) < kTrajectorySlots;
}

bool DdsControllerIo::take_trajectories(int at_most) {
  fdds::SampleInfo info;
  for (int taken = 0; taken < at_most; ++taken) {
    if (trajectory_reader_->take_next_sample(&trajectory_msg_, &info) != ReturnCode_t::RETCODE_OK) return false;
    if (!info.valid_data) continue;
    // helixctl pings before it sends (its reply reader is matched by then), so a trajectory is
    // never parked: parking would hold a 51 KB sample per client.
    if (trajectory_msg_.id() >= kRos2FirstRequestId) {
      reject(trajectory_msg_.id(), reserved_id_);
      continue;
    }
    if (!trajectory_slot_free()) {
      reject(trajectory_msg_.id(), slots_full_);
      continue;
    }
    runtime::TrajectoryPayload& slot = trajectory_slots_[trajectories_queued_ % kTrajectorySlots];
    runtime::MotionRequest request;
    Reason why{};
    if (!from_idl(trajectory_msg_, slot, request, why)) {
      reject(trajectory_msg_.id(), why);
    } else if (!request_queue_.push(request)) {
      reject(request.id, queue_full_);
    } else {
      ++trajectories_queued_;
    }
  }
  return true;
}

void DdsControllerIo::take_ros2_trajectories(int at_most) {
  if (!ros2_joint_trajectory_) return;
  for (int taken = 0; taken < at_most && trajectory_slot_free(); ++taken) {
    runtime::TrajectoryPayload& slot = trajectory_slots_[trajectories_queued_ % kTrajectorySlots];
    if (ros2_joint_trajectory_->take(slot) == Ros2JointTrajectory::Take::kNone) return;
    runtime::MotionRequest request;
    request.id = kRos2FirstRequestId + (ros2_requests_++ % (0xFFFFFFFFu - kRos2FirstRequestId));
    request.kind = RequestKind::kExecuteTrajectory;
    request.trajectory = &slot;
    if (!request_queue_.push(request)) {
      ros2_joint_trajectory_->refused(queue_full_.data());
    } else {
      ++trajectories_queued_;
    }
  }
}

void DdsControllerIo::pump() {
  // The loop's replies and samples first, then a bounded batch of requests: a backlog of
  // thousands of requests (each rejection a reliable write) must not keep the loop's queues
  // undrained long enough to overflow them. More requests waiting: pump again at once.
  forward_loop_samples();
  if (const uint64_t changes = status_writers_.changes(); changes != status_writer_changes_) {
    status_writer_changes_ = changes;
    other_daemons_.store(status_writers_.participants_other_than(self_), std::memory_order_release);
  }
  const bool more_requests = take_requests(kRequestsPerPump);
  const bool more_trajectories = take_trajectories(kTrajectoriesPerPump);
  take_ros2_trajectories(kTrajectoriesPerPump);
  if (more_requests || more_trajectories) thread_->wake();
}

}  // namespace helix::dds
