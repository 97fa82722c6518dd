#include "dds/dds_settings.hpp"

#include <filesystem>

#include "helix/input_error.hpp"

namespace helix::dds {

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

std::string topic_name(const DdsSettings& settings, const std::string& leaf) {
  return settings.topic_prefix + "/" + leaf;
}

}  // namespace helix::dds
