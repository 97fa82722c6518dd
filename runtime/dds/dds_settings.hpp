// Where a helix DDS participant lives: the XML profile it is created from, the domain, and the
// prefix of every topic name. Shared by helixd, helixctl, the simulated driver and the tests.
#pragma once

#include <string>

#include "config/data_files.hpp"

namespace helix::dds {

inline constexpr const char* kDefaultProfileName = "helix_loopback";
inline constexpr int kMaxDomainId = 232;  // UDP ports 7400 + 250 * domain must fit in 16 bits

struct DdsSettings {
  std::string profile_file = config::data_file("config/dds/loopback.xml", HELIX_DEFAULT_DDS_PROFILE);
  std::string profile_name = kDefaultProfileName;
  int domain_id = 0;
  std::string topic_prefix = "helix";
};

// Throws InputError naming the offending setting: domain outside 0..232, a prefix that is
// empty, starts or ends with '/', or has characters outside [A-Za-z0-9_/], a missing profile.
void validate(const DdsSettings& settings);

// ROS 2's ROS_DOMAIN_ID, when set (and not empty), replaces settings.domain_id, so helixd and
// its tools join the ROS 2 domain of the shell they run in; returns whether it did. A value
// that is not an integer in 0..232 throws InputError naming ROS_DOMAIN_ID.
bool apply_ros_domain_id(DdsSettings& settings);

// Fast DDS's own log (coloured lines on stdout: about ten "[SECURITY Error]" lines for one
// refused command) is off unless shown, so that each refusal is the one helix line naming its
// cause. The tools' --dds-log shows it; a process that never calls this keeps Fast DDS's default.
void show_fast_dds_log(bool shown);

// "<prefix>/<leaf>", e.g. "helix/joint_state".
std::string topic_name(const DdsSettings& settings, const std::string& leaf);

}  // namespace helix::dds
