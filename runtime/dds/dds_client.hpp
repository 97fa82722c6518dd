// The client side of helixd's topics (helixctl, the simulated tests, the latency benchmark):
// sends motion requests and reads replies, controller status and joint state, each with a
// timeout. Not real-time code: it blocks in Fast DDS waits.
#pragma once

#include <chrono>
#include <cstdint>

#include "dds/conversions.hpp"
#include "dds/dds_participant.hpp"

namespace helix::dds {

// What became of a request handed to send().
enum class SendStatus {
  kWritten,    // in Fast DDS's reliable history: the daemon will take it (or the link is gone)
  kQueueFull,  // flow control: the daemon has not acknowledged this client's last
               // kRequestWriterHistory requests within the writer's blocking time
  kFailed,     // any other Fast DDS error
};
const char* to_string(SendStatus status);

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

  SendStatus send(const runtime::MotionRequest& request);
  // The next reply of any request id (every client's replies arrive here; a client that falls
  // kReplyReaderHistory behind loses the oldest); false on timeout.
  bool next_reply(runtime::MotionReply& reply, Seconds timeout);
  // Replies Fast DDS knows this client will never get (the daemon's reply history dropped them
  // before this client acknowledged them: it fell that far behind).
  int replies_lost() const;
  bool next_status(runtime::ControllerStatus& status, BridgeCounters& counters, Seconds timeout);
  bool next_state(runtime::JointStateSample& state, uint64_t& stamp_monotonic_ns,
                  Seconds timeout);

 private:
  // The request writer and reply reader exist from the first wait_for_daemon() or send() on,
  // so a client that only watches status or state never holds replies it does not read.
  void open_request_endpoints();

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
