// helixd as a ROS 2 machine sees it, through a second DDS vendor: Cyclone DDS 0.10 in its own
// process (cyclone_joint_states_probe), on loopback without multicast
// (config/dds/cyclone_loopback.xml). It receives rt/joint_states with Franka's names and the
// measured values while helixctl moves the arm; it finds helixd on ROS_DOMAIN_ID; and with
// ros2.enabled: false there is nothing for it. A Cyclone publisher drives the arm through
// rt/<controller>/joint_trajectory while a Cyclone reader follows rt/<controller>/
// controller_state. Domains 203..206.
#include <gtest/gtest.h>
#include <time.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../runtime/dds_test_support.hpp"
#include "child_process.hpp"

namespace helix {
namespace {

using helix::testing::ChildProcess;
using helix::testing::read_text_file;
using helix::testing::run_command;

const std::string kBin = HELIX_BIN_DIR;
const std::string kSource = HELIX_SOURCE_DIR;
const std::string kCycloneConfig = kSource + "/config/dds/cyclone_loopback.xml";
constexpr double kDeg = M_PI / 180.0;

struct JointStatesSample {
  int64_t stamp_ns = 0;
  std::string frame_id;
  std::vector<std::string> names;
  std::vector<double> position;
  std::vector<double> velocity;
  int efforts = -1;
};

// Hands the rest of each "sample ..." line of a probe's log to read_one; keeps what it returns.
template <typename Sample, typename ReadOne>
std::vector<Sample> parse_sample_lines(const std::string& log, ReadOne read_one) {
  std::vector<Sample> samples;
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::string word;
    in >> word;
    if (word != "sample") continue;
    if (std::optional<Sample> s = read_one(in)) samples.push_back(*std::move(s));
  }
  return samples;
}

// cyclone_joint_states_probe's samples.
std::vector<JointStatesSample> parse_samples(const std::string& log) {
  return parse_sample_lines<JointStatesSample>(
      log, [](std::istringstream& in) -> std::optional<JointStatesSample> {
        JointStatesSample s;
        std::string word;
        int64_t sec = 0, nanosec = 0;
        size_t count = 0;
        in >> sec >> nanosec >> s.frame_id >> count;
        s.stamp_ns = sec * 1'000'000'000 + nanosec;
        s.names.resize(count);
        s.position.resize(count);
        s.velocity.resize(count);
        for (auto& n : s.names) in >> n;
        for (auto& p : s.position) in >> p;
        for (auto& v : s.velocity) in >> v;
        in >> word >> s.efforts;
        if (!in || word != "efforts") return std::nullopt;
        return s;
      });
}

int64_t realtime_now_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

bool wait_for_text(const ChildProcess& child, const std::string& text, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (child.log().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// helixd on the shipped settings, on the test's domain and prefix, ROS 2 on or off.
class Helixd {
 public:
  Helixd(const std::string& name, int domain_id, const std::string& prefix, bool ros2_enabled = true) {
    const std::string dir = ::testing::TempDir() + "helixd_ros2_" + name;
    std::filesystem::create_directories(dir);
    const std::string config = dir + "/helixd.yaml";
    std::string yaml = read_text_file(kSource + "/config/helixd.yaml");
    yaml = std::regex_replace(yaml, std::regex("robot_model: *panda.yaml"), "robot_model: " + kSource + "/config/panda.yaml");
    yaml = std::regex_replace(yaml, std::regex("domain_id: *0"), "domain_id: " + std::to_string(domain_id));
    yaml = std::regex_replace(yaml, std::regex("topic_prefix: *helix"), "topic_prefix: " + prefix);
    if (!ros2_enabled) yaml = std::regex_replace(yaml, std::regex("enabled: *true"), "enabled: false");
    std::ofstream(config) << yaml;
    process_ = std::make_unique<ChildProcess>(std::vector<std::string>{kBin + "/helixd", "--config", config},
                                              dir + "/helixd.log");
  }
  ChildProcess& process() { return *process_; }

 private:
  std::unique_ptr<ChildProcess> process_;
};

std::unique_ptr<ChildProcess> start_probe(const std::string& name, int domain_id, double seconds) {
  return std::make_unique<ChildProcess>(
      std::vector<std::string>{kBin + "/cyclone_joint_states_probe", "--domain", std::to_string(domain_id), "--seconds",
                               std::to_string(seconds), "--config", kCycloneConfig},
      ::testing::TempDir() + "cyclone_probe_" + name + ".log");
}

class CycloneSubscriber : public ::testing::Test {
 protected:
  // Children inherit the environment: no ROS_DOMAIN_ID of the shell running the tests.
  void SetUp() override { unsetenv("ROS_DOMAIN_ID"); }
};

TEST_F(CycloneSubscriber, ReceivesJointStatesWithFrankasNamesWhileHelixdMoves) {
  Helixd helixd("move", 203, "t203");
  std::unique_ptr<ChildProcess> probe = start_probe("move", 203, 120.0);
  ASSERT_TRUE(wait_for_text(*probe, "matched", helix::testing::kDiscoveryTimeout)) << probe->log();
  ASSERT_TRUE(wait_for_text(*probe, "sample ", std::chrono::seconds(10))) << probe->log();

  const double start_deg[7] = {0, 0, 0, -90, 0, 90, 0};  // helixd.yaml's initial_q_deg
  const double target_deg[7] = {20, -15, 10, -100, 5, 95, 30};
  std::string command = kBin + "/helixctl --domain 203 --prefix t203 --timeout 20 move-joints --deg";
  for (double d : target_deg) command += " " + std::to_string(d);
  const testing::CommandResult moved = run_command(command);
  ASSERT_EQ(moved.exit_code, 0) << moved.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  probe->stop();
  const int64_t now_ns = realtime_now_ns();

  const std::vector<JointStatesSample> samples = parse_samples(probe->log());
  ASSERT_GE(samples.size(), 20u) << probe->log();
  bool seen_moving = false;
  for (size_t k = 0; k < samples.size(); ++k) {
    const JointStatesSample& s = samples[k];
    ASSERT_EQ(s.names.size(), 7u);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(s.names[i], "panda_joint" + std::to_string(i + 1));
    EXPECT_EQ(s.frame_id, "panda_link0");
    EXPECT_EQ(s.efforts, 0);
    if (k > 0) {
      EXPECT_GE(s.stamp_ns, samples[k - 1].stamp_ns);
    }
    const double progress = s.position[0] / (target_deg[0] * kDeg);
    if (progress > 0.1 && progress < 0.9) seen_moving = true;
  }
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(samples.front().position[i], start_deg[i] * kDeg, 2e-3) << "joint " << i + 1 << " at the start";
    EXPECT_NEAR(samples.back().position[i], target_deg[i] * kDeg, 2e-3) << "joint " << i + 1 << " at the end";
    EXPECT_NEAR(samples.back().velocity[i], 0.0, 1e-2) << "joint " << i + 1 << " at rest";
  }
  EXPECT_TRUE(seen_moving) << "no sample on the way";
  // CLOCK_REALTIME stamps, the last one within the last few seconds.
  EXPECT_LT(now_ns - samples.back().stamp_ns, 10'000'000'000);
  EXPECT_GT(now_ns - samples.back().stamp_ns, 0);
}

// The controller state probe's "sample ..." lines: names, then for reference, feedback,
// error, output, desired and actual their positions and velocities.
struct ControllerStateSample {
  std::vector<std::string> names;
  std::array<std::vector<double>, 12> values;  // [2k]: positions, [2k+1]: velocities of point k
  int multi_dof_names = -1;
  int multi_dof_transforms = -1;
  const std::vector<double>& positions(int point) const { return values[static_cast<size_t>(2 * point)]; }
  const std::vector<double>& velocities(int point) const { return values[static_cast<size_t>(2 * point + 1)]; }
};
enum ControllerStatePoint { kReference, kFeedback, kError, kOutput, kDesired, kActual };

std::vector<ControllerStateSample> parse_controller_states(const std::string& log) {
  return parse_sample_lines<ControllerStateSample>(
      log, [](std::istringstream& in) -> std::optional<ControllerStateSample> {
        ControllerStateSample s;
        std::string word;
        int64_t sec = 0, nanosec = 0;
        size_t count = 0;
        in >> sec >> nanosec >> count;
        s.names.resize(count);
        for (auto& n : s.names) in >> n;
        for (auto& v : s.values) {
          v.resize(count);
          for (double& x : v) in >> x;
        }
        in >> word >> s.multi_dof_names >> s.multi_dof_transforms;
        if (!in || word != "multi_dof") return std::nullopt;
        return s;
      });
}

// The measured q from helixctl state ("... q q1 q2 ... dq ...").
std::vector<double> measured_q(int domain, const std::string& prefix) {
  const testing::CommandResult r = run_command(kBin + "/helixctl --domain " + std::to_string(domain) + " --prefix " +
                                               prefix + " --timeout 20 state");
  std::vector<double> q;
  const size_t at = r.output.find(" q ");
  if (r.exit_code != 0 || at == std::string::npos) return q;
  std::istringstream in(r.output.substr(at + 3));
  double v = 0.0;
  while (q.size() < 7 && in >> v) q.push_back(v);
  return q;
}

testing::CommandResult publish_trajectory(int domain, const std::string& names, const std::string& points) {
  return run_command(kBin + "/cyclone_joint_trajectory_publisher --domain " + std::to_string(domain) + " --config " +
                     kCycloneConfig + " --controller joint_trajectory_controller --names " + names + " " + points);
}

// A Cyclone DDS publisher (as rmw_cyclonedds would publish for ros2 topic pub or MoveIt's
// trajectory execution) sends trajectory_msgs/JointTrajectory to
// /joint_trajectory_controller/joint_trajectory with the joints in another order: the arm
// arrives. An unknown joint and a trajectory beyond the limits are refused, counted in the
// status and printed by helixd.
TEST_F(CycloneSubscriber, PublishesAJointTrajectoryAndTheArmArrives) {
  Helixd helixd("trajectory", 206, "t206");
  ASSERT_EQ(measured_q(206, "t206").size(), 7u) << helixd.process().log();
  // /joint_trajectory_controller/controller_state seen the same way while the arm moves.
  ChildProcess state_probe({kBin + "/cyclone_controller_state_probe", "--domain", "206", "--seconds", "60", "--config",
                            kCycloneConfig, "--controller", "joint_trajectory_controller"},
                           ::testing::TempDir() + "cyclone_controller_state_probe.log");
  ASSERT_TRUE(wait_for_text(state_probe, "sample ", helix::testing::kDiscoveryTimeout)) << state_probe.log();
  // Joint 7 first; the values in degrees are the model order's {10, -10, 5, -100, 0, 95, 20}.
  const std::string names = "panda_joint7,panda_joint1,panda_joint2,panda_joint3,panda_joint4,panda_joint5,panda_joint6";
  const double goal_deg[7] = {10, -10, 5, -100, 0, 95, 20};
  const auto point = [&](double t, double share) {
    std::string p = std::to_string(t) + "," + std::to_string(share * goal_deg[6] * kDeg);
    const double start_deg[7] = {0, 0, 0, -90, 0, 90, 0};
    for (int i = 0; i < 6; ++i) {
      p += "," + std::to_string((start_deg[i] + share * (goal_deg[i] - start_deg[i])) * kDeg);
    }
    return p;
  };
  testing::CommandResult sent = publish_trajectory(206, names, point(1.0, 0.5) + " " + point(2.0, 1.0));
  ASSERT_EQ(sent.exit_code, 0) << sent.output;
  std::vector<double> q;
  bool arrived = false;
  for (int attempt = 0; attempt < 40 && !arrived; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    q = measured_q(206, "t206");
    arrived = q.size() == 7;
    for (size_t i = 0; i < q.size(); ++i) arrived = arrived && std::abs(q[i] - goal_deg[i] * kDeg) < 2e-3;
  }
  EXPECT_TRUE(arrived) << helixd.process().log();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // a few more states at rest
  const std::vector<ControllerStateSample> states = parse_controller_states(state_probe.log());
  ASSERT_GE(states.size(), 20u) << state_probe.log();
  bool seen_moving = false;
  for (const ControllerStateSample& c : states) {
    ASSERT_EQ(c.names.size(), 7u);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(c.names[static_cast<size_t>(i)], "panda_joint" + std::to_string(i + 1));
    for (size_t i = 0; i < 7; ++i) {
      EXPECT_NEAR(c.positions(kError)[i], c.positions(kReference)[i] - c.positions(kFeedback)[i], 1e-12);
      EXPECT_NEAR(c.velocities(kError)[i], c.velocities(kReference)[i] - c.velocities(kFeedback)[i], 1e-12);
      // The simulated arm follows its command within a tick's motion.
      EXPECT_LT(std::abs(c.positions(kError)[i]), 0.01) << "joint " << i + 1;
      EXPECT_EQ(c.positions(kOutput)[i], c.positions(kReference)[i]);
      EXPECT_EQ(c.positions(kDesired)[i], c.positions(kReference)[i]);
      EXPECT_EQ(c.velocities(kActual)[i], c.velocities(kFeedback)[i]);
      seen_moving = seen_moving || std::abs(c.velocities(kFeedback)[i]) > 0.05;
    }
    EXPECT_EQ(c.multi_dof_names, 0);
    EXPECT_EQ(c.multi_dof_transforms, 0);
  }
  EXPECT_TRUE(seen_moving) << "no controller state on the way";
  for (size_t i = 0; i < 7; ++i) {
    EXPECT_NEAR(states.back().positions(kFeedback)[i], goal_deg[i] * kDeg, 2e-3) << "joint " << i + 1 << " at the end";
    EXPECT_NEAR(states.back().positions(kReference)[i], goal_deg[i] * kDeg, 2e-3) << "joint " << i + 1;
  }

  sent = publish_trajectory(206, "elbow,panda_joint1,panda_joint2,panda_joint3,panda_joint4,panda_joint5,panda_joint6",
                            "1,0,0,0,0,-1.5,0,1.5");
  ASSERT_EQ(sent.exit_code, 0) << sent.output;
  EXPECT_TRUE(wait_for_text(helixd.process(), "trajectory refused: unknown joint 'elbow'", std::chrono::seconds(10)))
      << helixd.process().log();
  // Joint 1 by a radian in 50 ms: refused by the controller before the arm moves.
  sent = publish_trajectory(206, names, "0.05,0.349,1.175,-0.175,0.087,-1.745,0,1.658");
  ASSERT_EQ(sent.exit_code, 0) << sent.output;
  EXPECT_TRUE(wait_for_text(helixd.process(), "trajectory refused: trajectory refused before moving",
                            std::chrono::seconds(10)))
      << helixd.process().log();
  testing::CommandResult status =
      run_command(kBin + "/helixctl --domain 206 --prefix t206 --timeout 20 status");
  EXPECT_NE(status.output.find("ros2 trajectories refused 2 replaced or stopped 0\n"), std::string::npos)
      << status.output;
  EXPECT_NE(status.output.find("signal violations 0\n"), std::string::npos) << status.output;

  // A trajectory stopped on the way was not refused: it is counted apart.
  sent = publish_trajectory(206, names, point(4.0, 0.0));
  ASSERT_EQ(sent.exit_code, 0) << sent.output;
  bool moving = false;
  for (int attempt = 0; attempt < 40 && !moving; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    moving = run_command(kBin + "/helixctl --domain 206 --prefix t206 --timeout 20 status").output.find("state moving") !=
             std::string::npos;
  }
  ASSERT_TRUE(moving) << helixd.process().log();
  const testing::CommandResult stop = run_command(kBin + "/helixctl --domain 206 --prefix t206 --timeout 20 stop");
  EXPECT_EQ(stop.exit_code, 0) << stop.output;
  status = run_command(kBin + "/helixctl --domain 206 --prefix t206 --timeout 20 status");
  EXPECT_NE(status.output.find("ros2 trajectories refused 2 replaced or stopped 1\n"), std::string::npos)
      << status.output << helixd.process().log();
  EXPECT_EQ(helixd.process().log().find("trajectory refused: stopped by request"), std::string::npos)
      << helixd.process().log();
}

TEST_F(CycloneSubscriber, FindsHelixdOnRosDomainId) {
  // helixd's file says domain 0; ROS_DOMAIN_ID moves it (and helixctl, which gets no --domain).
  setenv("ROS_DOMAIN_ID", "204", 1);
  Helixd helixd("domain", 0, "t204");
  std::unique_ptr<ChildProcess> probe = start_probe("domain", 204, 60.0);
  const testing::CommandResult status = run_command(kBin + "/helixctl --prefix t204 --timeout 20 status");
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(status.exit_code, 0) << status.output;
  EXPECT_TRUE(wait_for_text(*probe, "sample ", helix::testing::kDiscoveryTimeout)) << probe->log();
  EXPECT_TRUE(wait_for_text(helixd.process(), "DDS domain 204 (ROS_DOMAIN_ID)", std::chrono::seconds(5)))
      << helixd.process().log();
}

TEST_F(CycloneSubscriber, BadRosDomainIdIsExitTwoWithItsName) {
  setenv("ROS_DOMAIN_ID", "ros", 1);
  const testing::CommandResult ctl = run_command(kBin + "/helixctl --prefix nobody --timeout 1 status");
  Helixd helixd("bad_domain", 0, "nobody");
  const bool exited = helixd.process().wait_for_exit(std::chrono::seconds(20));
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(ctl.exit_code, 2) << ctl.output;
  EXPECT_NE(ctl.output.find("'ROS_DOMAIN_ID': must be an integer in 0..232, got 'ros'"), std::string::npos) << ctl.output;
  ASSERT_TRUE(exited);
  EXPECT_EQ(helixd.process().exit_code(), 2);
  EXPECT_NE(helixd.process().log().find("'ROS_DOMAIN_ID': must be an integer"), std::string::npos)
      << helixd.process().log();
}

TEST_F(CycloneSubscriber, SeesNothingWhenRos2IsDisabled) {
  Helixd helixd("disabled", 205, "t205", /*ros2_enabled=*/false);
  const testing::CommandResult status = run_command(kBin + "/helixctl --domain 205 --prefix t205 --timeout 20 status");
  ASSERT_EQ(status.exit_code, 0) << status.output;  // helixd runs, its own topics answer
  std::unique_ptr<ChildProcess> probe = start_probe("disabled", 205, 5.0);
  ASSERT_TRUE(probe->wait_for_exit(std::chrono::seconds(30)));
  EXPECT_EQ(probe->exit_code(), 1) << probe->log();
  EXPECT_EQ(probe->log().find("matched"), std::string::npos) << probe->log();
  EXPECT_EQ(helixd.process().log().find("ROS 2:"), std::string::npos) << helixd.process().log();
}

}  // namespace
}  // namespace helix
