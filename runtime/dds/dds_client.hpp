// The client side of helixd's topics (helixctl, the simulated tests, the latency benchmark):
// sends motion requests and reads replies, controller status and joint state, each with a
// timeout. Not real-time code: it blocks in Fast DDS waits.
#pragma once

#include <chrono>
#include <cstdint>

#include "dds/conversions.hpp"
#include "dds/dds_participant.hpp"

namespace eprosima::fastdds::dds {
class DataWriter;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace helix::dds {

class DdsClient {
 public:
  using Seconds = std::chrono::duration<double>;

  // state_depth: history of the joint_state reader (1 = newest only; more to count gaps).
  explicit DdsClient(DdsParticipant& participant, int state_depth = 1);
  ~DdsClient();
  DdsClient(const DdsClient&) = delete;
  DdsClient& operator=(const DdsClient&) = delete;

  // True once a daemon's motion_request reader and motion_reply writer are matched.
  bool wait_for_daemon(Seconds timeout);
  // True once some controller_status / joint_state writer is matched.
  bool wait_for_streams(Seconds timeout);

  bool send(const runtime::MotionRequest& request);
  // The next reply of any request id; false on timeout.
  bool next_reply(runtime::MotionReply& reply, Seconds timeout);
  bool next_status(runtime::ControllerStatus& status, BridgeCounters& counters, Seconds timeout);
  bool next_state(runtime::JointStateSample& state, uint64_t& stamp_monotonic_ns,
                  Seconds timeout);

 private:
  DdsParticipant& participant_;
  msg::MotionRequest request_msg_;
  msg::MotionReply reply_msg_;
  msg::ControllerStatus status_msg_;
  msg::JointState state_msg_;
  fdds::DataWriter* request_writer_ = nullptr;
  fdds::DataReader* reply_reader_ = nullptr;
  fdds::DataReader* status_reader_ = nullptr;
  fdds::DataReader* state_reader_ = nullptr;
};

}  // namespace helix::dds
