// The Fast DDS participant profile of a secure participant: the transport settings of a base
// profile (config/dds/loopback.xml's helix_loopback by default) plus the properties that turn
// on the three builtin DDS Security plugins (PKI-DH authentication, Access-Permissions,
// AES-GCM-GMAC) with this participant's files, as file:// URIs of absolute paths.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace helix::security {

inline constexpr const char* kSecureProfileName = "helix_secure";

// Fast DDS 2.9 property names (OMG DDS Security 1.1, section 9) and the plugins' values.
namespace property {
inline constexpr const char* kAuthPlugin = "dds.sec.auth.plugin";
inline constexpr const char* kAccessPlugin = "dds.sec.access.plugin";
inline constexpr const char* kCryptoPlugin = "dds.sec.crypto.plugin";
inline constexpr const char* kIdentityCa = "dds.sec.auth.builtin.PKI-DH.identity_ca";
inline constexpr const char* kIdentityCertificate = "dds.sec.auth.builtin.PKI-DH.identity_certificate";
inline constexpr const char* kPrivateKey = "dds.sec.auth.builtin.PKI-DH.private_key";
inline constexpr const char* kPermissionsCa = "dds.sec.access.builtin.Access-Permissions.permissions_ca";
inline constexpr const char* kGovernance = "dds.sec.access.builtin.Access-Permissions.governance";
inline constexpr const char* kPermissions = "dds.sec.access.builtin.Access-Permissions.permissions";
inline constexpr const char* kAuthPluginValue = "builtin.PKI-DH";
inline constexpr const char* kAccessPluginValue = "builtin.Access-Permissions";
inline constexpr const char* kCryptoPluginValue = "builtin.AES-GCM-GMAC";
inline constexpr const char* kPrefix = "dds.sec.";  // every security property starts so
}  // namespace property

// Absolute paths of one participant's security files.
struct SecurityFiles {
  std::string identity_ca;
  std::string identity_certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;   // signed (.p7s)
  std::string permissions;  // signed (.p7s)
};

// (name, value) pairs, paths as file:// URIs.
std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files);

// A <dds> document with the base file's transport descriptors and a copy of its participant
// profile `base_profile_name`, renamed kSecureProfileName, with the security properties
// added. Throws InputError(base_file) when the profile is missing or already has security
// properties.
std::string secure_profile_xml(const std::string& base_file, const std::string& base_profile_name,
                               const SecurityFiles& files);

}  // namespace helix::security
