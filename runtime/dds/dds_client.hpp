// The client side of helixd's topics (helixctl, the simulated tests, the latency benchmark):
// sends motion requests and reads replies, controller status and joint state, each with a
// timeout. Not real-time code: it blocks in Fast DDS waits.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>

#include "dds/conversions.hpp"
#include "dds/dds_participant.hpp"
#include "dds/matched_readers.hpp"

namespace helix::dds {

// What became of a request handed to send().
enum class SendStatus {
  kWritten,    // in Fast DDS's reliable history: the daemon will take it (or the link is gone)
  kQueueFull,  // flow control: the daemon has not acknowledged this client's last
               // kRequestWriterHistory requests within the writer's blocking time
  kFailed,     // any other Fast DDS error
};
const char* to_string(SendStatus status);

// Under DDS Security, this participant's permissions do not let it write motion requests (an
// observer identity): "not permitted to command this daemon (observer identity NAME)".
class NotPermitted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DdsClient {
 public:
  using Seconds = std::chrono::duration<double>;

  // state_depth: history of the joint_state reader (1 = newest only; more to count gaps).
  explicit DdsClient(DdsParticipant& participant, int state_depth = 1);
  ~DdsClient();
  DdsClient(const DdsClient&) = delete;
  DdsClient& operator=(const DdsClient&) = delete;

  // Every wait below ends within kInterruptPoll once *flag is true (a signal handler's flag);
  // it then reports failure and interrupted() says why. nullptr: not interruptible.
  void set_interrupt(const std::atomic<bool>* flag) { interrupt_ = flag; }
  bool interrupted() const { return interrupt_ != nullptr && interrupt_->load(); }
  static constexpr std::chrono::milliseconds kInterruptPoll{50};

  // True once this client's request writer has matched a motion_request reader and its reply
  // reader a motion_reply writer: this side's view only (the daemon may not have matched back).
  bool wait_for_endpoints(Seconds timeout);
  // True once a daemon has answered a ping: its request reader took this client's request and
  // its reply writer reaches this client's reply reader, so no reply can be lost to matching.
  bool wait_for_daemon(Seconds timeout);
  // Daemons this client has matched (distinct participants writing motion_reply, or
  // motion_request readers, whichever is more): more than one means two daemons share the
  // domain and prefix. Valid after wait_for_daemon.
  int daemons_matched() const;
  static constexpr std::chrono::milliseconds kSecondDaemonSettle{50};
  // True once some controller_status / joint_state writer is matched.
  bool wait_for_streams(Seconds timeout);

  // execute_trajectory goes on trajectory_request (its writer made at the first one, and the
  // request sent once a daemon's reader has matched it, at most kTrajectoryMatchWait: a
  // volatile sample written before would never arrive); every other kind on motion_request.
  SendStatus send(const runtime::MotionRequest& request);
  static constexpr std::chrono::milliseconds kTrajectoryMatchWait{5000};
  // The next reply of any request id (every client's replies arrive here; a client that falls
  // kReplyReaderHistory behind loses the oldest); pongs are skipped; false on timeout.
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
  // Throws NotPermitted when access control refuses the writer, else InputError.
  void open_request_endpoints();
  // Takes the next valid wire reply that is not a pong, or the pong to ping_id when given.
  bool take_reply(Seconds timeout, uint32_t ping_id = 0);
  template <typename Msg>
  bool take_valid(fdds::DataReader* reader, Msg& msg, Seconds timeout);
  bool poll_until(Seconds timeout, const std::function<bool()>& done) const;

  DdsParticipant& participant_;
  msg::MotionRequest request_msg_;
  msg::TrajectoryRequest trajectory_msg_;
  msg::MotionReply reply_msg_;
  msg::ControllerStatus status_msg_;
  msg::JointState state_msg_;
  fdds::DataWriter* request_writer_ = nullptr;
  fdds::DataWriter* trajectory_writer_ = nullptr;
  fdds::DataReader* reply_reader_ = nullptr;
  fdds::DataReader* status_reader_ = nullptr;
  fdds::DataReader* state_reader_ = nullptr;
  MatchedWriters reply_writers_;
  const std::atomic<bool>* interrupt_ = nullptr;
  uint32_t next_ping_id_;
};

}  // namespace helix::dds
