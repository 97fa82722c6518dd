// rt/joint_states as ROS 2 expects it, seen from a second Fast DDS participant: the type name
// (pkg::msg::dds_::Type_), no key, no type object, ROS 2's default QoS (a reader on exactly
// those defaults matches and receives), the names, frame and values; the rate decimation;
// nothing on rt/ without ROS 2 settings; ROS_DOMAIN_ID. Domains 200..202. The same for
// rt/<controller>/controller_state, and the pairing of a tick's state and command there:
// domains 207, 208.
#include <gtest/gtest.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <optional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dds/dds_controller_io.hpp"
#include "dds/dds_participant.hpp"
#include "dds/qos.hpp"
#include "dds/ros2_joint_states.hpp"
#include "dds/ros2_joint_trajectory.hpp"
#include "dds_test_support.hpp"
#include "helix/input_error.hpp"
#include "control_msgs/msg/JointTrajectoryControllerStatePubSubTypes.h"
#include "dds/ros2_controller_state.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace helix::dds {
namespace {

using helix::testing::dds_test_settings;
using helix::testing::kDiscoveryTimeout;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterProxyData;
using eprosima::fastrtps::types::ReturnCode_t;

// What discovery announced about a writer.
struct SeenWriter {
  std::string type_name;
  eprosima::fastrtps::rtps::TopicKind_t topic_kind{};
  fdds::ReliabilityQosPolicyKind reliability{};
  fdds::DurabilityQosPolicyKind durability{};
  bool type_object = false;  // a type identifier, type object or XTypes type information
  std::vector<fdds::DataRepresentationId_t> representations;
};

// Every writer discovered on the domain, by topic name.
class WriterCatalogue final : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, WriterDiscoveryInfo&& info) override {
    if (info.status != WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    const WriterProxyData& w = info.info;
    SeenWriter seen;
    seen.type_name = w.typeName().to_string();
    seen.topic_kind = w.topicKind();
    seen.reliability = w.m_qos.m_reliability.kind;
    seen.durability = w.m_qos.m_durability.kind;
    seen.type_object = w.has_type_id() || w.has_type() ||
                       (w.has_type_information() && w.type_information().assigned());
    seen.representations = w.m_qos.representation.m_value;
    std::lock_guard<std::mutex> lock(mutex_);
    writers_.emplace(w.topicName().to_string(), seen);
  }
  bool wait_for(const std::string& topic, std::chrono::seconds timeout, SeenWriter* out = nullptr) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (auto it = writers_.find(topic); it != writers_.end()) {
          if (out != nullptr) *out = it->second;
          return true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  int count_with_prefix(const std::string& prefix) {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const auto& entry : writers_) n += entry.first.rfind(prefix, 0) == 0 ? 1 : 0;
    return n;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, SeenWriter> writers_;
};

Ros2Settings panda_settings(double rate_hz = 250.0) {
  Ros2Settings s;
  for (int i = 1; i <= 7; ++i) s.joint_names.push_back("panda_joint" + std::to_string(i));
  s.frame_id = "panda_link0";
  s.joint_states_rate_hz = rate_hz;
  return s;
}

runtime::JointStateSample sample_at_tick(uint64_t tick) {
  runtime::JointStateSample s;
  s.sequence = tick;
  s.time_s = static_cast<double>(tick) * 1e-3;
  s.joint_count = 7;
  for (int i = 0; i < 7; ++i) {
    s.q[i] = 0.1 * i + 1e-4 * static_cast<double>(tick);
    s.dq[i] = -0.01 * i;
  }
  return s;
}

// The loop's command of the same tick: a little ahead of the measured state.
runtime::JointCommandSample command_at_tick(uint64_t tick) {
  const runtime::JointStateSample state = sample_at_tick(tick);
  runtime::JointCommandSample c;
  c.sequence = tick;
  c.time_s = state.time_s;
  c.joint_count = 7;
  for (int i = 0; i < 7; ++i) {
    c.q[i] = state.q[i] + 0.001 * (i + 1);
    c.dq[i] = state.dq[i] + 0.002;
  }
  return c;
}

double realtime_now_s() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A reader on ROS 2's defaults, written out here (rmw_qos_profile_default), not helix's; null
// unless it matched a writer within the discovery timeout.
fdds::DataReader* matched_ros2_reader(DdsParticipant& participant, fdds::Topic& topic) {
  fdds::DataReaderQos reader_qos = fdds::DATAREADER_QOS_DEFAULT;
  reader_qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  reader_qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  reader_qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  reader_qos.history().depth = 10;
  reader_qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  fdds::DataReader* reader = participant.subscriber().create_datareader(&topic, reader_qos);
  if (reader == nullptr) return nullptr;
  const auto deadline = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  fdds::SubscriptionMatchedStatus matched;
  while (reader->get_subscription_matched_status(matched) == ReturnCode_t::RETCODE_OK && matched.current_count == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (matched.current_count == 1) return reader;
  participant.subscriber().delete_datareader(reader);
  return nullptr;
}

TEST(Ros2JointStatesOnTheWire, TypeNameQosAndContentAsRos2ExpectsThem) {
  WriterCatalogue catalogue;
  const DdsSettings settings = dds_test_settings(200, "t200");
  DdsParticipant ros_side(settings, "ros2_side", &catalogue);
  DdsParticipant daemon_side(settings, "daemon");
  const Ros2Settings ros2 = panda_settings();
  DdsControllerIo io(daemon_side, &ros2);

  SeenWriter writer;
  ASSERT_TRUE(catalogue.wait_for("rt/joint_states", kDiscoveryTimeout, &writer));
  // ROS 2's mapping (rmw_fastrtps, rmw_cyclonedds): "rt/" + topic, type <pkg>::msg::dds_::<Type>_.
  EXPECT_EQ(writer.type_name, "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(writer.topic_kind, eprosima::fastrtps::rtps::NO_KEY);
  EXPECT_FALSE(writer.type_object);
  EXPECT_EQ(writer.reliability, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer.durability, fdds::VOLATILE_DURABILITY_QOS);
  // Plain CDR: no representation announced (XCDR1 is the default), or XCDR1 itself.
  EXPECT_TRUE(writer.representations.empty() || writer.representations.front() == fdds::XCDR_DATA_REPRESENTATION);
  // History depth is not announced in discovery; helixd's writer keeps ROS 2's 10.
  const fdds::DataWriterQos writer_qos = ros2_default_writer_qos();
  EXPECT_EQ(writer_qos.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(writer_qos.history().depth, 10);

  fdds::DataReader* reader = matched_ros2_reader(
      ros_side, ros_side.topic_outside_prefix<sensor_msgs::msg::JointStatePubSubType>("rt/joint_states"));
  ASSERT_NE(reader, nullptr);

  // The loop's side: one sample a millisecond, as a 1 kHz loop hands them over.
  const double sent_at_s = realtime_now_s();
  for (uint64_t tick = 0; tick < 400; ++tick) {
    io.publish_joint_state(sample_at_tick(tick));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  sensor_msgs::msg::JointState received;
  fdds::SampleInfo info;
  int samples = 0;
  const auto read_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (samples < 5 && std::chrono::steady_clock::now() < read_deadline) {
    if (reader->take_next_sample(&received, &info) != ReturnCode_t::RETCODE_OK) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    if (!info.valid_data) continue;
    ++samples;
    ASSERT_EQ(received.name().size(), 7u);
    EXPECT_EQ(received.name()[0], "panda_joint1");
    EXPECT_EQ(received.name()[6], "panda_joint7");
    EXPECT_EQ(received.header().frame_id(), "panda_link0");
    ASSERT_EQ(received.position().size(), 7u);
    ASSERT_EQ(received.velocity().size(), 7u);
    EXPECT_TRUE(received.effort().empty());
    // Which tick it was, from joint 1; every joint must then be that tick's.
    const double tick = std::round(received.position()[0] / 1e-4);
    EXPECT_EQ(std::fmod(tick, 4.0), 0.0) << "250 Hz of a 1 kHz loop is every 4th tick";
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(received.position()[i], 0.1 * i + 1e-4 * tick, 1e-12) << i;
      EXPECT_EQ(received.velocity()[i], -0.01 * i) << i;
    }
    const double stamp_s = received.header().stamp().sec() + 1e-9 * received.header().stamp().nanosec();
    EXPECT_GT(stamp_s, sent_at_s - 1.0);
    EXPECT_LT(stamp_s, realtime_now_s() + 1.0);
    EXPECT_LT(received.header().stamp().nanosec(), 1'000'000'000u);
  }
  EXPECT_EQ(samples, 5);
  EXPECT_GE(io.ros2_joint_states_written(), 5u);
  ros_side.subscriber().delete_datareader(reader);
}

TEST(Ros2JointStates, DecimatesTheLoopsTicksToTheConfiguredRate) {
  const DdsSettings settings = dds_test_settings(201, "t201");
  DdsParticipant participant(settings, "daemon");
  for (const auto& [rate_hz, expected] : {std::pair{250.0, 250u}, {1000.0, 1000u}, {300.0, 300u}, {1.0, 1u}}) {
    Ros2JointStates states(participant, panda_settings(rate_hz));
    // One second of a 1 kHz loop.
    for (uint64_t tick = 0; tick < 1000; ++tick) states.offer(sample_at_tick(tick), 0);
    EXPECT_EQ(states.written(), expected) << rate_hz << " Hz";
  }
  Ros2JointStates states(participant, panda_settings());
  runtime::JointStateSample six_joints = sample_at_tick(0);
  six_joints.joint_count = 6;
  states.offer(six_joints, 0);
  EXPECT_EQ(states.written(), 0u);
  EXPECT_EQ(states.mismatched(), 1u);
}

TEST(Ros2ControllerStateOnTheWire, TypeNameQosAndContentAsJointTrajectoryControllerPublishesThem) {
  WriterCatalogue catalogue;
  const DdsSettings settings = dds_test_settings(207, "t207");
  DdsParticipant ros_side(settings, "ros2_side", &catalogue);
  DdsParticipant daemon_side(settings, "daemon");
  const Ros2Settings ros2 = panda_settings();
  DdsControllerIo io(daemon_side, &ros2);

  const std::string topic = "rt/joint_trajectory_controller/controller_state";
  SeenWriter writer;
  ASSERT_TRUE(catalogue.wait_for(topic, kDiscoveryTimeout, &writer));
  EXPECT_EQ(writer.type_name, "control_msgs::msg::dds_::JointTrajectoryControllerState_");
  EXPECT_EQ(writer.topic_kind, eprosima::fastrtps::rtps::NO_KEY);
  EXPECT_FALSE(writer.type_object);
  EXPECT_EQ(writer.reliability, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer.durability, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_TRUE(writer.representations.empty() || writer.representations.front() == fdds::XCDR_DATA_REPRESENTATION);
  fdds::DataReader* reader = matched_ros2_reader(
      ros_side, ros_side.topic_outside_prefix<control_msgs::msg::JointTrajectoryControllerStatePubSubType>(topic));
  ASSERT_NE(reader, nullptr);

  // A 1 kHz loop's state and command each tick, for 0.3 s.
  const double sent_at_s = realtime_now_s();
  for (uint64_t tick = 0; tick < 300; ++tick) {
    io.publish_joint_state(sample_at_tick(tick));
    io.publish_joint_command(command_at_tick(tick));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  control_msgs::msg::JointTrajectoryControllerState m;
  fdds::SampleInfo info;
  int samples = 0;
  const auto read_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (samples < 3 && std::chrono::steady_clock::now() < read_deadline) {
    if (reader->take_next_sample(&m, &info) != ReturnCode_t::RETCODE_OK) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    if (!info.valid_data) continue;
    ++samples;
    ASSERT_EQ(m.joint_names().size(), 7u);
    EXPECT_EQ(m.joint_names()[0], "panda_joint1");
    EXPECT_EQ(m.joint_names()[6], "panda_joint7");
    EXPECT_EQ(m.header().frame_id(), "panda_link0");
    for (const auto* point : {&m.reference(), &m.feedback(), &m.error(), &m.output(), &m.desired(), &m.actual()}) {
      ASSERT_EQ(point->positions().size(), 7u);
      ASSERT_EQ(point->velocities().size(), 7u);
      EXPECT_TRUE(point->accelerations().empty());
      EXPECT_TRUE(point->effort().empty());
    }
    // The tick, from the feedback's joint 1: 50 Hz of a 1 kHz loop is every 20th.
    const double tick = std::round(m.feedback().positions()[0] / 1e-4);
    EXPECT_EQ(std::fmod(tick, 20.0), 0.0) << tick;
    const runtime::JointStateSample state = sample_at_tick(static_cast<uint64_t>(tick));
    const runtime::JointCommandSample command = command_at_tick(static_cast<uint64_t>(tick));
    for (size_t i = 0; i < 7; ++i) {
      EXPECT_EQ(m.feedback().positions()[i], state.q[i]) << i;
      EXPECT_EQ(m.feedback().velocities()[i], state.dq[i]) << i;
      EXPECT_EQ(m.reference().positions()[i], command.q[i]) << "the same tick's command, joint " << i;
      EXPECT_EQ(m.reference().velocities()[i], command.dq[i]) << i;
      EXPECT_NEAR(m.error().positions()[i], 0.001 * static_cast<double>(i + 1), 1e-12) << i;
      EXPECT_NEAR(m.error().velocities()[i], 0.002, 1e-12) << i;
    }
    EXPECT_EQ(m.output().positions(), m.reference().positions());
    EXPECT_EQ(m.desired().positions(), m.reference().positions());
    EXPECT_EQ(m.desired().velocities(), m.reference().velocities());
    EXPECT_EQ(m.actual().positions(), m.feedback().positions());
    EXPECT_TRUE(m.multi_dof_joint_names().empty());
    EXPECT_TRUE(m.multi_dof_reference().transforms().empty());
    EXPECT_TRUE(m.multi_dof_actual().velocities().empty());
    const double stamp_s = m.header().stamp().sec() + 1e-9 * m.header().stamp().nanosec();
    EXPECT_GT(stamp_s, sent_at_s - 1.0);
    EXPECT_LT(stamp_s, realtime_now_s() + 1.0);
  }
  EXPECT_EQ(samples, 3);
  EXPECT_GE(io.ros2_controller_state_written(), 3u);
  ros_side.subscriber().delete_datareader(reader);
}

TEST(Ros2ControllerState, PublishesAtItsRateEachTicksStateWithThatTicksCommand) {
  const DdsSettings settings = dds_test_settings(208, "t208");
  DdsParticipant participant(settings, "daemon");
  for (const auto& [rate_hz, expected] : {std::pair{50.0, 50u}, {1000.0, 1000u}, {30.0, 30u}}) {
    Ros2Settings ros2 = panda_settings();
    ros2.controller_state_rate_hz = rate_hz;
    Ros2ControllerState state(participant, ros2);
    // One second of a 1 kHz loop, as the DDS thread sees it: several ticks' states, then
    // their commands.
    for (uint64_t tick = 0; tick < 1000; tick += 4) {
      for (uint64_t k = tick; k < tick + 4; ++k) state.offer_state(sample_at_tick(k), 0);
      for (uint64_t k = tick; k < tick + 4; ++k) state.offer_command(command_at_tick(k));
    }
    EXPECT_EQ(state.written(), expected) << rate_hz << " Hz";
  }
  Ros2ControllerState state(participant, panda_settings());
  // A state without its command yet is not written; an older command does not complete it.
  state.offer_state(sample_at_tick(10), 0);
  state.offer_command(command_at_tick(9));
  EXPECT_EQ(state.written(), 0u);
  // Its own command was dropped: the next one completes it.
  state.offer_command(command_at_tick(11));
  EXPECT_EQ(state.written(), 1u);
  state.offer_command(command_at_tick(12));
  EXPECT_EQ(state.written(), 1u) << "one write a due state";
  // Far more due states than commands (a stalled DDS thread): the newest 16 wait, and one
  // command completes them all.
  Ros2Settings every_tick = panda_settings();
  every_tick.controller_state_rate_hz = 1000.0;
  Ros2ControllerState backlog(participant, every_tick);
  for (uint64_t k = 0; k < 40; ++k) backlog.offer_state(sample_at_tick(k), 0);
  backlog.offer_command(command_at_tick(39));
  EXPECT_EQ(backlog.written(), 16u);
  Ros2Settings zero = panda_settings();
  zero.controller_state_rate_hz = 0.0;
  EXPECT_THROW(Ros2ControllerState(participant, zero), InputError);
}

TEST(Ros2Disabled, WithoutRos2SettingsNothingIsWrittenOnRtTopics) {
  WriterCatalogue catalogue;
  const DdsSettings settings = dds_test_settings(202, "t202");
  DdsParticipant observer(settings, "observer", &catalogue);
  DdsParticipant daemon_side(settings, "daemon");
  DdsControllerIo io(daemon_side, nullptr);
  for (uint64_t tick = 0; tick < 100; ++tick) io.publish_joint_state(sample_at_tick(tick));
  // helix's own topics are discovered; a writer on rt/ would come with them.
  ASSERT_TRUE(catalogue.wait_for("t202/joint_state", kDiscoveryTimeout));
  ASSERT_TRUE(catalogue.wait_for("t202/motion_reply", kDiscoveryTimeout));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_EQ(catalogue.count_with_prefix("rt/"), 0);
  EXPECT_EQ(io.ros2_joint_states_written(), 0u);
}

// Sets ROS_DOMAIN_ID for one test and restores what was there.
class RosDomainId : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv("ROS_DOMAIN_ID")) saved_ = v;
  }
  void TearDown() override {
    if (saved_) {
      setenv("ROS_DOMAIN_ID", saved_->c_str(), 1);
    } else {
      unsetenv("ROS_DOMAIN_ID");
    }
  }
  std::optional<std::string> saved_;
};

TEST_F(RosDomainId, ReplacesTheDomainWhenSet) {
  DdsSettings settings;
  settings.domain_id = 5;
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_FALSE(apply_ros_domain_id(settings));
  EXPECT_EQ(settings.domain_id, 5);
  setenv("ROS_DOMAIN_ID", "", 1);
  EXPECT_FALSE(apply_ros_domain_id(settings));
  EXPECT_EQ(settings.domain_id, 5);
  setenv("ROS_DOMAIN_ID", "42", 1);
  EXPECT_TRUE(apply_ros_domain_id(settings));
  EXPECT_EQ(settings.domain_id, 42);
  setenv("ROS_DOMAIN_ID", "0", 1);
  EXPECT_TRUE(apply_ros_domain_id(settings));
  EXPECT_EQ(settings.domain_id, 0);
}

TEST_F(RosDomainId, BadValuesAreInputErrorsNamingIt) {
  for (const char* bad : {"abc", "233", "-1", "1.5", " 7", "12x", "1000"}) {
    setenv("ROS_DOMAIN_ID", bad, 1);
    DdsSettings settings;
    try {
      apply_ros_domain_id(settings);
      ADD_FAILURE() << "'" << bad << "' accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "ROS_DOMAIN_ID");
      EXPECT_NE(std::string(e.what()).find("must be an integer in 0..232, got '" + std::string(bad) + "'"),
                std::string::npos)
          << e.what();
    }
  }
}

// Anyone on the host can publish a JointTrajectory (without DDS Security): a 1 MB joint name
// must give a short refusal, not a megabyte on helixd's stderr per sample.
TEST(Ros2JointTrajectory, ARefusalQuotesAtMostEightyCharactersOfAName) {
  trajectory_msgs::msg::JointTrajectory message;
  message.joint_names({std::string(1'000'000, 'n')});
  message.points().resize(1);
  message.points()[0].positions({0.0});
  message.points()[0].time_from_start().sec(1);
  runtime::TrajectoryPayload payload;
  std::string why;
  ASSERT_FALSE(to_payload(message, {"panda_joint1"}, 0, payload, why));
  EXPECT_EQ(why, "unknown joint '" + std::string(80, 'n') + "...' (1000000 characters)");
}

}  // namespace
}  // namespace helix::dds
