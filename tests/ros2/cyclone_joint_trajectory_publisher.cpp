// A ROS 2 publisher of /<controller>/joint_trajectory as rmw_cyclonedds makes one, without ROS:
// Eclipse Cyclone DDS (C API), types idlc generated from idl/ros2/, the DDS topic
// rt/<controller>/joint_trajectory, the type name trajectory_msgs::msg::dds_::JointTrajectory_,
// ROS 2's default QoS, plain CDR (XCDR1). Run by ros2_cyclone_test as a process of its own:
//   cyclone_joint_trajectory_publisher --domain D --config CYCLONE.xml --controller C
//       --names n1,n2,... T,q1,q2,... [T,q1,q2,...]...
// Each point is time_from_start (s) and one position a name. Waits (at most 20 s) for a matched
// reader, prints "matched", writes one message with header.stamp zero (start now), prints
// "sent", lingers 2 s so the reliable sample is acknowledged, exit 0; 1 on a DDS error or no
// match, 2 bad usage.
#include <dds/dds.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "trajectory_msgs/msg/JointTrajectory.h"
#include "cyclone_ros2.hpp"

namespace {

constexpr const char* kRos2TypeName = "trajectory_msgs::msg::dds_::JointTrajectory_";

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string config, controller;
  std::vector<std::string> names;
  std::vector<std::vector<double>> points;  // t, q...
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 < argc && arg == "--domain") {
      domain = std::atoi(argv[++i]);
    } else if (i + 1 < argc && arg == "--config") {
      config = argv[++i];
    } else if (i + 1 < argc && arg == "--controller") {
      controller = argv[++i];
    } else if (i + 1 < argc && arg == "--names") {
      names = split(argv[++i]);
    } else {
      std::vector<double> p;
      for (const std::string& v : split(arg)) p.push_back(std::atof(v.c_str()));
      points.push_back(p);
    }
  }
  bool ok = domain >= 0 && !config.empty() && !controller.empty() && !names.empty() && !points.empty();
  for (const auto& p : points) ok = ok && p.size() == names.size() + 1;
  if (!ok) {
    std::fprintf(stderr, "usage: %s --domain D --config X --controller C --names a,b,.. T,q1,q2,.. ...\n", argv[0]);
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const std::string topic_name = "rt/" + controller + "/joint_trajectory";
  helix::testing::CycloneRos2Topic opened;
  if (!helix::testing::open_ros2_topic("publisher", domain, config, trajectory_msgs_msg_JointTrajectory_desc,
                                       kRos2TypeName, topic_name, opened)) {
    return 1;
  }
  const dds_entity_t participant = opened.participant;
  dds_qos_t* qos = helix::testing::ros2_default_qos();
  const dds_entity_t writer = dds_create_writer(participant, opened.topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) {
    std::fprintf(stderr, "publisher: dds_create_writer: %s\n", dds_strretcode(writer));
    return 1;
  }
  const dds_time_t deadline = dds_time() + DDS_SECS(20);
  for (;;) {
    dds_publication_matched_status_t status{};
    if (dds_get_publication_matched_status(writer, &status) == DDS_RETCODE_OK && status.current_count > 0) break;
    if (dds_time() > deadline) {
      std::fprintf(stderr, "publisher: no reader matched %s within 20 s\n", topic_name.c_str());
      return 1;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  std::printf("matched\n");

  // The message over buffers owned here (_release false: Cyclone frees nothing).
  std::vector<char*> name_pointers;
  for (std::string& n : names) name_pointers.push_back(n.data());
  std::vector<trajectory_msgs_msg_JointTrajectoryPoint> wire(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    trajectory_msgs_msg_JointTrajectoryPoint& w = wire[k];
    w = trajectory_msgs_msg_JointTrajectoryPoint{};
    w.positions._buffer = points[k].data() + 1;
    w.positions._length = w.positions._maximum = static_cast<uint32_t>(names.size());
    w.positions._release = false;
    const double t = points[k][0];
    w.time_from_start.sec = static_cast<int32_t>(t);
    w.time_from_start.nanosec = static_cast<uint32_t>((t - static_cast<double>(w.time_from_start.sec)) * 1e9 + 0.5);
  }
  trajectory_msgs_msg_JointTrajectory message{};
  message.header.frame_id = const_cast<char*>("");
  message.joint_names._buffer = name_pointers.data();
  message.joint_names._length = message.joint_names._maximum = static_cast<uint32_t>(names.size());
  message.joint_names._release = false;
  message.points._buffer = wire.data();
  message.points._length = message.points._maximum = static_cast<uint32_t>(wire.size());
  message.points._release = false;
  const dds_return_t written = dds_write(writer, &message);
  if (written != DDS_RETCODE_OK) {
    std::fprintf(stderr, "publisher: dds_write: %s\n", dds_strretcode(written));
    return 1;
  }
  std::printf("sent\n");
  dds_sleepfor(DDS_SECS(2));
  dds_delete(participant);
  return 0;
}
