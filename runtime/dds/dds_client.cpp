#include "dds/dds_client.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <random>
#include <thread>

#include "dds/qos.hpp"
#include "helix/input_error.hpp"
#include "helix/msg/ControllerStatusPubSubTypes.h"
#include "helix/msg/JointStatePubSubTypes.h"
#include "helix/msg/MotionReplyPubSubTypes.h"
#include "helix/msg/MotionRequestPubSubTypes.h"
#include "helix/msg/TrajectoryRequestPubSubTypes.h"

namespace helix::dds {

namespace {

using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

eprosima::fastrtps::Duration_t to_duration(DdsClient::Seconds timeout) {
  const double s = std::max(0.0, timeout.count());
  const auto whole = static_cast<int32_t>(s);
  return {whole, static_cast<uint32_t>((s - whole) * 1e9)};
}

}  // namespace

template <typename Msg>
bool DdsClient::take_valid(fdds::DataReader* reader, Msg& msg, Seconds timeout) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  fdds::SampleInfo info;
  while (true) {
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero() || interrupted()) return false;
    reader->wait_for_unread_message(to_duration(std::min<Clock::duration>(left, kInterruptPoll)));
  }
}

bool DdsClient::poll_until(Seconds timeout, const std::function<bool()>& done) const {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (!done()) {
    if (Clock::now() >= deadline || interrupted()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

const char* to_string(SendStatus status) {
  switch (status) {
    case SendStatus::kWritten:
      return "written";
    case SendStatus::kQueueFull:
      return "daemon request queue full";
    case SendStatus::kFailed:
      break;
  }
  return "Fast DDS could not write the request";
}

DdsClient::DdsClient(DdsParticipant& participant, int state_depth)
    : participant_(participant), next_ping_id_(std::random_device{}()) {
  auto& subscriber = participant_.subscriber();
  status_reader_ = subscriber.create_datareader(
      &participant_.topic<msg::ControllerStatusPubSubType>("controller_status"), stream_reader_qos());
  state_reader_ = subscriber.create_datareader(&participant_.topic<msg::JointStatePubSubType>("joint_state"),
                                               stream_reader_qos(state_depth));
  if (status_reader_ == nullptr || state_reader_ == nullptr) {
    throw InputError("", 0, "dds", "Fast DDS could not create the client's stream readers");
  }
}

DdsClient::~DdsClient() {
  auto& subscriber = participant_.subscriber();
  subscriber.delete_datareader(state_reader_);
  subscriber.delete_datareader(status_reader_);
  if (reply_reader_ != nullptr) subscriber.delete_datareader(reply_reader_);
  if (request_writer_ != nullptr) participant_.publisher().delete_datawriter(request_writer_);
  if (trajectory_writer_ != nullptr) participant_.publisher().delete_datawriter(trajectory_writer_);
}

void DdsClient::open_request_endpoints() {
  if (request_writer_ != nullptr) return;
  request_writer_ = participant_.publisher().create_datawriter(
      &participant_.topic<msg::MotionRequestPubSubType>("motion_request"), request_writer_qos());
  if (request_writer_ == nullptr && participant_.identity()) {
    const security::ParticipantIdentity& id = *participant_.identity();
    eprosima::fastdds::dds::Log::Flush();  // Fast DDS's own account of the refusal comes first
    throw NotPermitted("not permitted to command this daemon (" + id.role + " identity " + id.name + ")");
  }
  reply_reader_ = participant_.subscriber().create_datareader(
      &participant_.topic<msg::MotionReplyPubSubType>("motion_reply"), reply_reader_qos(),
      &reply_writers_, fdds::StatusMask::subscription_matched());
  if (request_writer_ == nullptr || reply_reader_ == nullptr) {
    throw InputError("", 0, "dds", "Fast DDS could not create the client's request writer or reply reader");
  }
}

bool DdsClient::wait_for_endpoints(Seconds timeout) {
  open_request_endpoints();
  return poll_until(timeout, [this] {
    fdds::PublicationMatchedStatus pub;
    fdds::SubscriptionMatchedStatus sub;
    request_writer_->get_publication_matched_status(pub);
    reply_reader_->get_subscription_matched_status(sub);
    return pub.current_count > 0 && sub.current_count > 0;
  });
}

bool DdsClient::wait_for_daemon(Seconds timeout) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  if (!wait_for_endpoints(timeout)) return false;
  // The daemon drops a ping from a client its reply writer has not matched yet (and parks it
  // while it waits for that match), so an unanswered ping is sent again.
  constexpr Seconds kPingInterval(0.5);
  while (Clock::now() < deadline && !interrupted()) {
    runtime::MotionRequest ping;
    ping.id = ++next_ping_id_ == 0 ? ++next_ping_id_ : next_ping_id_;
    to_idl(ping, request_msg_);
    request_msg_.kind(msg::REQUEST_PING);
    if (request_writer_->write(&request_msg_, fdds::HANDLE_NIL) != ReturnCode_t::RETCODE_OK) {
      return false;
    }
    const Seconds left = deadline - Clock::now();
    if (take_reply(std::min(left, kPingInterval), ping.id)) {
      // Daemons discovered together match within milliseconds of each other: a moment more
      // so that daemons_matched() sees a second one that answers a little later.
      std::this_thread::sleep_for(kSecondDaemonSettle);
      return true;
    }
  }
  return false;
}

int DdsClient::daemons_matched() const {
  fdds::PublicationMatchedStatus requests;
  request_writer_->get_publication_matched_status(requests);
  return std::max(reply_writers_.participants_other_than(GuidPrefix()), requests.current_count);
}

bool DdsClient::take_reply(Seconds timeout, uint32_t ping_id) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (take_valid(reply_reader_, reply_msg_, deadline - Clock::now())) {
    const bool pong = reply_msg_.kind() == msg::REPLY_PONG;
    if (ping_id == 0 ? !pong : pong && reply_msg_.request_id() == ping_id) return true;
  }
  return false;
}

bool DdsClient::wait_for_streams(Seconds timeout) {
  return poll_until(timeout, [this] {
    fdds::SubscriptionMatchedStatus status;
    fdds::SubscriptionMatchedStatus state;
    status_reader_->get_subscription_matched_status(status);
    state_reader_->get_subscription_matched_status(state);
    return status.current_count > 0 && state.current_count > 0;
  });
}

SendStatus DdsClient::send(const runtime::MotionRequest& request) {
  open_request_endpoints();
  ReturnCode_t code = ReturnCode_t::RETCODE_ERROR;
  if (runtime::uses(request.kind, runtime::kUsesWaypoints)) {  // on the trajectory_request topic
    if (trajectory_writer_ == nullptr) {
      trajectory_writer_ = participant_.publisher().create_datawriter(
          &participant_.topic<msg::TrajectoryRequestPubSubType>("trajectory_request"), trajectory_writer_qos());
      if (trajectory_writer_ == nullptr) {
        throw InputError("", 0, "dds", "Fast DDS could not create the client's trajectory_request writer");
      }
    }
    const bool matched = poll_until(kTrajectoryMatchWait, [this] {
      fdds::PublicationMatchedStatus pub;
      trajectory_writer_->get_publication_matched_status(pub);
      return pub.current_count > 0;
    });
    if (!matched) return SendStatus::kFailed;
    to_idl(request, trajectory_msg_);
    code = trajectory_writer_->write(&trajectory_msg_, fdds::HANDLE_NIL);
  } else {
    to_idl(request, request_msg_);
    code = request_writer_->write(&request_msg_, fdds::HANDLE_NIL);
  }
  if (code == ReturnCode_t::RETCODE_OK) return SendStatus::kWritten;
  // A KEEP_ALL history still full after max_blocking_time: TIMEOUT, or OUT_OF_RESOURCES
  // depending on the Fast DDS version (the bridge test pins down which one 2.9.1 gives).
  if (code == ReturnCode_t::RETCODE_TIMEOUT || code == ReturnCode_t::RETCODE_OUT_OF_RESOURCES) {
    return SendStatus::kQueueFull;
  }
  return SendStatus::kFailed;
}

bool DdsClient::next_reply(runtime::MotionReply& reply, Seconds timeout) {
  if (reply_reader_ == nullptr) return false;  // nothing sent, nothing to answer
  if (!take_reply(timeout)) return false;
  from_idl(reply_msg_, reply);
  return true;
}

int DdsClient::replies_lost() const {
  fdds::SampleLostStatus lost;
  if (reply_reader_ == nullptr || reply_reader_->get_sample_lost_status(lost) != ReturnCode_t::RETCODE_OK) {
    return 0;
  }
  return lost.total_count;
}

bool DdsClient::next_status(runtime::ControllerStatus& status, BridgeCounters& counters, Seconds timeout) {
  if (!take_valid(status_reader_, status_msg_, timeout)) return false;
  from_idl(status_msg_, status, counters);
  return true;
}

bool DdsClient::next_state(runtime::JointStateSample& state, uint64_t& stamp_monotonic_ns, Seconds timeout) {
  if (!take_valid(state_reader_, state_msg_, timeout)) return false;
  stamp_monotonic_ns = state_msg_.stamp_monotonic_ns();
  return from_idl(state_msg_, state);
}

}  // namespace helix::dds
