// Checks a secure participant's files before Fast DDS sees them, so that a participant that
// would not authenticate, or that Fast DDS would refuse, stops with the reason in one line
// (file:line: 'property': problem) instead of a participant that never appears. The checks
// are those Fast DDS makes when it creates the participant (chains, signatures, the grant for
// this subject) and two it does not: the identity and permissions CAs must differ, and the
// signed documents must be signed by the permissions CA itself.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "helix/security/pki.hpp"

namespace helix::security {

using Properties = std::vector<std::pair<std::string, std::string>>;

// Who a secure participant is, from its identity certificate.
struct ParticipantIdentity {
  std::string role;  // the subject's OU: "daemon", "operator", "observer"
  std::string name;  // the subject's CN
  std::string subject;
  TimePoint certificate_expires;
};

// True if any property is a DDS Security one (dds.sec.*): then all of it must check out.
bool uses_security(const Properties& properties);

// The properties of participant profile `profile_name` in a Fast DDS XML file (for `helix
// security check`, which does not link Fast DDS). Throws InputError when there is no such
// profile.
Properties read_profile_properties(const std::string& profile_file, const std::string& profile_name);

// What others than its owner may do with a keystore file. A private key: nothing (0600 or
// stricter, as ssh wants its keys). Any other file, and the folders: read, never write, since
// whoever may replace a profile, certificate or signed document can name their own CA.
enum class FileKind { kPrivateKey, kFile, kFolder };

// Throws InputError(path, 0, "", the reason, the mode and the chmod that fixes it) when others
// may do more with `path` than `kind` allows, or when its mode cannot be read.
void check_permissions(const std::string& path, FileKind kind);

// Checks the properties Fast DDS will use; throws InputError(profile_file, line of the
// property in the file when found, property name, problem). `now` decides expiry. Last, the
// permissions (check_permissions) of the profile, of the files it names and of every folder
// from them up to the one they all share (the keystore folder for a keystore's profile):
// InputError(that path).
ParticipantIdentity check_security_properties(const Properties& properties, const std::string& profile_file,
                                              TimePoint now = current_time());

}  // namespace helix::security
