// rt/joint_states as ROS 2 expects it, seen from a second Fast DDS participant: the type name
// (pkg::msg::dds_::Type_), no key, no type object, ROS 2's default QoS (a reader on exactly
// those defaults matches and receives), the names, frame and values; the rate decimation;
// nothing on rt/ without ROS 2 settings; ROS_DOMAIN_ID. Domains 200..202.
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
#include "dds_test_support.hpp"
#include "helix/input_error.hpp"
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

double realtime_now_s() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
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

  // A reader on ROS 2's defaults, written out here (rmw_qos_profile_default), not helix's.
  fdds::DataReaderQos reader_qos = fdds::DATAREADER_QOS_DEFAULT;
  reader_qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  reader_qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  reader_qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  reader_qos.history().depth = 10;
  reader_qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  fdds::DataReader* reader = ros_side.subscriber().create_datareader(
      &ros_side.topic_outside_prefix<sensor_msgs::msg::JointStatePubSubType>("rt/joint_states"), reader_qos);
  ASSERT_NE(reader, nullptr);
  const auto deadline = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  fdds::SubscriptionMatchedStatus matched;
  while (reader->get_subscription_matched_status(matched) == ReturnCode_t::RETCODE_OK && matched.current_count == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(matched.current_count, 1);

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

}  // namespace
}  // namespace helix::dds
