// A ROS 2 subscriber of /joint_states as rmw_cyclonedds makes one, without ROS: Eclipse
// Cyclone DDS (C API) with types idlc generated from idl/ros2/, the DDS topic rt/joint_states,
// the type name sensor_msgs::msg::dds_::JointState_, ROS 2's default QoS and plain CDR (XCDR1).
// Run by ros2_cyclone_test as a process of its own. Prints "matched" once it matches a writer,
// then one line a sample:
//   sample <stamp sec> <stamp nanosec> <frame_id> <count> <names...> <positions...> <velocities...> <efforts>
// until --seconds have passed or SIGTERM; exit 0 if it received a sample, 1 if none, 2 bad usage.
#include <dds/dds.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "cyclone_ros2.hpp"
#include "sensor_msgs/msg/JointState.h"

namespace {

// rosidl names DDS types <pkg>::msg::dds_::<Type>_; idlc names them after the IDL's modules.
constexpr const char* kRos2TypeName = "sensor_msgs::msg::dds_::JointState_";

}  // namespace

int main(int argc, char** argv) {
  helix::testing::ProbeArguments args;
  if (!helix::testing::parse_probe_arguments(argc, argv, /*with_controller=*/false, args)) return 2;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  helix::testing::install_stop_signals();
  helix::testing::CycloneRos2Topic opened;
  if (!helix::testing::open_ros2_topic("probe", args.domain, args.config, sensor_msgs_msg_JointState_desc,
                                       kRos2TypeName, "rt/joint_states", opened)) {
    return 1;
  }
  sensor_msgs_msg_JointState* message = sensor_msgs_msg_JointState__alloc();
  const long received = helix::testing::read_ros2_samples(
      opened, message, args.seconds, [](const sensor_msgs_msg_JointState& m) {
        std::printf("sample %d %u %s %u", m.header.stamp.sec, m.header.stamp.nanosec,
                    m.header.frame_id != nullptr ? m.header.frame_id : "", m.name._length);
        for (uint32_t i = 0; i < m.name._length; ++i) std::printf(" %s", m.name._buffer[i]);
        for (uint32_t i = 0; i < m.position._length; ++i) std::printf(" %.17g", m.position._buffer[i]);
        for (uint32_t i = 0; i < m.velocity._length; ++i) std::printf(" %.17g", m.velocity._buffer[i]);
        std::printf(" efforts %u\n", m.effort._length);
      });
  sensor_msgs_msg_JointState_free(message, DDS_FREE_ALL);
  dds_delete(opened.participant);
  if (received < 0) return 1;
  std::fprintf(stderr, "probe: %ld samples\n", received);
  return received > 0 ? 0 : 1;
}
