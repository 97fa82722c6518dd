// The two XML documents of OMG DDS Security's Access-Permissions plugin, as helix uses them:
// one governance document for the domain and one permissions document per participant.
// Both are signed by the permissions CA (pki.hpp: smime_sign) before Fast DDS reads them.
#pragma once

#include <string>
#include <vector>

#include "helix/security/pki.hpp"

namespace helix::security {

// What a participant may do on helixd's topics.
enum class Role {
  kDaemon,    // helixd: publishes state, command, status and replies; subscribes to requests
              // and to the status (a second daemon on the prefix); commands an external
              // driver and reads its state
  kOperator,  // publishes motion requests; subscribes to everything helixd publishes
  kObserver,  // subscribes to the state, command and status streams only
  kDriver,    // an external arm driver (helix-sim-driver or a real arm's): publishes
              // <prefix>/driver/joint_state, subscribes <prefix>/driver/joint_command
};
const char* to_string(Role role);  // "daemon", "operator", "observer", "driver"

// Topic leaves under the prefix ("joint_state" for "<prefix>/joint_state").
struct TopicGrants {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};
TopicGrants grants_for(Role role);

// Domains 0..232, every domain helix accepts (dds_settings.hpp: kMaxDomainId).
// No unauthenticated participants, join access control on, discovery encrypted and
// liveliness signed; <prefix>/motion_request, trajectory_request and motion_reply encrypted (payload) and signed
// (submessages), every other topic access-controlled with signed payloads.
std::string governance_xml(const std::string& topic_prefix);

// One grant for `subject` (RFC 2253 text, as subject_text() prints it) over the role's topics
// for the validity period, ending in DENY.
std::string permissions_xml(const std::string& grant_name, const std::string& subject, Role role,
                            const std::string& topic_prefix, const Validity& validity);

}  // namespace helix::security
