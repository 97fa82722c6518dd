// The real loop (run_daemon: controller, limit enforcer, simulated arm) with the DDS bridge
// as its ControllerIo, on a thread of the test's own, while a DDS client keeps sending
// requests and reading every stream: after warm-up the loop thread allocates nothing (with the
// ROS 2 topics on, as the shipped helixd.yaml has them).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>

#include "allocation_counter.hpp"
#include "clock/clock.hpp"
#include "config/daemon_config.hpp"
#include "daemon/daemon.hpp"
#include "dds/dds_client.hpp"
#include "dds/dds_controller_io.hpp"
#include "dds/dds_participant.hpp"
#include "dds_test_support.hpp"

namespace helix::dds {
namespace {

using helix::testing::dds_test_settings;
using helix::testing::kDiscoveryTimeout;
using Seconds = DdsClient::Seconds;

constexpr uint64_t kWarmUpTicks = 500;
constexpr uint64_t kLastCountedTick = 3500;

// Counts the loop thread's allocations from kWarmUpTicks to kLastCountedTick.
class CountingObserver final : public runtime::TickObserver {
 public:
  void on_tick(const runtime::TickRecord& record) override {
    if (!counting_ && !done_ && record.tick >= kWarmUpTicks) {
      helix::testing::begin_counting_this_thread();
      counting_ = true;
    }
    if (counting_ && record.tick >= kLastCountedTick) {
      allocations_.store(helix::testing::end_counting_this_thread());
      counting_ = false;
      done_ = true;
    }
  }
  long allocations() const { return allocations_.load(); }

 private:
  bool counting_ = false;
  bool done_ = false;
  std::atomic<long> allocations_{-1};
};

TEST(DaemonWithDds, LoopThreadAllocatesNothingAfterWarmUp) {
  config::DaemonConfig config =
      config::load_daemon_config(std::string(HELIX_SOURCE_DIR) + "/config/helixd.yaml");
  const DdsSettings settings = dds_test_settings(156, "t156");
  DdsParticipant daemon_side(settings, "daemon");
  // As helixd runs it: the shipped ros2: block on, so rt/joint_states is written too.
  ASSERT_TRUE(config.ros2.enabled);
  const Ros2Settings ros2 = ros2_settings(config);
  DdsControllerIo io(daemon_side, &ros2);
  std::unique_ptr<runtime::ArmBackend> arm = runtime::make_simulated_arm(config);
  runtime::SteadyClock clock;
  runtime::StopFlag stop;
  CountingObserver observer;
  runtime::DaemonOptions options;
  options.max_ticks = kLastCountedTick + 20;
  options.observer = &observer;
  DdsParticipant client_side(settings, "client");
  DdsClient client(client_side, 64);
  ASSERT_TRUE(client.wait_for_daemon(kDiscoveryTimeout));

  std::atomic<bool> loop_done{false};
  int loop_status = -1;
  std::thread loop([&] {
    loop_status = runtime::run_daemon(config, clock, io, *arm, stop, options);
    loop_done.store(true);
  });
  // Requests of every cheap kind, round and round, while the loop runs.
  const double deg = M_PI / 180.0;
  uint32_t id = 1;
  int accepted = 0;
  int answered = 0;  // accepted or rejected: a faulted loop rejects, and still answers
  runtime::MotionReply reply;
  runtime::JointStateSample state;
  uint64_t stamp = 0;
  while (!loop_done.load()) {
    runtime::MotionRequest request;
    request.id = id;
    switch (id % 4) {
      case 0:
      case 2:
        request.kind = runtime::RequestKind::kMoveJoints;
        request.joint_count = 7;
        request.q_target = {(id % 4 == 0 ? 5.0 : -5.0) * deg, 0, 0, -90 * deg, 0, 90 * deg, 0, 0};
        break;
      case 1: request.kind = runtime::RequestKind::kStop; break;
      default: request.kind = runtime::RequestKind::kHold; break;
    }
    client.send(request);
    ++id;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(150);
    while (std::chrono::steady_clock::now() < until) {
      if (client.next_reply(reply, Seconds(0.01))) {
        if (reply.kind == runtime::ReplyKind::kAccepted) ++accepted;
        if (reply.kind == runtime::ReplyKind::kAccepted || reply.kind == runtime::ReplyKind::kRejected) ++answered;
      }
      client.next_state(state, stamp, Seconds(0.0));
    }
  }
  loop.join();
  // A fault (e.g. overruns on a loaded machine) is allowed: its path must not allocate either.
  std::printf(
      "loop ended with %d, %d requests answered (%d accepted), %llu samples dropped by the bridge, %llu DDS thread "
      "wake posts in %llu ticks\n",
      loop_status, answered, accepted, static_cast<unsigned long long>(io.dropped_samples()),
      static_cast<unsigned long long>(io.wake_posts()), static_cast<unsigned long long>(options.max_ticks));
  EXPECT_EQ(observer.allocations(), 0) << "allocations on the loop thread after warm-up";
  // The requests reached the loop and were answered by it, so their path was counted too.
  EXPECT_GT(answered, 5);
}

}  // namespace
}  // namespace helix::dds
