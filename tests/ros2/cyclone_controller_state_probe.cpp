// A ROS 2 subscriber of /<controller>/controller_state as rmw_cyclonedds makes one, without
// ROS: Eclipse Cyclone DDS (C API) with types idlc generated from idl/ros2/, the DDS topic
// rt/<controller>/controller_state, the type name
// control_msgs::msg::dds_::JointTrajectoryControllerState_, ROS 2's default QoS, plain CDR
// (XCDR1). Run by ros2_cyclone_test as a process of its own:
//   cyclone_controller_state_probe --domain D --seconds S --config CYCLONE.xml --controller C
// Prints "matched" once it matches a writer, then one line a sample:
//   sample <stamp sec> <stamp nanosec> <count> <names...> then, for reference, feedback, error,
//   output, desired and actual in turn, <count> positions and <count> velocities;
//   then "multi_dof <names> <reference transforms>"
// until --seconds have passed or SIGTERM; exit 0 if it received a sample, 1 if none, 2 bad usage.
#include <dds/dds.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "control_msgs/msg/JointTrajectoryControllerState.h"
#include "cyclone_ros2.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

constexpr const char* kRos2TypeName = "control_msgs::msg::dds_::JointTrajectoryControllerState_";

// idlc's sequence<double> (a struct of _length and _buffer).
template <typename Sequence>
void print_values(const Sequence& values) {
  for (uint32_t i = 0; i < values._length; ++i) std::printf(" %.17g", values._buffer[i]);
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  double seconds = 0.0;
  std::string config, controller;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--domain") {
      domain = std::atoi(argv[i + 1]);
    } else if (key == "--seconds") {
      seconds = std::atof(argv[i + 1]);
    } else if (key == "--config") {
      config = argv[i + 1];
    } else if (key == "--controller") {
      controller = argv[i + 1];
    }
  }
  if (domain < 0 || seconds <= 0.0 || config.empty() || controller.empty() || argc != 9) {
    std::fprintf(stderr, "usage: %s --domain D --seconds S --config CYCLONE.xml --controller C\n", argv[0]);
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGINT, [](int) { g_stop = 1; });
  const std::string topic_name = "rt/" + controller + "/controller_state";
  helix::testing::CycloneRos2Topic opened;
  if (!helix::testing::open_ros2_topic("probe", domain, config, control_msgs_msg_JointTrajectoryControllerState_desc,
                                       kRos2TypeName, topic_name, opened)) {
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

  auto* message = control_msgs_msg_JointTrajectoryControllerState__alloc();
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
    const control_msgs_msg_JointTrajectoryControllerState& m = *message;
    std::printf("sample %d %u %u", m.header.stamp.sec, m.header.stamp.nanosec, m.joint_names._length);
    for (uint32_t i = 0; i < m.joint_names._length; ++i) std::printf(" %s", m.joint_names._buffer[i]);
    for (const trajectory_msgs_msg_JointTrajectoryPoint* point :
         {&m.reference, &m.feedback, &m.error, &m.output, &m.desired, &m.actual}) {
      print_values(point->positions);
      print_values(point->velocities);
    }
    std::printf(" multi_dof %u %u\n", m.multi_dof_joint_names._length, m.multi_dof_reference.transforms._length);
  }
  control_msgs_msg_JointTrajectoryControllerState_free(message, DDS_FREE_ALL);
  dds_delete(participant);
  std::fprintf(stderr, "probe: %ld samples\n", received);
  return received > 0 ? 0 : 1;
}
