// helixd as a process on loopback DDS, driven by helixctl (also a process) and by in-process
// DDS clients: every request kind, the daemon's reasons for bad input, the joint_state stream
// over 10 s, a flood from two clients, and the external-driver backend with helix-sim-driver.
// Each test runs its own helixd on its own DDS domain (160..169), so tests run in parallel.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "dds/dds_client.hpp"
#include "dds/dds_controller_io.hpp"
#include "dds/dds_participant.hpp"
#include "dds_test_support.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/robot_description.hpp"
#include "helix/model/robot_model_loader.hpp"

namespace helix::dds {
namespace {

using helix::testing::ChildProcess;
using helix::testing::CommandResult;
using helix::testing::dds_test_settings;
using helix::testing::kDiscoveryTimeout;
using helix::testing::read_text_file;
using helix::testing::run_command;
using runtime::MotionReply;
using runtime::MotionRequest;
using runtime::ReplyKind;
using Seconds = DdsClient::Seconds;

const std::string kBin = HELIX_BIN_DIR;
const std::string kSource = HELIX_SOURCE_DIR;
constexpr double kDeg = M_PI / 180.0;

// helixd on the default settings, but on the test's domain and prefix (and backend).
class Daemon {
 public:
  // instance: tells apart the files of two daemons started on one domain.
  Daemon(int domain_id, const std::string& prefix, const std::string& backend = "simulated",
         const std::string& instance = "")
      : settings_(dds_test_settings(domain_id, prefix)) {
    unsetenv("ROS_DOMAIN_ID");  // a ROS 2 shell's domain would move helixd off the test's domain
    const std::string dir = ::testing::TempDir() + "helixd_" + std::to_string(domain_id) + instance;
    std::filesystem::create_directories(dir);
    config_ = dir + "/helixd.yaml";
    log_ = dir + "/helixd.log";
    std::string yaml = read_text_file(kSource + "/config/helixd.yaml");
    yaml = std::regex_replace(yaml, std::regex("robot_model: *panda.yaml"),
                              "robot_model: " + kSource + "/config/panda.yaml");
    yaml = std::regex_replace(yaml, std::regex("backend: *simulated"), "backend: " + backend);
    if (backend == "external") {
      // A driver process descheduled for 50 ms on a loaded machine is not a lost arm here.
      yaml = std::regex_replace(yaml, std::regex("stale_state_timeout_s: *0\\.05"), "stale_state_timeout_s: 0.5");
    }
    yaml = std::regex_replace(yaml, std::regex("domain_id: *0"),
                              "domain_id: " + std::to_string(domain_id));
    yaml = std::regex_replace(yaml, std::regex("topic_prefix: *helix"), "topic_prefix: " + prefix);
    std::ofstream(config_) << yaml;
    process_ = std::make_unique<ChildProcess>(std::vector<std::string>{kBin + "/helixd", "--config", config_},
                                       log_);
  }
  const DdsSettings& settings() const { return settings_; }
  std::string ctl(const std::string& arguments) const {
    return kBin + "/helixctl --domain " + std::to_string(settings_.domain_id) + " --prefix " +
           settings_.topic_prefix + " --timeout 20 " + arguments;
  }
  bool running() { return process_->running(); }
  int stop() { return process_->stop(); }
  ChildProcess& process() { return *process_; }
  std::string log() const { return read_text_file(log_); }

 private:
  DdsSettings settings_;
  std::string config_;
  std::string log_;
  std::unique_ptr<ChildProcess> process_;
};

std::string numbers(const double* values, int count) {
  std::ostringstream out;
  out.precision(17);
  for (int i = 0; i < count; ++i) out << (i ? " " : "") << values[i];
  return out.str();
}

TEST(HelixdOverDds, HelixctlDrivesEveryRequestKind) {
  Daemon daemon(160, "t160");
  CommandResult r = run_command(daemon.ctl("status"));
  ASSERT_EQ(r.exit_code, 0) << r.output << daemon.log();
  EXPECT_NE(r.output.find("state idle"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("log rows dropped 0\n"), std::string::npos) << r.output;  // no --log

  r = run_command(daemon.ctl("move-joints --deg 10 -10 5 -100 0 95 10"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("completed"), std::string::npos) << r.output;
  r = run_command(daemon.ctl("state"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("q 0.17"), std::string::npos) << r.output;  // 10 deg

  // move_pose to the tool pose of a known q: the chapter 3 start pose, back from the above.
  const RobotDescription robot = config::load_robot_model(kSource + "/config/panda.yaml");
  const ArmModel<7> model = make_arm_model<7>(robot, "cylinder");
  JointVector<7> q;
  q << 0, 0, 0, -90 * kDeg, 0, 90 * kDeg, 0;
  const Eigen::Matrix4d T = fk(model, q);
  Eigen::Matrix<double, 4, 4, Eigen::RowMajor> T_row = T;
  r = run_command(daemon.ctl("move-pose --method dls " + numbers(T_row.data(), 16)));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("completed"), std::string::npos) << r.output;

  // move_point: 3 cm down and forward from the start, above a floor the start is above.
  const Eigen::Vector3d p = T.block<3, 1>(0, 3) + Eigen::Vector3d(0.03, 0.0, -0.03);
  r = run_command(daemon.ctl("move-point " + numbers(p.data(), 3) + " --wall 0 0 1 0 0 0.05"));
  if (r.output.find("not available in this build") == std::string::npos) {
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("completed"), std::string::npos) << r.output;
  } else {
    EXPECT_EQ(r.exit_code, 1);  // the daemon's reason, passed through
    std::cerr << "note: move_point is not built in this tree: " << r.output;
  }

  for (const std::string kind : {"stop", "hold"}) {
    r = run_command(daemon.ctl(kind));
    EXPECT_EQ(r.exit_code, 0) << kind << ": " << r.output;
    EXPECT_NE(r.output.find("completed"), std::string::npos) << r.output;
  }
  r = run_command(daemon.ctl("recover"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("nothing to recover"), std::string::npos) << r.output;
  // Every move above planned inside the limits by itself: the enforcer, which counts every
  // command it changes, never had to cut one. Read from the wire, as an operator would.
  r = run_command(daemon.ctl("status"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("enforcer cuts 0\n"), std::string::npos) << r.output;
  // And the stream sent to the arm passed Franka's own checks at every tick.
  EXPECT_NE(r.output.find("signal violations 0\n"), std::string::npos) << r.output;
  r = run_command(daemon.ctl("--no-wait move-joints --deg 0 0 0 -90 0 90 0"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("accepted"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("completed"), std::string::npos) << r.output;
  EXPECT_TRUE(daemon.running());
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
}

// helixctl run-trajectory: a timed CSV followed (ros2_control's interpolation), an untimed one
// timed by helix, a refusal before the arm moves naming the waypoint and joint, a file error
// with its line, a wrong joint count; the stream stays within Franka's checks throughout.
TEST(HelixdOverDds, HelixctlRunsTrajectoryFiles) {
  Daemon daemon(165, "t165");
  const std::string dir = ::testing::TempDir() + "helixd_165/";
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + name) << text;
    return dir + name;
  };
  const std::string timed = write("timed.csv",
                                  "t,q1,q2,q3,q4,q5,q6,q7,dq1,dq2,dq3,dq4,dq5,dq6,dq7\n"
                                  "1.0,0.2,0,0,-1.5,0,1.6,0,0.1,0,0,0,0,0,0\n"
                                  "2.0,0.3,0.1,0,-1.4,0,1.7,0.1,0,0,0,0,0,0,0\n");
  CommandResult r = run_command(daemon.ctl("run-trajectory " + timed));
  ASSERT_EQ(r.exit_code, 0) << r.output << daemon.log();
  EXPECT_NE(r.output.find("execute_trajectory"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("completed (2 waypoints in 2.0000 s (as timed))"), std::string::npos) << r.output;
  r = run_command(daemon.ctl("state"));
  const size_t q_at = r.output.find(" q ");
  ASSERT_NE(q_at, std::string::npos) << r.output;
  EXPECT_NEAR(std::stod(r.output.substr(q_at + 3)), 0.3, 1e-3) << r.output;  // the last waypoint's q1

  const std::string untimed = write("untimed.csv", "q1,q2,q3,q4,q5,q6,q7\n0,0,0,-1.5707963,0,1.5707963,0\n");
  r = run_command(daemon.ctl("run-trajectory --speed 0.5 " + untimed));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("timed by helix, jerk-limited"), std::string::npos) << r.output;

  // A dense untimed path with --blend: most interior waypoints passed within 0.01 rad.
  std::string dense = "q1,q2,q3,q4,q5,q6,q7\n";
  for (int k = 1; k <= 40; ++k) {
    dense += std::to_string(0.005 * k) + ",0,0,-1.5707963,0," + std::to_string(1.5707963 + 0.002 * k * k / 40.0) +
             ",0\n";
  }
  const std::string dense_file = write("dense.csv", dense);
  r = run_command(daemon.ctl("run-trajectory --blend 0.01 " + dense_file));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("completed (40 waypoints in "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" blended, within "), std::string::npos) << r.output;
  // A blend for a timed file, and one beyond its range: bad input, the daemon never asked.
  r = run_command(daemon.ctl("run-trajectory --blend 0.01 " + timed));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'--blend': applies to untimed waypoints of positions only (this file has a t column)"),
            std::string::npos)
      << r.output;
  r = run_command(daemon.ctl("run-trajectory --blend 0.7 " + untimed));
  EXPECT_EQ(r.exit_code, 2) << r.output;

  const std::string soon = write("soon.csv", "t,q1,q2,q3,q4,q5,q6,q7\n0.05,1,0,0,-1.5707963,0,1.5707963,0\n");
  r = run_command(daemon.ctl("run-trajectory " + soon));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("refused before moving: first_waypoint_unreachable at waypoint 1 of 1, joint 1"), std::string::npos)
      << r.output;

  const std::string six = write("six.csv", "t,q1,q2,q3,q4,q5,q6\n1,0,0,0,-1.5,0,1.5\n");
  r = run_command(daemon.ctl("run-trajectory " + six));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the waypoints have 6 joints, the arm has 7"), std::string::npos) << r.output;

  const std::string bad = write("bad.csv", "t,q1,q2,q3,q4,q5,q6,q7\n1,0,0,0,x,0,1.5,0\n");
  r = run_command(daemon.ctl("run-trajectory " + bad));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.csv:2"), std::string::npos) << r.output;

  r = run_command(daemon.ctl("status"));
  EXPECT_NE(r.output.find("enforcer cuts 0\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("signal violations 0\n"), std::string::npos) << r.output;
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
}

TEST(HelixdOverDds, RejectionsCarryTheDaemonsReasonAndANonZeroExit) {
  Daemon daemon(161, "t161");
  ASSERT_EQ(run_command(daemon.ctl("status")).exit_code, 0) << daemon.log();
  struct Case {
    std::string arguments;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {"move-joints 0 0 0", "wrong joint count"},
      {"move-joints --deg 200 0 0 -90 0 90 0", "outside joint 1's limits"},
      // The start pose's tool tip is about 0.6 m above the floor: a wall whose allowed side
      // is below z = 0 is violated by the start.
      {"move-point 0.3 0 0.5 --wall 0 0 -1 0 0 0", "start violates wall 0"},
  };
  for (const Case& c : cases) {
    const CommandResult r = run_command(daemon.ctl(c.arguments));
    EXPECT_EQ(r.exit_code, 1) << c.arguments << ": " << r.output;
    EXPECT_NE(r.output.find("rejected"), std::string::npos) << c.arguments << ": " << r.output;
    EXPECT_NE(r.output.find(c.reason), std::string::npos) << c.arguments << ": " << r.output;
  }
  // An unknown IK method never leaves helixctl; on the wire the bridge rejects it.
  CommandResult r = run_command(daemon.ctl("move-pose --method magic --xyz 0.4 0 0.4"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("magic"), std::string::npos) << r.output;
  DdsParticipant participant(daemon.settings(), "test-client");
  DdsClient client(participant);
  ASSERT_TRUE(client.wait_for_daemon(kDiscoveryTimeout));
  MotionRequest request;
  request.id = 7001;
  request.kind = runtime::RequestKind::kMovePose;
  request.ik_method = static_cast<runtime::IkMethod>(42);
  request.T_target = {1, 0, 0, 0.4, 0, 1, 0, 0, 0, 0, 1, 0.4, 0, 0, 0, 1};
  ASSERT_EQ(client.send(request), SendStatus::kWritten);
  MotionReply reply;
  bool answered = false;
  const auto deadline = std::chrono::steady_clock::now() + Seconds(20);
  while (!answered && std::chrono::steady_clock::now() < deadline) {
    answered = client.next_reply(reply, Seconds(0.1)) && reply.request_id == 7001;
  }
  ASSERT_TRUE(answered);
  EXPECT_EQ(reply.kind, ReplyKind::kRejected);
  EXPECT_NE(reason_text(reply.reason).find("unknown IK method 42"), std::string::npos);

  // Ids from kFirstDaemonRequestId on are helixd's own (its ROS 2 trajectories'): a client's
  // request with one is rejected, so its replies are never counted as a ROS 2 trajectory's.
  MotionRequest reserved;
  reserved.id = dds::kFirstDaemonRequestId + 5;
  reserved.kind = runtime::RequestKind::kHold;
  ASSERT_EQ(client.send(reserved), SendStatus::kWritten);
  answered = false;
  const auto reserved_deadline = std::chrono::steady_clock::now() + Seconds(20);
  while (!answered && std::chrono::steady_clock::now() < reserved_deadline) {
    answered = client.next_reply(reply, Seconds(0.1)) && reply.request_id == reserved.id;
  }
  ASSERT_TRUE(answered);
  EXPECT_EQ(reply.kind, ReplyKind::kRejected);
  EXPECT_NE(reason_text(reply.reason).find("are helixd's own"), std::string::npos) << reason_text(reply.reason);
  r = run_command(daemon.ctl("status"));
  EXPECT_NE(r.output.find("ros2 trajectories refused 0 replaced or stopped 0\n"), std::string::npos) << r.output;

  r = run_command(kBin + "/helixctl --domain 169 --prefix nobody --timeout 1 status");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("no helixd answered on domain 169 prefix nobody within 1 s (a secure daemon refuses "
                          "unauthenticated clients: give --profile)"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(daemon.running());
}

// joint_state is BEST_EFFORT / KEEP_LAST 1 by design: a sample may be lost when the
// receiving socket buffer or the bridge's queue (64 samples) overflows, which on loopback
// happens only when a process is descheduled for longer than that (a loaded 2-core box).
// The consumer keeps 256 samples so its own reading is never the cause. Allowed: at most
// 1% of the samples lost; the number is printed.
TEST(HelixdOverDds, JointStateSequenceNumbersAreConsecutiveOverTenSeconds) {
  Daemon daemon(162, "t162");
  DdsParticipant participant(daemon.settings(), "test-consumer");
  DdsClient client(participant, 256);
  ASSERT_TRUE(client.wait_for_streams(kDiscoveryTimeout)) << daemon.log();
  runtime::JointStateSample state;
  uint64_t stamp = 0;
  ASSERT_TRUE(client.next_state(state, stamp, Seconds(20)));
  uint64_t first = state.sequence;
  uint64_t last = first;
  uint64_t received = 1;
  uint64_t lost = 0;
  uint64_t out_of_order = 0;
  const auto end = std::chrono::steady_clock::now() + Seconds(10);
  while (std::chrono::steady_clock::now() < end) {
    if (!client.next_state(state, stamp, Seconds(0.5))) continue;
    ++received;
    if (state.sequence <= last) {
      ++out_of_order;
      continue;
    }
    lost += state.sequence - last - 1;
    last = state.sequence;
  }
  std::printf("joint_state over 10 s: %llu received, %llu lost, %llu out of order\n",
              static_cast<unsigned long long>(received), static_cast<unsigned long long>(lost),
              static_cast<unsigned long long>(out_of_order));
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_GT(received, 5000u);  // 1 kHz for 10 s, with room for a slow machine
  EXPECT_LE(lost * 100, received) << lost << " of " << received + lost << " lost";
  EXPECT_EQ(last - first + 1, received + lost);
}

// What one flooding client saw: per request, how its write ended and the replies it got.
struct FloodClient {
  std::unique_ptr<DdsParticipant> participant;
  std::unique_ptr<DdsClient> client;
  uint32_t base = 0;                      // request ids base + 1 .. base + count
  std::vector<SendStatus> sent;           // by index id - base - 1
  std::vector<int> first_replies;         // accepted or rejected replies, by index
  std::vector<int> later_replies;         // completed or failed, by index
  uint32_t accepted = 0;
  uint32_t rejected = 0;
  uint32_t rejected_busy = 0;             // "busy, request queue full (capacity 16)"
  uint32_t empty_reasons = 0;
  // By index, steady-clock ns. Atomic: the reply reader reads it after the reply arrives,
  // which DDS orders after the write, but through sockets no memory model sees.
  std::vector<std::atomic<int64_t>> written_at_ns;
  std::vector<double> first_reply_delay_s;  // first reply's arrival - its write, in arrival order
  std::chrono::steady_clock::time_point last_write{};
  std::chrono::steady_clock::time_point last_first_reply{};
  std::atomic<bool> writing{true};
};

// The flood's size and reply bound, from the environment for experiments (a sustained
// 2 x 20000 flood: HELIX_FLOOD_REQUESTS=20000); CI runs the defaults.
uint32_t flood_setting(const char* name, uint32_t fallback) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  const unsigned long value = std::strtoul(text, nullptr, 10);
  return value > 0 && value <= 1000000 ? static_cast<uint32_t>(value) : fallback;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<size_t>(p * static_cast<double>(values.size() - 1))];
}

// Two clients each write 2000 requests at 10 kHz (every 100 us on absolute deadlines; the
// writes block when flow control holds them, so the rate is an upper bound). Every 8th is a
// move_joints with a NaN the controller rejects, the rest are holds. Asserted: every write
// returned either OK or an error the client saw (SendStatus); every request written got exactly
// one first reply (accepted, or rejected with a non-empty reason) within 20 s of the last write,
// so none is missing; the loop kept ticking (at least half the ticks its rate gives over the
// flood: the count and the overruns are printed, not asserted as timing); the bridge rejected
// with "busy" when its 16-deep queue was full; helixd survives and serves a move afterwards.
// Printed too: how late the first replies came, and how long a new helixctl status, hold and
// move-joints take after the flood. HELIX_FLOOD_REQUESTS / HELIX_FLOOD_REPLY_BOUND_S scale it
// for experiments (2 x 20000 can fill the daemon's request reader: refused_requests > 0).
TEST(HelixdOverDds, AFloodFromTwoClientsIsAnsweredAndTheLoopKeepsItsRate) {
  Daemon daemon(163, "t163");
  ASSERT_EQ(run_command(daemon.ctl("status")).exit_code, 0) << daemon.log();
  DdsParticipant observer_side(daemon.settings(), "test-observer");
  DdsClient observer(observer_side);
  runtime::ControllerStatus before;
  runtime::ControllerStatus after;
  BridgeCounters counters_before;
  BridgeCounters counters;

  constexpr int kClients = 2;
  const uint32_t kPerClient = flood_setting("HELIX_FLOOD_REQUESTS", 2000);
  // After the client's last write.
  const auto kReplyBound = std::chrono::seconds(flood_setting("HELIX_FLOOD_REPLY_BOUND_S", 20));
  std::array<FloodClient, kClients> clients;
  for (int c = 0; c < kClients; ++c) {
    FloodClient& fc = clients[c];
    fc.participant =
        std::make_unique<DdsParticipant>(daemon.settings(), "flood-" + std::to_string(c));
    fc.client = std::make_unique<DdsClient>(*fc.participant);
    fc.base = static_cast<uint32_t>(c + 1) << 24;
    fc.sent.assign(kPerClient, SendStatus::kFailed);
    fc.first_replies.assign(kPerClient, 0);
    fc.later_replies.assign(kPerClient, 0);
    fc.written_at_ns = std::vector<std::atomic<int64_t>>(kPerClient);
    fc.first_reply_delay_s.reserve(kPerClient);
    ASSERT_TRUE(fc.client->wait_for_daemon(kDiscoveryTimeout));
  }
  ASSERT_TRUE(observer.next_status(before, counters_before, Seconds(20)));
  const auto flood_start = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (FloodClient& fc : clients) {
    threads.emplace_back([&fc, kPerClient] {  // writer
      MotionRequest hold;
      hold.kind = runtime::RequestKind::kHold;
      MotionRequest bad;
      bad.kind = runtime::RequestKind::kMoveJoints;
      bad.joint_count = 7;
      bad.q_target.fill(0.0);
      bad.q_target[3] = std::numeric_limits<double>::quiet_NaN();
      auto next = std::chrono::steady_clock::now();
      for (uint32_t i = 0; i < kPerClient; ++i) {
        MotionRequest& request = i % 8 == 7 ? bad : hold;
        request.id = fc.base + i + 1;
        fc.written_at_ns[i].store(std::chrono::steady_clock::now().time_since_epoch().count(),
                                  std::memory_order_release);
        fc.sent[i] = fc.client->send(request);
        next += std::chrono::microseconds(100);
        std::this_thread::sleep_until(next);
      }
      fc.last_write = std::chrono::steady_clock::now();
      fc.writing.store(false);
    });
    threads.emplace_back([&fc, kReplyBound, kPerClient] {  // reply reader
      MotionReply reply;
      uint32_t answered = 0;
      uint32_t written = 0;
      std::chrono::steady_clock::time_point deadline{};
      while (true) {
        if (!fc.writing.load()) {
          if (deadline == std::chrono::steady_clock::time_point{}) {  // the writes are final
            deadline = std::chrono::steady_clock::now() + kReplyBound;
            for (SendStatus s : fc.sent) written += s == SendStatus::kWritten ? 1 : 0;
          }
          if (answered >= written || std::chrono::steady_clock::now() > deadline) break;
        }
        if (!fc.client->next_reply(reply, Seconds(0.05))) continue;
        const uint32_t index = reply.request_id - fc.base - 1;
        if (reply.request_id <= fc.base || index >= kPerClient) continue;  // the other's
        if (reply.kind == ReplyKind::kAccepted || reply.kind == ReplyKind::kRejected) {
          if (fc.first_replies[index]++ == 0) {
            ++answered;
            fc.last_first_reply = std::chrono::steady_clock::now();
            fc.first_reply_delay_s.push_back(
                1e-9 * static_cast<double>(fc.last_first_reply.time_since_epoch().count() -
                                           fc.written_at_ns[index].load(std::memory_order_acquire)));
          }
          if (reply.kind == ReplyKind::kAccepted) {
            ++fc.accepted;
          } else {
            ++fc.rejected;
            const std::string reason = reason_text(reply.reason);
            if (reason.empty()) ++fc.empty_reasons;
            if (reason.find("busy, request queue full (capacity 16)") != std::string::npos) {
              ++fc.rejected_busy;
            }
          }
        } else {
          ++fc.later_replies[index];
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  const double flood_s =
      Seconds(std::chrono::steady_clock::now() - flood_start).count();
  ASSERT_TRUE(observer.next_status(after, counters, Seconds(20)));

  uint32_t total_missing = 0;
  for (int c = 0; c < kClients; ++c) {
    const FloodClient& fc = clients[c];
    uint32_t written = 0;
    uint32_t queue_full = 0;
    uint32_t failed = 0;
    uint32_t missing = 0;
    uint32_t duplicated = 0;
    uint32_t answered_unwritten = 0;
    uint32_t completed = 0;
    for (uint32_t i = 0; i < kPerClient; ++i) {
      completed += static_cast<uint32_t>(fc.later_replies[i]);
      switch (fc.sent[i]) {
        case SendStatus::kWritten:
          ++written;
          if (fc.first_replies[i] == 0) ++missing;
          if (fc.first_replies[i] > 1) ++duplicated;
          break;
        case SendStatus::kQueueFull:
          ++queue_full;
          if (fc.first_replies[i] != 0) ++answered_unwritten;
          break;
        case SendStatus::kFailed:
          ++failed;
          if (fc.first_replies[i] != 0) ++answered_unwritten;
          break;
      }
    }
    std::printf(
        "flood client %d: %u sent, %u written OK, %u write errors (%u daemon request queue "
        "full, %u other); replies: %u accepted, %u rejected (%u busy, queue full), %u "
        "completed/failed; %u missing, %u duplicated; Fast DDS reports %d replies lost\n",
        c, kPerClient, written, queue_full + failed, queue_full, failed, fc.accepted,
        fc.rejected, fc.rejected_busy, completed, missing, duplicated, fc.client->replies_lost());
    const double writing_s = Seconds(fc.last_write - flood_start).count();
    const double last_reply_after_s =
        fc.last_first_reply == std::chrono::steady_clock::time_point{}
            ? 0.0
            : Seconds(fc.last_first_reply - fc.last_write).count();
    std::printf(
        "flood client %d: writing took %.2f s; first reply after its write: p50 %.3f s, p99 "
        "%.3f s, max %.3f s; last first reply %.3f s after the last write\n",
        c, writing_s, percentile(fc.first_reply_delay_s, 0.5),
        percentile(fc.first_reply_delay_s, 0.99), percentile(fc.first_reply_delay_s, 1.0),
        last_reply_after_s);
    EXPECT_EQ(written + queue_full + failed, kPerClient);
    EXPECT_EQ(failed, 0u);  // a full queue is the only error a flood may cause
    EXPECT_GT(written, 0u);
    EXPECT_EQ(missing, 0u) << "client " << c << ": written requests without a reply";
    EXPECT_EQ(duplicated, 0u);
    EXPECT_EQ(answered_unwritten, 0u);  // a failed write never reaches the daemon
    EXPECT_EQ(fc.empty_reasons, 0u);
    EXPECT_EQ(fc.accepted + fc.rejected, written);
    total_missing += missing;
  }
  const uint64_t ticks = after.loop.ticks - before.loop.ticks;
  const uint64_t overruns = after.loop.overruns - before.loop.overruns;
  const double expected_ticks = flood_s * 1000.0;  // config/helixd.yaml: rate_hz 1000
  std::printf(
      "loop during the flood (%.2f s): %llu ticks (%.0f at 1 kHz), %llu overruns; bridge "
      "rejected %llu, dropped %llu samples, refused %llu requests; %u replies missing\n",
      flood_s, static_cast<unsigned long long>(ticks), expected_ticks,
      static_cast<unsigned long long>(overruns),
      static_cast<unsigned long long>(counters.rejected_requests - counters_before.rejected_requests),
      static_cast<unsigned long long>(counters.dropped_samples - counters_before.dropped_samples),
      static_cast<unsigned long long>(counters.refused_requests - counters_before.refused_requests),
      total_missing);
  EXPECT_GT(static_cast<double>(ticks), 0.5 * expected_ticks);
  EXPECT_GT(counters.rejected_requests, counters_before.rejected_requests);  // bounded queue
  EXPECT_EQ(counters.refused_requests, counters_before.refused_requests);  // the reader never filled
  EXPECT_TRUE(daemon.running());
  // Printed, not asserted (timing): how long a new helixctl takes right after the flood.
  auto ctl_start = std::chrono::steady_clock::now();
  CommandResult r = run_command(daemon.ctl("status"));
  std::printf("helixctl status after the flood: %.2f s\n",
              Seconds(std::chrono::steady_clock::now() - ctl_start).count());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  ctl_start = std::chrono::steady_clock::now();
  r = run_command(daemon.ctl("hold"));
  std::printf("helixctl hold after the flood: %.2f s\n",
              Seconds(std::chrono::steady_clock::now() - ctl_start).count());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  ctl_start = std::chrono::steady_clock::now();
  r = run_command(daemon.ctl("move-joints --deg 5 0 0 -90 0 90 0"));
  std::printf("helixctl move-joints after the flood: %.2f s\n",
              Seconds(std::chrono::steady_clock::now() - ctl_start).count());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
}

// backend: external: helixd drives helix-sim-driver over <prefix>/driver/... topics.
TEST(HelixdOverDds, ExternalDriverBackendFollowsTheCommands) {
  const DdsSettings settings = dds_test_settings(164, "t164");
  ChildProcess driver({kBin + "/helix-sim-driver", "--domain", "164", "--prefix", "t164"},
               ::testing::TempDir() + "sim_driver_164.log");
  Daemon daemon(164, "t164", "external");
  CommandResult r = run_command(daemon.ctl("status"));
  ASSERT_EQ(r.exit_code, 0) << r.output << daemon.log();
  r = run_command(daemon.ctl("move-joints --deg 10 0 0 -90 0 90 0"));
  EXPECT_EQ(r.exit_code, 0) << r.output << daemon.log();
  r = run_command(daemon.ctl("state"));
  EXPECT_NE(r.output.find("q 0.17"), std::string::npos) << r.output;
  EXPECT_TRUE(driver.running());
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
  EXPECT_EQ(driver.stop(), 0);
}

// Reads helixd's joint_state (the driver's measured q, passed through) for `seconds` and
// returns the largest distance of joint `joint` from `q_rad`; -1 if nothing arrived.
double max_distance_of_joint(DdsClient& client, int joint, double q_rad, double seconds) {
  runtime::JointStateSample state;
  uint64_t stamp = 0;
  double worst = -1.0;
  const auto end = std::chrono::steady_clock::now() + Seconds(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (!client.next_state(state, stamp, Seconds(0.2))) continue;
    worst = std::max(worst, std::abs(state.q[static_cast<size_t>(joint)] - q_rad));
  }
  return worst;
}

// The sequence that once moved joint 1 by 100 deg in 40 ms while the daemon said "fault":
// the driver is killed (-9) after a move and restarted at another pose; the command must
// start again from the new pose, and nothing may move until recover.
TEST(HelixdOverDds, ADriverRestartedAtAnotherPoseIsNeverPulledBackToTheOldCommand) {
  const DdsSettings settings = dds_test_settings(140, "t140");
  auto driver = std::make_unique<ChildProcess>(
      std::vector<std::string>{kBin + "/helix-sim-driver", "--domain", "140", "--prefix", "t140"},
      ::testing::TempDir() + "sim_driver_140a.log");
  Daemon daemon(140, "t140", "external");
  CommandResult r = run_command(daemon.ctl("move-joints --deg 10 0 0 -90 0 90 0"));
  ASSERT_EQ(r.exit_code, 0) << r.output << daemon.log();
  driver->kill_hard();
  // The daemon notices within its stale timeout (50 ms).
  bool faulted = false;
  for (int i = 0; i < 100 && !faulted; ++i) {
    r = run_command(daemon.ctl("status"));
    faulted = r.output.find("state fault") != std::string::npos;
    if (!faulted) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(faulted) << r.output;
  EXPECT_NE(r.output.find("no joint state from the arm"), std::string::npos) << r.output;

  // Recover is refused while the arm sends nothing.
  r = run_command(daemon.ctl("recover"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("recover once it answers"), std::string::npos) << r.output;

  const double q1_new = 110.0 * kDeg;  // 100 deg from the old command
  driver = std::make_unique<ChildProcess>(
      std::vector<std::string>{kBin + "/helix-sim-driver", "--domain", "140", "--prefix", "t140",
                               "--q0-deg", "110", "0", "0", "-90", "0", "90", "0"},
      ::testing::TempDir() + "sim_driver_140b.log");
  DdsParticipant participant(settings, "test-watcher");
  DdsClient watcher(participant, 64);
  ASSERT_TRUE(watcher.wait_for_streams(kDiscoveryTimeout));
  // helixd repeats the last good sample while the arm is silent: wait for the new driver's.
  runtime::JointStateSample state;
  uint64_t stamp = 0;
  bool new_driver_seen = false;
  const auto give_up = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  while (!new_driver_seen && std::chrono::steady_clock::now() < give_up) {
    new_driver_seen = watcher.next_state(state, stamp, Seconds(0.2)) && std::abs(state.q[0] - q1_new) < 1e-3;
  }
  ASSERT_TRUE(new_driver_seen) << "helixd never passed on the restarted driver's state";
  // Two seconds in fault with the new driver: joint 1 stays where the driver started it.
  const double drift = max_distance_of_joint(watcher, 0, q1_new, 2.0);
  ASSERT_GE(drift, 0.0) << "no joint_state from helixd";
  EXPECT_LT(drift, 1e-6) << "joint 1 moved " << drift << " rad in fault";
  r = run_command(daemon.ctl("status"));
  EXPECT_NE(r.output.find("state fault"), std::string::npos) << r.output;

  r = run_command(daemon.ctl("recover"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const double after_recover = max_distance_of_joint(watcher, 0, q1_new, 1.0);
  EXPECT_LT(after_recover, 1e-6) << "joint 1 moved " << after_recover << " rad after recover";
  r = run_command(daemon.ctl("move-joints --deg 100 0 0 -90 0 90 0"));
  EXPECT_EQ(r.exit_code, 0) << r.output << daemon.log();
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
  EXPECT_EQ(driver->stop(), 0);
}

// A daemon stopped mid-move (SIGSTOP for a second, then SIGCONT) left the arm uncommanded for
// a second but counted one overrun and moved on: it must fault, brake, and wait for recover.
TEST(HelixdOverDds, ALoopStoppedForASecondFaultsAndRecovers) {
  Daemon daemon(146, "t146");
  CommandResult r = run_command(daemon.ctl("status"));
  ASSERT_EQ(r.exit_code, 0) << r.output << daemon.log();
  ChildProcess move({kBin + "/helixctl", "--domain", "146", "--prefix", "t146", "--timeout", "30", "move-joints",
                     "--speed", "0.1", "--deg", "60", "0", "0", "-90", "0", "90", "0"},
                    ::testing::TempDir() + "helixctl_146_move.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // discovered, accepted, moving
  daemon.process().signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  daemon.process().signal(SIGCONT);
  const std::optional<int> move_exit = move.wait_exit(std::chrono::seconds(30));
  ASSERT_TRUE(move_exit.has_value());
  EXPECT_EQ(*move_exit, 1) << move.log();
  r = run_command(daemon.ctl("status"));
  EXPECT_NE(r.output.find("state fault"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the arm went uncommanded"), std::string::npos) << r.output << daemon.log();
  r = run_command(daemon.ctl("move-joints --deg 0 0 0 -90 0 90 0"));
  EXPECT_EQ(r.exit_code, 1) << r.output;  // refused in fault
  r = run_command(daemon.ctl("recover"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run_command(daemon.ctl("move-joints --deg 0 0 0 -90 0 90 0"));
  EXPECT_EQ(r.exit_code, 0) << r.output << daemon.log();
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
}

// Ctrl-C during a move stops the arm (a stop request, then the wait for rest), as every robot
// CLI does; --no-stop-on-interrupt leaves the move running.
TEST(HelixdOverDds, CtrlCDuringAMoveStopsTheArm) {
  Daemon daemon(147, "t147");
  CommandResult r = run_command(daemon.ctl("status"));
  ASSERT_EQ(r.exit_code, 0) << r.output << daemon.log();
  const std::vector<std::string> slow_move = {kBin + "/helixctl", "--domain", "147", "--prefix", "t147", "--timeout", "30",
                                              "move-joints", "--speed", "0.1", "--deg", "60", "0", "0", "-90", "0", "90", "0"};
  {
    ChildProcess move(slow_move, ::testing::TempDir() + "helixctl_147_move.log");
    ASSERT_TRUE(move.wait_for_log("accepted", std::chrono::seconds(20))) << move.log();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    move.signal(SIGINT);
    const std::optional<int> exit = move.wait_exit(std::chrono::seconds(20));
    ASSERT_TRUE(exit.has_value()) << move.log();
    EXPECT_EQ(*exit, 1) << move.log();
    EXPECT_NE(move.log().find("helixctl: interrupted: stopping the arm"), std::string::npos) << move.log();
    EXPECT_NE(move.log().find("helixctl: stopped: the arm is at rest (state holding)"), std::string::npos) << move.log();
  }
  r = run_command(daemon.ctl("status"));
  EXPECT_NE(r.output.find("state holding"), std::string::npos) << r.output;
  r = run_command(daemon.ctl("state"));
  EXPECT_EQ(r.output.find("q 1.04"), std::string::npos) << "reached 60 deg: never stopped\n" << r.output;

  std::vector<std::string> keep_going = slow_move;
  keep_going.insert(keep_going.begin() + 7, "--no-stop-on-interrupt");
  ChildProcess move(keep_going, ::testing::TempDir() + "helixctl_147_keep.log");
  ASSERT_TRUE(move.wait_for_log("accepted", std::chrono::seconds(20))) << move.log();
  move.signal(SIGINT);
  const std::optional<int> exit = move.wait_exit(std::chrono::seconds(20));
  ASSERT_TRUE(exit.has_value());
  EXPECT_EQ(*exit, 1);
  EXPECT_NE(move.log().find("interrupted (the request keeps running in helixd)"), std::string::npos) << move.log();
  r = run_command(daemon.ctl("status"));
  EXPECT_NE(r.output.find("state moving"), std::string::npos) << r.output;
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
}

// One daemon per domain and prefix: a second helixd refuses to start; one that appears later
// (here a daemon-side bridge in the test) faults the running daemon, and helixctl refuses to
// send a motion to two daemons.
TEST(HelixdOverDds, ASecondDaemonOnTheSameTopicsIsRefusedOrFaults) {
  Daemon first(141, "t141");
  CommandResult r = run_command(first.ctl("status"));
  ASSERT_EQ(r.exit_code, 0) << r.output << first.log();
  Daemon second(141, "t141", "simulated", "_second");
  const std::optional<int> code = second.process().wait_exit(std::chrono::seconds(20));
  ASSERT_TRUE(code.has_value()) << "the second helixd kept running";
  EXPECT_EQ(*code, 1) << second.log();
  EXPECT_NE(second.log().find("another helixd already publishes on DDS domain 141, topics t141/..."),
            std::string::npos)
      << second.log();
  r = run_command(first.ctl("status"));
  EXPECT_NE(r.output.find("state idle"), std::string::npos) << r.output;

  // A rival that appears after the start.
  DdsParticipant rival_side(first.settings(), "rival");
  DdsControllerIo rival(rival_side);
  bool faulted = false;
  for (int i = 0; i < 100 && !faulted; ++i) {
    r = run_command(first.ctl("status"));
    faulted = r.output.find("another helixd publishes on domain 141") != std::string::npos;
    if (!faulted) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(faulted) << r.output;
  // A new helixctl may match one daemon a moment before the other and then send to that one
  // only (it gets no answer from the rival, whose loop never runs: exit 3 after the timeout);
  // a few tries.
  bool refused = false;
  for (int i = 0; i < 10 && !refused; ++i) {
    r = run_command(kBin + "/helixctl --domain 141 --prefix t141 --timeout 3 move-joints --deg 5 0 0 -90 0 90 0");
    refused = r.output.find("2 daemons answer on domain 141 prefix t141") != std::string::npos;
    EXPECT_NE(r.exit_code, 0) << r.output;
  }
  EXPECT_TRUE(refused) << r.output;
  EXPECT_EQ(first.stop(), 1) << first.log();  // ended in fault
}

// Bad command lines are exit 2 before any daemon is looked for (none runs on this domain).
TEST(HelixctlArguments, BadInputIsExitTwoWithoutADaemon) {
  const std::string ctl = kBin + "/helixctl --domain 142 --prefix nobody ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"move-joints '' '' '' '' '' '' ''", "is not a number"},
      {"move-joints nan 0 0 -1.5 0 1.5 0", "is not a finite number"},
      {"move-joints 0 0 0 -1.5x 0 1.5 0", "is not a number"},
      {"move-joints --speed 0 0 0 0 -1.5 0 1.5 0", "--speed"},
      {"move-joints --speed 1e-300 0 0 0 -1.5 0 1.5 0", "--speed"},
      {"move-point 0.3 0 0.5 --wall 0 0 1 0 0", "--wall"},
      {"move-point 0.3 0 0.5 --wall 0 0 1 0 0 0 1", ""},
      {"--timeout nan status", "--timeout"},
      {"--timeout 0 status", "--timeout"},
      {"--timeout -1 status", "--timeout"},
      {"no-such-command", ""},
      // No default orientation (identity turned the tool half a turn from the start pose).
      {"move-linear --xyz 0.5 0 0.5", "'--rpy': needed with --xyz"},
      {"move-pose --xyz 0.5 0 0.5", "'--rpy': needed with --xyz"},
      // A long bad token is quoted in part, not echoed whole.
      {"move-joints 0 0 0 0 0 0 " + std::string(5000, 'x'), "...' (5000 characters) is not a number"},
  };
  for (const auto& [arguments, message] : cases) {
    const auto start = std::chrono::steady_clock::now();
    const CommandResult r = run_command(ctl + arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << arguments << ": " << r.output;
    EXPECT_LT(Seconds(std::chrono::steady_clock::now() - start).count(), 10.0) << arguments;
  }
}

// SIGINT and SIGTERM end every wait promptly: helixctl looking for a daemon, helixd waiting for
// its external driver.
TEST(HelixctlArguments, SignalsEndEveryWaitPromptly) {
  for (const int number : {SIGINT, SIGTERM}) {
    ChildProcess ctl({kBin + "/helixctl", "--domain", "142", "--prefix", "nobody", "--timeout", "30", "status"},
              ::testing::TempDir() + "helixctl_signal.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // inside its wait
    ASSERT_TRUE(ctl.running());
    ctl.signal(number);
    const auto sent = std::chrono::steady_clock::now();
    const std::optional<int> code = ctl.wait_exit(std::chrono::seconds(10));
    const double took = Seconds(std::chrono::steady_clock::now() - sent).count();
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, 1) << number;
    // The waits poll the flag every 50 ms; the bound allows for a loaded machine.
    std::printf("helixctl exited %.3f s after signal %d\n", took, number);
    EXPECT_LT(took, 1.0) << "helixctl took " << took << " s after signal " << number;
  }
  Daemon daemon(143, "t143", "external");  // no driver runs
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // past the rival check, waiting
  ASSERT_TRUE(daemon.running()) << daemon.log();
  daemon.process().signal(SIGTERM);
  const auto sent = std::chrono::steady_clock::now();
  const std::optional<int> code = daemon.process().wait_exit(std::chrono::seconds(10));
  const double took = Seconds(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << daemon.log();
  std::printf("helixd exited %.3f s after SIGTERM\n", took);
  EXPECT_LT(took, 2.0) << "helixd took " << took << " s after SIGTERM";
  EXPECT_NE(daemon.log().find("stopped while waiting for the external driver"), std::string::npos) << daemon.log();
}

}  // namespace
}  // namespace helix::dds
