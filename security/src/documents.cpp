#include "helix/security/documents.hpp"

#include <ctime>
#include <sstream>

namespace helix::security {

namespace {

// The topics helixd creates (runtime/dds/dds_controller_io.cpp) and those between helixd and
// an external arm driver (runtime/dds/dds_arm_backend.hpp: kDriverStateLeaf, kDriverCommandLeaf).
constexpr const char* kStatus = "controller_status";
constexpr const char* kDriverState = "driver/joint_state";
constexpr const char* kDriverCommand = "driver/joint_command";
const std::vector<std::string> kStreams = {"joint_state", "joint_command", kStatus};
constexpr const char* kRequest = "motion_request";
constexpr const char* kTrajectoryRequest = "trajectory_request";
constexpr const char* kReply = "motion_reply";

// Every domain id helix accepts: ports 7400 + 250 * domain must fit in 16 bits.
constexpr int kLastDomain = 232;

std::string domains_xml(const char* indent) {
  std::ostringstream out;
  out << indent << "<domains><id_range><min>0</min><max>" << kLastDomain << "</max></id_range></domains>\n";
  return out.str();
}

// The element order is the OMG schema's; Fast DDS 2.9.1's parser insists on it.
void topic_rule(std::ostringstream& out, const std::string& expression, const char* metadata,
                const char* data) {
  out << "        <topic_rule>\n"
      << "          <topic_expression>" << expression << "</topic_expression>\n"
      << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      << "          <enable_read_access_control>true</enable_read_access_control>\n"
      << "          <enable_write_access_control>true</enable_write_access_control>\n"
      << "          <metadata_protection_kind>" << metadata << "</metadata_protection_kind>\n"
      << "          <data_protection_kind>" << data << "</data_protection_kind>\n"
      << "        </topic_rule>\n";
}

void topic_list(std::ostringstream& out, const char* kind, const std::string& prefix,
                const std::vector<std::string>& leaves) {
  if (leaves.empty()) return;
  out << "        <" << kind << ">\n          <topics>\n";
  for (const std::string& leaf : leaves) out << "            <topic>" << prefix << "/" << leaf << "</topic>\n";
  out << "          </topics>\n        </" << kind << ">\n";
}

}  // namespace

const char* to_string(Role role) {
  switch (role) {
    case Role::kDaemon:
      return "daemon";
    case Role::kOperator:
      return "operator";
    case Role::kDriver:
      return "driver";
    case Role::kObserver:
      break;
  }
  return "observer";
}

TopicGrants grants_for(Role role) {
  TopicGrants grants;
  switch (role) {
    case Role::kDaemon:
      grants.publish = kStreams;
      grants.publish.push_back(kReply);
      // controller_status too: helixd watches for a second daemon on its prefix
      // (runtime/dds/daemon_presence.hpp) and faults when one appears.
      grants.subscribe = {kRequest, kTrajectoryRequest, kStatus};
      // The external backend: helixd commands the driver and reads its measured state.
      grants.publish.push_back(kDriverCommand);
      grants.subscribe.push_back(kDriverState);
      break;
    case Role::kDriver:
      grants.publish = {kDriverState};
      grants.subscribe = {kDriverCommand};
      break;
    case Role::kOperator:
      grants.publish = {kRequest, kTrajectoryRequest};
      grants.subscribe = kStreams;
      grants.subscribe.push_back(kReply);
      break;
    case Role::kObserver:
      grants.subscribe = kStreams;
      break;
  }
  return grants;
}

std::string governance_xml(const std::string& topic_prefix) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_governance.xsd\">\n"
      << "  <domain_access_rules>\n"
      << "    <domain_rule>\n"
      << domains_xml("      ")
      << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      << "      <enable_join_access_control>true</enable_join_access_control>\n"
      << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
      << "      <liveliness_protection_kind>SIGN</liveliness_protection_kind>\n"
      << "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
      << "      <topic_access_rules>\n";
  // The first matching rule applies: the command topics first, then everything else.
  topic_rule(out, topic_prefix + "/" + kRequest, "SIGN", "ENCRYPT");
  topic_rule(out, topic_prefix + "/" + kTrajectoryRequest, "SIGN", "ENCRYPT");
  topic_rule(out, topic_prefix + "/" + kReply, "SIGN", "ENCRYPT");
  topic_rule(out, "*", "NONE", "SIGN");
  out << "      </topic_access_rules>\n"
      << "    </domain_rule>\n"
      << "  </domain_access_rules>\n"
      << "</dds>\n";
  return out.str();
}

std::string permissions_xml(const std::string& grant_name, const std::string& subject, Role role,
                            const std::string& topic_prefix, const Validity& validity) {
  const TopicGrants grants = grants_for(role);
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_permissions.xsd\">\n"
      << "  <permissions>\n"
      << "    <grant name=\"" << grant_name << "\">\n"
      << "      <subject_name>" << subject << "</subject_name>\n"
      << "      <validity>\n"
      << "        <not_before>" << utc_text(validity.not_before, "%Y-%m-%dT%H:%M:%S") << "</not_before>\n"
      << "        <not_after>" << utc_text(validity.not_after, "%Y-%m-%dT%H:%M:%S") << "</not_after>\n"
      << "      </validity>\n"
      << "      <allow_rule>\n"
      << domains_xml("        ");
  topic_list(out, "publish", topic_prefix, grants.publish);
  topic_list(out, "subscribe", topic_prefix, grants.subscribe);
  out << "      </allow_rule>\n"
      << "      <default>DENY</default>\n"
      << "    </grant>\n"
      << "  </permissions>\n"
      << "</dds>\n";
  return out.str();
}

}  // namespace helix::security
