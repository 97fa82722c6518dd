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

#include <cstdio>
#include <cstdlib>
#include <string>

#include "control_msgs/msg/JointTrajectoryControllerState.h"
#include "cyclone_ros2.hpp"

namespace {

constexpr const char* kRos2TypeName = "control_msgs::msg::dds_::JointTrajectoryControllerState_";

// idlc's sequence<double> (a struct of _length and _buffer).
template <typename Sequence>
void print_values(const Sequence& values) {
  for (uint32_t i = 0; i < values._length; ++i) std::printf(" %.17g", values._buffer[i]);
}

}  // namespace

int main(int argc, char** argv) {
  helix::testing::ProbeArguments args;
  if (!helix::testing::parse_probe_arguments(argc, argv, /*with_controller=*/true, args)) return 2;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  helix::testing::install_stop_signals();
  const std::string topic_name = "rt/" + args.controller + "/controller_state";
  helix::testing::CycloneRos2Topic opened;
  if (!helix::testing::open_ros2_topic("probe", args.domain, args.config,
                                       control_msgs_msg_JointTrajectoryControllerState_desc, kRos2TypeName,
                                       topic_name, opened)) {
    return 1;
  }
  auto* message = control_msgs_msg_JointTrajectoryControllerState__alloc();
  const long received = helix::testing::read_ros2_samples(
      opened, message, args.seconds, [](const control_msgs_msg_JointTrajectoryControllerState& m) {
        std::printf("sample %d %u %u", m.header.stamp.sec, m.header.stamp.nanosec, m.joint_names._length);
        for (uint32_t i = 0; i < m.joint_names._length; ++i) std::printf(" %s", m.joint_names._buffer[i]);
        for (const trajectory_msgs_msg_JointTrajectoryPoint* point :
             {&m.reference, &m.feedback, &m.error, &m.output, &m.desired, &m.actual}) {
          print_values(point->positions);
          print_values(point->velocities);
        }
        std::printf(" multi_dof %u %u\n", m.multi_dof_joint_names._length,
                    m.multi_dof_reference.transforms._length);
      });
  control_msgs_msg_JointTrajectoryControllerState_free(message, DDS_FREE_ALL);
  dds_delete(opened.participant);
  if (received < 0) return 1;
  std::fprintf(stderr, "probe: %ld samples\n", received);
  return received > 0 ? 0 : 1;
}
