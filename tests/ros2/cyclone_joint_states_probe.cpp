// A ROS 2 subscriber of /joint_states as rmw_cyclonedds makes one, without ROS: Eclipse
// Cyclone DDS (C API) with types idlc generated from idl/ros2/, the DDS topic rt/joint_states,
// the type name sensor_msgs::msg::dds_::JointState_, ROS 2's default QoS and plain CDR (XCDR1).
// Run by ros2_cyclone_test as a process of its own. Prints "matched" once it matches a writer,
// then one line a sample:
//   sample <stamp sec> <stamp nanosec> <frame_id> <count> <names...> <positions...> <velocities...> <efforts>
// until --seconds have passed or SIGTERM; exit 0 if it received a sample, 1 if none, 2 bad usage.
#include <dds/dds.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "sensor_msgs/msg/JointState.h"
#include "cyclone_ros2.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

// rosidl names DDS types <pkg>::msg::dds_::<Type>_; idlc names them after the IDL's modules.
constexpr const char* kRos2TypeName = "sensor_msgs::msg::dds_::JointState_";

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  double seconds = 0.0;
  std::string config;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--domain") {
      domain = std::atoi(argv[i + 1]);
    } else if (key == "--seconds") {
      seconds = std::atof(argv[i + 1]);
    } else if (key == "--config") {
      config = argv[i + 1];
    }
  }
  if (domain < 0 || seconds <= 0.0 || config.empty() || argc != 7) {
    std::fprintf(stderr, "usage: %s --domain D --seconds S --config CYCLONE.xml\n", argv[0]);
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGINT, [](int) { g_stop = 1; });
  helix::testing::CycloneRos2Topic opened;
  if (!helix::testing::open_ros2_topic("probe", domain, config, sensor_msgs_msg_JointState_desc, kRos2TypeName,
                                       "rt/joint_states", opened)) {
    return 1;
  }
  const dds_entity_t participant = opened.participant;
  dds_qos_t* qos = helix::testing::ros2_default_qos();
  const dds_entity_t reader = dds_create_reader(participant, opened.topic, qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0) {
    std::fprintf(stderr, "probe: dds_create_reader: %s\n", dds_strretcode(reader));
    return 1;
  }

  sensor_msgs_msg_JointState* message = sensor_msgs_msg_JointState__alloc();
  void* samples[1] = {message};
  dds_sample_info_t info[1];
  bool matched = false;
  long received = 0;
  const dds_time_t deadline = dds_time() + static_cast<dds_duration_t>(seconds * 1e9);
  while (g_stop == 0 && dds_time() < deadline) {
    if (!matched) {
      dds_subscription_matched_status_t status{};
      if (dds_get_subscription_matched_status(reader, &status) == DDS_RETCODE_OK && status.current_count > 0) {
        matched = true;
        std::printf("matched\n");
      }
    }
    const dds_return_t n = dds_take(reader, samples, info, 1, 1);
    if (n <= 0) {
      dds_sleepfor(DDS_MSECS(2));
      continue;
    }
    if (!info[0].valid_data) continue;
    ++received;
    const sensor_msgs_msg_JointState& m = *message;
    std::printf("sample %d %u %s %u", m.header.stamp.sec, m.header.stamp.nanosec,
                m.header.frame_id != nullptr ? m.header.frame_id : "", m.name._length);
    for (uint32_t i = 0; i < m.name._length; ++i) std::printf(" %s", m.name._buffer[i]);
    for (uint32_t i = 0; i < m.position._length; ++i) std::printf(" %.17g", m.position._buffer[i]);
    for (uint32_t i = 0; i < m.velocity._length; ++i) std::printf(" %.17g", m.velocity._buffer[i]);
    std::printf(" efforts %u\n", m.effort._length);
  }
  sensor_msgs_msg_JointState_free(message, DDS_FREE_ALL);
  dds_delete(participant);
  std::fprintf(stderr, "probe: %ld samples\n", received);
  return received > 0 ? 0 : 1;
}
