// Shared by the DDS tests: settings on the default loopback profile with a domain id and a
// topic prefix of the test's own, so parallel ctest runs never see each other's traffic.
#pragma once

#include <chrono>
#include <string>

#include "dds/dds_settings.hpp"

namespace helix::testing {

// Domain ids 140..199 are reserved for the DDS tests; each test takes its own.
inline dds::DdsSettings dds_test_settings(int domain_id, const std::string& prefix) {
  dds::DdsSettings settings;
  settings.domain_id = domain_id;
  settings.topic_prefix = prefix;
  return settings;
}

// Upper bound on discovery between two participants on loopback: it takes tens of ms, a
// loaded 2-core machine may need a few seconds.
inline constexpr std::chrono::seconds kDiscoveryTimeout{20};

}  // namespace helix::testing
