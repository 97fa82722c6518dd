#include "dds/ros2_joint_trajectory.hpp"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "dds/qos.hpp"
#include "helix/input_error.hpp"
#include "helix/quoted_token.hpp"
#include "trajectory_msgs/msg/JointTrajectoryPubSubTypes.h"

namespace helix::dds {

namespace {

using eprosima::fastrtps::types::ReturnCode_t;

// A stamp this far ahead of now still counts as now (clocks of two hosts, a message in flight).
constexpr int64_t kStartSlack_ns = 10'000'000;

int64_t realtime_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

}  // namespace

std::string ros2_joint_trajectory_topic(const std::string& controller_name) {
  return "rt/" + controller_name + "/joint_trajectory";
}

bool to_payload(const trajectory_msgs::msg::JointTrajectory& in, const std::vector<std::string>& joint_names,
                int64_t now_realtime_ns, runtime::TrajectoryPayload& out, std::string& why) {
  const size_t n = joint_names.size();
  out.point_count = 0;
  out.joint_count = static_cast<uint8_t>(n);
  out.has_times = true;
  out.has_velocities = false;
  out.has_accelerations = false;
  const int64_t stamp_ns = static_cast<int64_t>(in.header().stamp().sec()) * 1'000'000'000 +
                           static_cast<int64_t>(in.header().stamp().nanosec());
  if (stamp_ns != 0 && stamp_ns > now_realtime_ns + kStartSlack_ns) {
    why = "header.stamp is " + std::to_string(static_cast<double>(stamp_ns - now_realtime_ns) * 1e-9) +
          " s in the future: a delayed start is not supported (use 0: start now)";
    return false;
  }
  if (in.points().empty()) return true;  // an empty trajectory stops
  if (in.points().size() > static_cast<size_t>(runtime::kMaxTrajectoryPoints)) {
    why = std::to_string(in.points().size()) + " points: at most " + std::to_string(runtime::kMaxTrajectoryPoints);
    return false;
  }
  // column[j]: the message's column of the model's joint j.
  std::vector<size_t> column(n, SIZE_MAX);
  for (size_t c = 0; c < in.joint_names().size(); ++c) {
    size_t j = 0;
    while (j < n && joint_names[j] != in.joint_names()[c]) ++j;
    if (j == n) {
      why = "unknown joint " + quoted_token(in.joint_names()[c]);
      return false;
    }
    if (column[j] != SIZE_MAX) {
      why = "joint " + quoted_token(in.joint_names()[c]) + " named twice";
      return false;
    }
    column[j] = c;
  }
  for (size_t j = 0; j < n; ++j) {
    if (column[j] == SIZE_MAX) {
      why = "joint " + quoted_token(joint_names[j]) + " missing";
      return false;
    }
  }
  const size_t columns = in.joint_names().size();
  const auto& first = in.points()[0];
  out.has_velocities = !first.velocities().empty();
  out.has_accelerations = !first.accelerations().empty();
  for (size_t k = 0; k < in.points().size(); ++k) {
    const auto& p = in.points()[k];
    const std::string where = "point " + std::to_string(k + 1) + ": ";
    if (p.positions().size() != columns) {
      why = where + std::to_string(p.positions().size()) + " positions for " + std::to_string(columns) + " joints";
      return false;
    }
    if (p.velocities().size() != (out.has_velocities ? columns : 0) ||
        p.accelerations().size() != (out.has_accelerations ? columns : 0)) {
      why = where + "velocities and accelerations must be given for every joint of every point, or for none";
      return false;
    }
    out.time_from_start_s[k] =
        static_cast<double>(p.time_from_start().sec()) + 1e-9 * static_cast<double>(p.time_from_start().nanosec());
    for (size_t j = 0; j < n; ++j) {
      out.q[k][j] = p.positions()[column[j]];
      out.dq[k][j] = out.has_velocities ? p.velocities()[column[j]] : 0.0;
      out.ddq[k][j] = out.has_accelerations ? p.accelerations()[column[j]] : 0.0;
    }
  }
  out.point_count = static_cast<uint16_t>(in.points().size());
  return true;
}

Ros2JointTrajectory::Ros2JointTrajectory(DdsParticipant& participant, const Ros2Settings& settings,
                                         eprosima::fastdds::dds::DataReaderListener* wake)
    : participant_(participant),
      topic_(ros2_joint_trajectory_topic(settings.controller_name)),
      joint_names_(settings.joint_names) {
  reader_ = participant_.subscriber().create_datareader(
      &participant_.topic_outside_prefix<trajectory_msgs::msg::JointTrajectoryPubSubType>(topic_),
      ros2_default_reader_qos(), wake, fdds::StatusMask::data_available());
  if (reader_ == nullptr && !participant_.identity()) {
    throw InputError("", 0, "ros2", "Fast DDS could not create the " + topic_ + " reader");
  }
}

Ros2JointTrajectory::~Ros2JointTrajectory() {
  if (reader_ == nullptr) return;
  reader_->set_listener(nullptr);
  participant_.subscriber().delete_datareader(reader_);
}

Ros2JointTrajectory::Take Ros2JointTrajectory::take(runtime::TrajectoryPayload& out) {
  if (reader_ == nullptr) return Take::kNone;
  fdds::SampleInfo info;
  while (reader_->take_next_sample(&message_, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    std::string why;
    if (to_payload(message_, joint_names_, realtime_ns(), out, why)) return Take::kTrajectory;
    refused(why.c_str());
  }
  return Take::kNone;
}

void Ros2JointTrajectory::refused(const char* reason) {
  refusals_.fetch_add(1, std::memory_order_relaxed);
  std::fprintf(stderr, "helixd: %s: trajectory refused: %s\n", topic_.c_str(), reason);
}

}  // namespace helix::dds
