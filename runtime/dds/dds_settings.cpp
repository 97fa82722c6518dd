#include "dds/dds_settings.hpp"

#include <cstdlib>
#include <fastdds/dds/log/Log.hpp>
#include <filesystem>

#include "helix/input_error.hpp"

namespace helix::dds {

void show_fast_dds_log(bool shown) {
  if (!shown) eprosima::fastdds::dds::Log::ClearConsumers();
}

void validate(const DdsSettings& settings) {
  if (settings.domain_id < 0 || settings.domain_id > kMaxDomainId) {
    throw InputError("", 0, "dds.domain_id",
                     "must be in 0.." + std::to_string(kMaxDomainId) + ", got " +
                         std::to_string(settings.domain_id));
  }
  const std::string& prefix = settings.topic_prefix;
  if (prefix.empty() || prefix.front() == '/' || prefix.back() == '/') {
    throw InputError("", 0, "dds.topic_prefix",
                     "must be non-empty and not start or end with '/', got '" + prefix + "'");
  }
  for (char c : prefix) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/';
    if (!ok) {
      throw InputError("", 0, "dds.topic_prefix",
                       "may hold only letters, digits, '_' and '/', got '" + prefix + "'");
    }
  }
  if (!std::filesystem::is_regular_file(settings.profile_file)) {
    throw InputError(settings.profile_file, 0, "dds.profile", "profile file not found");
  }
  if (settings.profile_name.empty()) {
    throw InputError(settings.profile_file, 0, "dds.profile_name", "must not be empty");
  }
}

bool apply_ros_domain_id(DdsSettings& settings) {
  const char* value = std::getenv("ROS_DOMAIN_ID");
  if (value == nullptr || *value == '\0') return false;
  const std::string text = value;
  int domain = -1;
  const bool digits_only = text.size() <= 3 && text.find_first_not_of("0123456789") == std::string::npos;
  if (digits_only) domain = std::stoi(text);
  if (domain < 0 || domain > kMaxDomainId) {
    throw InputError("environment", 0, "ROS_DOMAIN_ID",
                     "must be an integer in 0.." + std::to_string(kMaxDomainId) + ", got '" + text + "'");
  }
  settings.domain_id = domain;
  return true;
}

std::string topic_name(const DdsSettings& settings, const std::string& leaf) {
  return settings.topic_prefix + "/" + leaf;
}

}  // namespace helix::dds
