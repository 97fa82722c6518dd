// A helix DDS Security keystore: two certificate authorities, the governance, and one folder
// per participant with everything Fast DDS needs to run it securely.
//
//   DIR/private/identity_ca.key.pem, permissions_ca.key.pem   CA keys (0600, folder 0700):
//                                                             needed only to add participants
//   DIR/public/identity_ca.cert.pem, permissions_ca.cert.pem  the two CAs (separate on purpose)
//   DIR/public/governance.xml, governance.p7s                 the domain's rules, signed
//   DIR/public/keystore.yaml                                  topic prefix and base profile
//   DIR/NAME/cert.pem, key.pem (0600)                         NAME's identity
//   DIR/NAME/permissions.xml, permissions.p7s                 NAME's grant, signed
//   DIR/NAME/profile.xml                                      participant profile helix_secure
//
// NAME is "helixd" for the daemon and the given name for each operator and observer.
#pragma once

#include <string>
#include <vector>

#include "helix/security/documents.hpp"
#include "helix/security/pki.hpp"

namespace helix::security {

inline constexpr const char* kDaemonName = "helixd";

struct KeystoreOptions {
  std::string topic_prefix = "helix";
  int days = 365;            // identity certificates and permissions grants (validity_for_days)
  int ca_days = 3650;        // the two CAs (the same range)
  std::string base_profile;  // the transport settings the profiles copy (absolute path)
  std::string base_profile_name = "helix_loopback";
};

struct ParticipantSpec {
  std::string name;
  Role role = Role::kObserver;
};

// Throws InputError naming `what` (e.g. "--operator") unless name is 1-64 characters of
// [A-Za-z0-9_.-] starting with a letter or digit, and not "private", "public" or "helixd".
void check_participant_name(const std::string& name, const std::string& what);

// Creates the keystore in dir, which must not exist or be empty: the CAs, the governance,
// helixd's identity and one per client. Built in a temporary sibling folder and renamed into
// place, so a failure leaves no half keystore. Returns the profile files written.
std::vector<std::string> init_keystore(const std::string& dir, const std::vector<ParticipantSpec>& clients,
                                       const KeystoreOptions& options);

// One more participant signed by the existing CAs (the keystore's private/ keys), valid from
// now for `days`. Returns its profile file.
std::string add_participant(const std::string& dir, const ParticipantSpec& participant, int days);
// The same with an explicit validity (a certificate that has already expired, for tests).
std::string add_participant(const std::string& dir, const ParticipantSpec& participant,
                            const Validity& validity);

}  // namespace helix::security
