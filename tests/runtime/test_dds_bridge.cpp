// The DDS bridge in one process: the default participant's locators, requests and replies
// through DdsControllerIo with a small fake loop on a thread of the test's own, the bridge's
// own rejections (bad input, a full request queue), and no allocation on the loop thread.
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <time.h>

#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "allocation_counter.hpp"
#include "dds/dds_client.hpp"
#include "dds/dds_controller_io.hpp"
#include "dds/dds_participant.hpp"
#include "dds/pump_thread.hpp"
#include "dds/qos.hpp"
#include "dds_test_support.hpp"
#include "helix/input_error.hpp"
#include "helix/msg/MotionReplyPubSubTypes.h"
#include "helix/msg/MotionRequestPubSubTypes.h"

namespace helix::dds {
namespace {

using helix::testing::dds_test_settings;
using helix::testing::kDiscoveryTimeout;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using runtime::MotionReply;
using runtime::MotionRequest;
using Seconds = DdsClient::Seconds;
using eprosima::fastrtps::types::ReturnCode_t;

// Remembers what another participant announced about itself in discovery.
class DiscoveryRecorder : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT)
      return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (std::string(info.info.m_participantName.c_str()) != "observed") return;
    for (const Locator_t& l : info.info.metatraffic_locators.unicast) unicast_.push_back(l);
    for (const Locator_t& l : info.info.default_locators.unicast) unicast_.push_back(l);
    for (const Locator_t& l : info.info.metatraffic_locators.multicast) multicast_.push_back(l);
    for (const Locator_t& l : info.info.default_locators.multicast) multicast_.push_back(l);
    seen_ = true;
    cv_.notify_all();
  }
  bool wait(std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [this] { return seen_; });
  }
  std::vector<Locator_t> unicast() {
    std::lock_guard<std::mutex> lock(mutex_);
    return unicast_;
  }
  std::vector<Locator_t> multicast() {
    std::lock_guard<std::mutex> lock(mutex_);
    return multicast_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool seen_ = false;
  std::vector<Locator_t> unicast_;
  std::vector<Locator_t> multicast_;
};

// Local addresses of this process's UDP sockets (from /proc/net/udp, matched by inode).
std::vector<std::string> own_udp_socket_addresses() {
  std::set<std::string> inodes;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const std::string target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::vector<std::string> addresses;
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream in(line);
    std::string slot, local, remote, st, queues, tr, retrnsmt, uid, timeout, inode;
    in >> slot >> local >> remote >> st >> queues >> tr >> retrnsmt >> uid >> timeout >> inode;
    if (inodes.count(inode) == 0) continue;
    const unsigned long ip = std::stoul(local.substr(0, 8), nullptr, 16);  // little-endian hex
    std::ostringstream text;
    text << (ip & 0xff) << "." << ((ip >> 8) & 0xff) << "." << ((ip >> 16) & 0xff) << "."
         << ((ip >> 24) & 0xff) << ":" << std::stoul(local.substr(9), nullptr, 16);
    addresses.push_back(text.str());
  }
  return addresses;
}

// Waits (up to 10 s) until done() says so; false if it never did.
bool eventually(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

// The thread's own period, long enough that only wakes make it pump within a test.
constexpr std::chrono::microseconds kNoTimedPump{100000000};

// Wakes that come while the thread pumps cost no post (no syscall): the thread pumps once
// more for all of them before it sleeps. A wake once it is asleep again posts.
TEST(PumpThread, WakesWhileItPumpsCoalesceIntoOneMorePump) {
  std::mutex mutex;
  std::condition_variable changed;
  int pumps = 0;
  bool gate_open = false;
  PumpThread thread(
      [&] {
        std::unique_lock<std::mutex> lock(mutex);
        ++pumps;
        changed.notify_all();
        changed.wait(lock, [&] { return gate_open; });
      },
      kNoTimedPump);
  const auto pumps_reach = [&](int count) {
    std::unique_lock<std::mutex> lock(mutex);
    return changed.wait_for(lock, std::chrono::seconds(10), [&] { return pumps >= count; });
  };

  thread.wake();
  ASSERT_TRUE(pumps_reach(1));
  EXPECT_EQ(thread.posts(), 1u);
  for (int i = 0; i < 1000; ++i) thread.wake();  // the first pump is still running
  EXPECT_EQ(thread.posts(), 1u);
  {
    std::lock_guard<std::mutex> lock(mutex);
    gate_open = true;
  }
  changed.notify_all();
  ASSERT_TRUE(pumps_reach(2)) << "the wakes during the first pump were not served";
  EXPECT_EQ(thread.posts(), 1u);

  thread.wake();  // posts, or, if the thread has not gone back to sleep yet, makes it re-pump
  ASSERT_TRUE(pumps_reach(3));
  EXPECT_LE(thread.posts(), 2u);
}

// The hand-over contract under contention: whatever a producer handed over before its wake is
// seen by a pump, for two producers waking at random moments (often while the thread pumps).
TEST(PumpThread, EveryWakeIsServedByALaterPump) {
  constexpr int kProducers = 2;
  constexpr uint64_t kWakesEach = 3000;
  std::array<std::atomic<uint64_t>, kProducers> handed{};
  std::array<std::atomic<uint64_t>, kProducers> served{};
  PumpThread thread(
      [&] {
        for (int p = 0; p < kProducers; ++p) {
          served[p].store(handed[p].load(std::memory_order_relaxed), std::memory_order_relaxed);
        }
      },
      kNoTimedPump);
  std::array<bool, kProducers> all_served{};
  std::vector<std::thread> producers;
  for (int p = 0; p < kProducers; ++p) {
    producers.emplace_back([&, p] {
      std::mt19937_64 random(1234 + static_cast<uint64_t>(p));
      std::uniform_int_distribution<int> spin(0, 2000);
      all_served[p] = true;
      for (uint64_t i = 1; i <= kWakesEach && all_served[p]; ++i) {
        handed[p].store(i, std::memory_order_relaxed);
        thread.wake();
        for (int k = spin(random); k > 0; --k) asm volatile("");  // lands at random in a pump
        all_served[p] = eventually([&] { return served[p].load(std::memory_order_relaxed) >= i; });
      }
    });
  }
  for (std::thread& producer : producers) producer.join();
  for (int p = 0; p < kProducers; ++p) EXPECT_TRUE(all_served[p]) << "producer " << p << ": a wake was lost";
  EXPECT_LE(thread.posts(), kProducers * kWakesEach);
}

// Every controller_status field survives the wire, the loop statistics included.
TEST(Conversions, ControllerStatusRoundTripsEveryField) {
  runtime::ControllerStatus in;
  in.sequence = 11;
  in.time_s = 12.5;
  in.state = runtime::ControllerState::kHolding;
  in.active_request_id = 13;
  in.distance_to_go = 0.25;
  set_reason(in.fault_reason, "a reason");
  in.enforcer_cuts = 20;
  in.loop.ticks = 14;
  in.loop.overruns = 15;
  in.loop.log_records_dropped = 16;
  in.loop.wakeup_latency_p50_us = 1.5;
  in.loop.wakeup_latency_p99_us = 2.5;
  in.loop.wakeup_latency_max_us = 3.5;
  in.loop.compute_p50_us = 4.5;
  in.loop.compute_p99_us = 5.5;
  in.loop.compute_max_us = 6.5;
  msg::ControllerStatus wire;
  to_idl(in, {17, 18, 19}, wire);

  runtime::ControllerStatus out;
  BridgeCounters counters;
  from_idl(wire, out, counters);
  EXPECT_EQ(out.sequence, 11u);
  EXPECT_EQ(out.time_s, 12.5);
  EXPECT_EQ(out.state, runtime::ControllerState::kHolding);
  EXPECT_EQ(out.active_request_id, 13u);
  EXPECT_EQ(out.distance_to_go, 0.25);
  EXPECT_EQ(reason_text(out.fault_reason), "a reason");
  EXPECT_EQ(out.enforcer_cuts, 20u);
  EXPECT_EQ(out.loop.ticks, 14u);
  EXPECT_EQ(out.loop.overruns, 15u);
  EXPECT_EQ(out.loop.log_records_dropped, 16u);
  EXPECT_EQ(out.loop.wakeup_latency_p50_us, 1.5);
  EXPECT_EQ(out.loop.wakeup_latency_p99_us, 2.5);
  EXPECT_EQ(out.loop.wakeup_latency_max_us, 3.5);
  EXPECT_EQ(out.loop.compute_p50_us, 4.5);
  EXPECT_EQ(out.loop.compute_p99_us, 5.5);
  EXPECT_EQ(out.loop.compute_max_us, 6.5);
  EXPECT_EQ(counters.dropped_samples, 17u);
  EXPECT_EQ(counters.rejected_requests, 18u);
  EXPECT_EQ(counters.refused_requests, 19u);
}

TEST(DdsProfile, DefaultParticipantAnnouncesOnlyLoopbackUnicast) {
  const DdsSettings settings = dds_test_settings(150, "t150");
  DiscoveryRecorder recorder;
  DdsParticipant observer(settings, "observer", &recorder);
  DdsParticipant observed(settings, "observed");
  ASSERT_TRUE(recorder.wait(kDiscoveryTimeout)) << "the two participants never met";

  EXPECT_TRUE(recorder.multicast().empty()) << "a multicast locator was announced";
  ASSERT_FALSE(recorder.unicast().empty());
  for (const Locator_t& locator : recorder.unicast()) {
    EXPECT_FALSE(IPLocator::isMulticast(locator));
    EXPECT_EQ(locator.kind, LOCATOR_KIND_UDPv4);
    EXPECT_EQ(IPLocator::toIPv4string(locator), "127.0.0.1");
  }

  // What the profile gave the participant, as its QoS says.
  const fdds::DomainParticipantQos qos = observed.participant().get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.transport().user_transports.size(), 1u);
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
  EXPECT_FALSE(qos.wire_protocol().builtin.initialPeersList.empty());

  // And what the kernel sees: every UDP socket of this process is bound to 127.0.0.1, none
  // to 0.0.0.0 (which a multicast receiver would need).
  const std::vector<std::string> sockets = own_udp_socket_addresses();
  EXPECT_FALSE(sockets.empty());
  for (const std::string& address : sockets) {
    EXPECT_EQ(address.rfind("127.0.0.1:", 0), 0u) << "socket bound to " << address;
  }
}

TEST(DdsProfile, SettingsAreCheckedAtSetUp) {
  DdsSettings settings = dds_test_settings(151, "t151");
  settings.domain_id = 233;
  EXPECT_THROW(DdsParticipant(settings, "x"), InputError);
  settings = dds_test_settings(151, "/leading");
  EXPECT_THROW(DdsParticipant(settings, "x"), InputError);
  settings = dds_test_settings(151, "bad prefix");
  EXPECT_THROW(DdsParticipant(settings, "x"), InputError);
  settings = dds_test_settings(151, "t151");
  settings.profile_name = "no_such_profile";
  try {
    DdsParticipant participant(settings, "x");
    FAIL() << "an unknown profile name was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_profile"), std::string::npos);
  }
}

// What the fake loop's status reports as the logging thread's dropped rows.
constexpr uint64_t kFakeLogRecordsDropped = 7;

// A stand-in for the control loop: a thread of ours that ticks at 1 kHz (absolute deadlines),
// publishes a joint state and command each tick and a status every 20 ticks, and answers
// each request it takes with accepted + completed. With count_allocations it counts the heap
// allocations of its thread after warm_up ticks.
class FakeLoop {
 public:
  FakeLoop(runtime::ControllerIo& io, bool take_requests, int warm_up, bool count_allocations)
      : io_(io),
        take_requests_(take_requests),
        warm_up_(warm_up),
        count_allocations_(count_allocations),
        thread_([this] { run(); }) {}
  ~FakeLoop() { stop(); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  void set_take_requests(bool take) { take_requests_.store(take); }
  long allocations() const { return allocations_; }
  uint64_t ticks() const { return ticks_.load(); }
  uint64_t overruns() const { return overruns_.load(); }
  uint64_t requests_taken() const { return taken_.load(); }

 private:
  void run() {
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    runtime::JointStateSample state;
    state.joint_count = 7;
    runtime::JointCommandSample command;
    command.joint_count = 7;
    runtime::ControllerStatus status;
    status.loop.log_records_dropped = kFakeLogRecordsDropped;
    MotionRequest request;
    bool counting = false;
    for (uint64_t tick = 0; !stop_.load(); ++tick) {
      if (count_allocations_ && tick == static_cast<uint64_t>(warm_up_)) {
        helix::testing::begin_counting_this_thread();
        counting = true;
      }
      state.sequence = tick;
      state.time_s = static_cast<double>(tick) * 1e-3;
      state.q[0] = std::sin(state.time_s);
      command.sequence = tick;
      command.time_s = state.time_s;
      io_.publish_joint_state(state);
      io_.publish_joint_command(command);
      while (take_requests_.load() && io_.poll_request(request)) {
        taken_.fetch_add(1);
        MotionReply reply;
        reply.request_id = request.id;
        reply.kind = runtime::ReplyKind::kAccepted;
        io_.publish_reply(reply);
        reply.kind = runtime::ReplyKind::kCompleted;
        io_.publish_reply(reply);
      }
      if (tick % 20 == 0) {
        status.sequence = tick / 20;
        status.loop.ticks = tick;
        io_.publish_status(status);
      }
      ticks_.store(tick + 1);
      next.tv_nsec += 1000000;
      if (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      if (now.tv_sec > next.tv_sec || (now.tv_sec == next.tv_sec && now.tv_nsec > next.tv_nsec)) {
        overruns_.fetch_add(1);
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
    if (counting) allocations_ = helix::testing::end_counting_this_thread();
  }

  runtime::ControllerIo& io_;
  std::atomic<bool> take_requests_;
  int warm_up_;
  bool count_allocations_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> ticks_{0};
  std::atomic<uint64_t> overruns_{0};
  std::atomic<uint64_t> taken_{0};
  long allocations_ = -1;
  std::thread thread_;
};

MotionRequest move_joints_request(uint32_t id) {
  MotionRequest r;
  r.id = id;
  r.kind = runtime::RequestKind::kMoveJoints;
  r.joint_count = 7;
  r.q_target = {0.1, -0.2, 0.0, -1.5, 0.0, 1.5, 0.0, 0.0};
  return r;
}

// Replies for one id, in arrival order, waiting until `until` says enough or time runs out.
std::vector<MotionReply> replies_for(DdsClient& client, uint32_t id, size_t count,
                                     Seconds timeout) {
  std::vector<MotionReply> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  MotionReply reply;
  while (out.size() < count && std::chrono::steady_clock::now() < deadline) {
    if (client.next_reply(reply, Seconds(0.1)) && reply.request_id == id) out.push_back(reply);
  }
  return out;
}

TEST(DdsControllerIo, RequestReplyAndStreamsReachAClient) {
  const DdsSettings settings = dds_test_settings(152, "t152");
  DdsParticipant daemon_side(settings, "daemon");
  DdsControllerIo io(daemon_side);
  FakeLoop loop(io, true, 0, false);
  DdsParticipant client_side(settings, "client");
  DdsClient client(client_side, 64);
  ASSERT_TRUE(client.wait_for_daemon(kDiscoveryTimeout));

  ASSERT_EQ(client.send(move_joints_request(41)), SendStatus::kWritten);
  const auto replies = replies_for(client, 41, 2, Seconds(10));
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[0].kind, runtime::ReplyKind::kAccepted);
  EXPECT_EQ(replies[1].kind, runtime::ReplyKind::kCompleted);

  runtime::JointStateSample state;
  uint64_t stamp = 0;
  ASSERT_TRUE(client.next_state(state, stamp, Seconds(10)));
  EXPECT_EQ(state.joint_count, 7);
  EXPECT_GT(stamp, 0u);
  EXPECT_LE(stamp, monotonic_now_ns());
  runtime::ControllerStatus status;
  BridgeCounters counters;
  ASSERT_TRUE(client.next_status(status, counters, Seconds(10)));
  EXPECT_EQ(counters.rejected_requests, 0u);
  EXPECT_EQ(status.loop.log_records_dropped, kFakeLogRecordsDropped);
}

// Raw wire requests the plain type cannot hold (counts beyond its arrays, enumerators it does
// not know, waypoints on a topic that carries none): the bridge answers them itself with a
// reason, and the loop never sees them. Numbers the plain type can hold, non-finite ones
// included, are the controller's to judge (request_validation.hpp, the one validation; its
// test is Controller.BadRequestsAreRejectedWithTheirReason): the bridge passes them on unchanged.
TEST(DdsControllerIo, MalformedRequestsAreRejectedByTheBridgeWithAReason) {
  const DdsSettings settings = dds_test_settings(153, "t153");
  DdsParticipant daemon_side(settings, "daemon");
  DdsControllerIo io(daemon_side);
  FakeLoop loop(io, true, 0, false);
  DdsParticipant client_side(settings, "client");
  DdsClient client(client_side);
  fdds::DataWriter* raw = client_side.publisher().create_datawriter(
      &client_side.topic<msg::MotionRequestPubSubType>("motion_request"), request_writer_qos());
  ASSERT_NE(raw, nullptr);
  ASSERT_TRUE(client.wait_for_daemon(kDiscoveryTimeout));
  fdds::PublicationMatchedStatus matched;
  for (int i = 0; i < 2000 && matched.current_count == 0; ++i) {
    raw->get_publication_matched_status(matched);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(matched.current_count, 0);

  struct Case {
    uint32_t id;
    std::function<void(msg::MotionRequest&)> spoil;
    std::string reason;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {101, [](msg::MotionRequest& m) { m.kind(msg::REQUEST_EXECUTE_TRAJECTORY); },
       "execute_trajectory comes on the trajectory_request topic"},
      {102, [](msg::MotionRequest& m) { m.joint_count(9); }, "joint_count 9 exceeds 8"},
      {103, [](msg::MotionRequest& m) { m.ik_method(static_cast<msg::IkMethod>(42)); },
       "unknown IK method 42"},
      {104, [](msg::MotionRequest& m) { m.kind(static_cast<msg::RequestKind>(17)); },
       "unknown request kind 17"},
      {105, [](msg::MotionRequest& m) { m.wall_count(9); }, "wall_count 9 exceeds 8"},
  };
  const std::vector<std::function<void(msg::MotionRequest&)>> passed_on = {
      [&](msg::MotionRequest& m) { m.q_target()[2] = nan; },
      [&](msg::MotionRequest& m) { m.speed_scale(nan); },
      [&](msg::MotionRequest& m) {
        m.kind(msg::REQUEST_MOVE_POINT);
        m.wall_count(1);
        m.walls()[0].normal()[1] = std::numeric_limits<double>::infinity();
      },
      [&](msg::MotionRequest& m) {
        m.kind(msg::REQUEST_MOVE_POSE);
        m.T_target()[5] = nan;
      },
  };
  for (const Case& c : cases) {
    msg::MotionRequest wire;
    to_idl(move_joints_request(c.id), wire);
    c.spoil(wire);
    ASSERT_TRUE(raw->write(&wire));
  }
  uint32_t id = 200;
  for (const auto& spoil : passed_on) {
    msg::MotionRequest wire;
    to_idl(move_joints_request(++id), wire);
    spoil(wire);
    ASSERT_TRUE(raw->write(&wire));
  }
  for (const Case& c : cases) {
    const auto replies = replies_for(client, c.id, 1, Seconds(10));
    ASSERT_EQ(replies.size(), 1u) << "no reply to request " << c.id;
    EXPECT_EQ(replies[0].kind, runtime::ReplyKind::kRejected);
    EXPECT_NE(reason_text(replies[0].reason).find(c.reason), std::string::npos)
        << reason_text(replies[0].reason);
  }
  for (int i = 0; i < 2000 && loop.requests_taken() < passed_on.size(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(loop.requests_taken(), passed_on.size());
  EXPECT_EQ(io.rejected_requests(), cases.size());
  client_side.publisher().delete_datawriter(raw);
}

// Replies are volatile, so the bridge takes a request only once its reply writer has matched
// a reader of the asking participant, or after DdsControllerIo::kMatchWait: a participant
// with a request writer and no reply reader at all is still served, its requests in order.
TEST(DdsControllerIo, ARequestFromAClientWithoutAReplyReaderIsStillTakenInOrder) {
  const DdsSettings settings = dds_test_settings(158, "t158");
  DdsParticipant daemon_side(settings, "daemon");
  DdsControllerIo io(daemon_side);  // the test thread is its loop: the requests' one consumer
  DdsParticipant writer_side(settings, "writer-only");
  fdds::DataWriter* raw = writer_side.publisher().create_datawriter(
      &writer_side.topic<msg::MotionRequestPubSubType>("motion_request"), request_writer_qos());
  ASSERT_NE(raw, nullptr);
  fdds::PublicationMatchedStatus matched;
  for (int i = 0; i < 2000 && matched.current_count == 0; ++i) {
    raw->get_publication_matched_status(matched);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(matched.current_count, 0);
  constexpr uint32_t kRequests = 3;
  for (uint32_t id = 301; id < 301 + kRequests; ++id) {
    msg::MotionRequest wire;
    to_idl(move_joints_request(id), wire);
    ASSERT_TRUE(raw->write(&wire));
  }
  MotionRequest request;
  std::vector<uint32_t> taken;
  EXPECT_TRUE(eventually([&] {
    while (io.poll_request(request)) taken.push_back(request.id);
    return taken.size() >= kRequests;
  }));
  EXPECT_EQ(taken, (std::vector<uint32_t>{301, 302, 303}));
  EXPECT_EQ(io.rejected_requests(), 0u);
  writer_side.publisher().delete_datawriter(raw);
}

// A loop that takes nothing for a while: exactly the queue's capacity waits, every other
// request is rejected at once with "request queue full"; once the loop takes requests again
// it gets exactly the queued ones.
TEST(DdsControllerIo, AFloodBeyondTheQueueBoundIsRejectedNotQueued) {
  const DdsSettings settings = dds_test_settings(154, "t154");
  DdsParticipant daemon_side(settings, "daemon");
  DdsControllerIo io(daemon_side);
  FakeLoop loop(io, false, 0, false);
  DdsParticipant client_side(settings, "client");
  DdsClient client(client_side);
  ASSERT_TRUE(client.wait_for_daemon(kDiscoveryTimeout));

  constexpr uint32_t kSent = 200;
  for (uint32_t id = 1; id <= kSent; ++id) {
    ASSERT_EQ(client.send(move_joints_request(id)), SendStatus::kWritten);
  }
  std::set<uint32_t> rejected;
  MotionReply reply;
  const auto deadline = std::chrono::steady_clock::now() + Seconds(20);
  while (rejected.size() < kSent - DdsControllerIo::kRequestQueueCapacity &&
         std::chrono::steady_clock::now() < deadline) {
    if (!client.next_reply(reply, Seconds(0.1))) continue;
    ASSERT_EQ(reply.kind, runtime::ReplyKind::kRejected);
    EXPECT_EQ(reason_text(reply.reason), "busy, request queue full (capacity 16)");
    rejected.insert(reply.request_id);
  }
  EXPECT_EQ(rejected.size(), kSent - DdsControllerIo::kRequestQueueCapacity);
  // The queued ones are the first that arrived (reliable delivery keeps the order).
  for (uint32_t id = 1; id <= DdsControllerIo::kRequestQueueCapacity; ++id) {
    EXPECT_EQ(rejected.count(id), 0u) << id;
  }

  loop.set_take_requests(true);
  std::set<uint32_t> accepted;
  const auto deadline2 = std::chrono::steady_clock::now() + Seconds(20);
  while (accepted.size() < DdsControllerIo::kRequestQueueCapacity &&
         std::chrono::steady_clock::now() < deadline2) {
    if (client.next_reply(reply, Seconds(0.1)) && reply.kind == runtime::ReplyKind::kAccepted) {
      accepted.insert(reply.request_id);
    }
  }
  EXPECT_EQ(accepted.size(), DdsControllerIo::kRequestQueueCapacity);
  EXPECT_EQ(loop.requests_taken(), DdsControllerIo::kRequestQueueCapacity);
  EXPECT_EQ(io.rejected_requests(), kSent - DdsControllerIo::kRequestQueueCapacity);
}

// A daemon whose request reader is stalled: it holds 8 requests and refuses the rest. The
// client's KEEP_ALL writer keeps what was not acknowledged; once kRequestWriterHistory wait,
// the next write blocks for its max_blocking_time and fails as kQueueFull, which the client
// sees. What the reader refused shows in its sample-rejected status (helixd reports it as
// refused_requests); here Fast DDS 2.9.1 did not deliver those requests later even once the
// reader had room (30 s were tried), which is why the daemon's request history must never
// fill. Asserted without relying on that choice: every request written was taken, in order,
// or counted as refused.
TEST(DdsClient, AWriteTheDaemonCannotTakeFailsAsQueueFullAndRefusalsAreCounted) {
  const DdsSettings settings = dds_test_settings(157, "t157");
  DdsParticipant daemon_side(settings, "stalled-daemon");
  constexpr int kStalledHistory = 8;
  fdds::DataReaderQos qos = request_reader_qos();
  qos.resource_limits().max_samples = kStalledHistory;
  qos.resource_limits().max_samples_per_instance = kStalledHistory;
  qos.resource_limits().allocated_samples = kStalledHistory;
  fdds::DataReader* stalled = daemon_side.subscriber().create_datareader(
      &daemon_side.topic<msg::MotionRequestPubSubType>("motion_request"), qos);
  fdds::DataWriter* replies = daemon_side.publisher().create_datawriter(
      &daemon_side.topic<msg::MotionReplyPubSubType>("motion_reply"), reply_writer_qos());
  ASSERT_NE(stalled, nullptr);
  ASSERT_NE(replies, nullptr);
  DdsParticipant client_side(settings, "client");
  DdsClient client(client_side);
  ASSERT_TRUE(client.wait_for_endpoints(kDiscoveryTimeout));  // this side matched both ways

  uint32_t written = 0;
  SendStatus last = SendStatus::kWritten;
  while (last == SendStatus::kWritten && written <= 2 * kRequestWriterHistory) {
    last = client.send(move_joints_request(written + 1));
    if (last == SendStatus::kWritten) ++written;
  }
  EXPECT_EQ(last, SendStatus::kQueueFull);
  EXPECT_STREQ(to_string(last), "daemon request queue full");
  // What the reader acknowledged left the writer's history; the rest fills it exactly.
  EXPECT_GE(written, static_cast<uint32_t>(kRequestWriterHistory));
  EXPECT_LE(written, static_cast<uint32_t>(kRequestWriterHistory + kStalledHistory));

  msg::MotionRequest request;
  fdds::SampleInfo info;
  uint32_t taken = 0;
  uint32_t out_of_order = 0;
  fdds::SampleRejectedStatus refused;
  const auto deadline = std::chrono::steady_clock::now() + Seconds(3);
  while (std::chrono::steady_clock::now() < deadline) {
    while (stalled->take_next_sample(&request, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++taken;
      if (request.id() != taken) ++out_of_order;
    }
    ASSERT_EQ(stalled->get_sample_rejected_status(refused), ReturnCode_t::RETCODE_OK);
    if (taken + static_cast<uint32_t>(refused.total_count) >= written) break;
    stalled->wait_for_unread_message({0, 50000000});
  }
  std::printf("stalled reader: %u written, %u taken, %d refused\n", written, taken,
              refused.total_count);
  EXPECT_GE(taken, static_cast<uint32_t>(kStalledHistory));
  EXPECT_GE(taken + static_cast<uint32_t>(refused.total_count), written);
  EXPECT_LE(taken, written);
  EXPECT_EQ(out_of_order, 0u);
  daemon_side.publisher().delete_datawriter(replies);
  daemon_side.subscriber().delete_datareader(stalled);
}

// Matched endpoints on the client's side are not enough (the daemon may not have matched back,
// and a reply written then is lost): the client is ready when a daemon answers its ping. A
// participant with the daemon's endpoints but no bridge never answers.
TEST(DdsClient, ReadyOnlyWhenTheDaemonAnswersItsPing) {
  const DdsSettings settings = dds_test_settings(144, "t144");
  DdsParticipant silent_side(settings, "silent");
  fdds::DataReader* requests = silent_side.subscriber().create_datareader(
      &silent_side.topic<msg::MotionRequestPubSubType>("motion_request"), request_reader_qos());
  fdds::DataWriter* replies = silent_side.publisher().create_datawriter(
      &silent_side.topic<msg::MotionReplyPubSubType>("motion_reply"), reply_writer_qos());
  ASSERT_NE(requests, nullptr);
  ASSERT_NE(replies, nullptr);
  DdsParticipant client_side(settings, "client");
  DdsClient client(client_side);
  ASSERT_TRUE(client.wait_for_endpoints(kDiscoveryTimeout));
  EXPECT_FALSE(client.wait_for_daemon(Seconds(1.5)));
  silent_side.publisher().delete_datawriter(replies);
  silent_side.subscriber().delete_datareader(requests);

  DdsParticipant daemon_side(settings, "daemon");
  DdsControllerIo io(daemon_side);
  EXPECT_TRUE(client.wait_for_daemon(kDiscoveryTimeout));
  EXPECT_EQ(client.daemons_matched(), 1);
  // Pongs never show up as replies.
  MotionReply reply;
  EXPECT_FALSE(client.next_reply(reply, Seconds(0.3)));
  EXPECT_EQ(io.rejected_requests(), 0u);
}

// A wait ends soon after the interrupt flag is raised, and says so.
TEST(DdsClient, AnInterruptEndsAWait) {
  const DdsSettings settings = dds_test_settings(145, "t145");
  DdsParticipant client_side(settings, "client");
  DdsClient client(client_side);
  std::atomic<bool> interrupt{false};
  client.set_interrupt(&interrupt);
  std::thread raiser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    interrupt.store(true);
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(client.wait_for_daemon(Seconds(30)));
  const double took = Seconds(std::chrono::steady_clock::now() - start).count();
  raiser.join();
  EXPECT_TRUE(client.interrupted());
  EXPECT_LT(took, 5.0);  // 0.3 s plus one poll; the bound allows for a loaded machine
  runtime::ControllerStatus status;
  BridgeCounters counters;
  EXPECT_FALSE(client.next_status(status, counters, Seconds(30)));  // returns at once
}

// The loop thread's side of the bridge allocates nothing once running, while a client
// subscribes to everything and keeps sending requests.
TEST(DdsControllerIo, LoopThreadAllocatesNothingAfterWarmUpWithDdsRunning) {
  const DdsSettings settings = dds_test_settings(155, "t155");
  DdsParticipant daemon_side(settings, "daemon");
  DdsControllerIo io(daemon_side);
  DdsParticipant client_side(settings, "client");
  DdsClient client(client_side, 64);
  ASSERT_TRUE(client.wait_for_daemon(kDiscoveryTimeout));
  long allocations = -1;
  uint64_t taken = 0;
  {
    FakeLoop loop(io, true, 100, true);
    for (uint32_t id = 1; id <= 200; ++id) {
      client.send(move_joints_request(id));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    while (loop.ticks() < 1500) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    loop.stop();
    allocations = loop.allocations();
    taken = loop.requests_taken();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(taken, 0u);
}

// The counter the test above relies on does count on a thread of ours.
TEST(DdsControllerIo, AllocationCounterSeesAnAllocationOnAnOwnThread) {
  long counted = -1;
  std::thread([&] {
    helix::testing::begin_counting_this_thread();
    auto* p = new std::vector<double>(16);
    delete p;
    counted = helix::testing::end_counting_this_thread();
  }).join();
  EXPECT_GE(counted, 1);
}

}  // namespace
}  // namespace helix::dds
