#include "helix/security/keystore.hpp"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>

#include "helix/io/atomic_file.hpp"
#include "helix/input_error.hpp"
#include "helix/io/yaml_reader.hpp"
#include "helix/security/profile_check.hpp"
#include "helix/security/secure_profile.hpp"

namespace helix::security {

namespace {

namespace fs = std::filesystem;
using io::FileAccess;
using io::write_file_atomically;

struct Authority {
  Certificate certificate;
  PrivateKey key;
};

// Where a keystore's files are once it is in place (the profiles name these paths, also while
// the keystore is still being built in a temporary folder).
struct Layout {
  fs::path root;
  fs::path private_dir() const { return root / "private"; }
  fs::path public_dir() const { return root / "public"; }
  fs::path identity_ca_key() const { return private_dir() / "identity_ca.key.pem"; }
  fs::path permissions_ca_key() const { return private_dir() / "permissions_ca.key.pem"; }
  fs::path identity_ca() const { return public_dir() / "identity_ca.cert.pem"; }
  fs::path permissions_ca() const { return public_dir() / "permissions_ca.cert.pem"; }
  fs::path governance_xml() const { return public_dir() / "governance.xml"; }
  fs::path governance() const { return public_dir() / "governance.p7s"; }
  fs::path manifest() const { return public_dir() / "keystore.yaml"; }
  fs::path participant(const std::string& name) const { return root / name; }
};

// The same path under another root: where a file of `layout` is written while building.
fs::path under(const fs::path& path, const Layout& layout, const fs::path& build_root) {
  return build_root / path.lexically_relative(layout.root);
}

void write(const fs::path& path, const std::string& content, FileAccess access = FileAccess::kShared) {
  write_file_atomically(path.string(), content, access);
  // 0644 whatever the umask: with 002 (user private groups) the files would be group-writable,
  // which the profile check refuses.
  if (access == FileAccess::kShared) ::chmod(path.c_str(), 0644);
}

void make_directory(const fs::path& path, mode_t mode) {
  if (::mkdir(path.c_str(), mode) != 0 && errno != EEXIST) {
    throw InputError(path.string(), 0, "", std::string("cannot create the folder: ") + std::strerror(errno));
  }
  ::chmod(path.c_str(), mode);  // mkdir's mode is filtered by the umask
}

fs::path make_temporary_directory(const fs::path& near) {
  std::string pattern = near.string() + ".tmp-XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw InputError(near.string(), 0, "", std::string("cannot create a temporary folder beside it: ") +
                                               std::strerror(errno));
  }
  return pattern;
}

void move_into_place(const fs::path& built, const fs::path& target) {
  if (std::rename(built.c_str(), target.c_str()) != 0) {
    throw InputError(target.string(), 0, "", std::string("cannot move the new files into place: ") +
                                                 std::strerror(errno));
  }
}

// Mirrors DdsSettings' prefix rule (runtime/dds/dds_settings.cpp), which this library cannot
// link: the prefix goes into topic names and XML text.
void check_prefix(const std::string& prefix) {
  bool ok = !prefix.empty() && prefix.front() != '/' && prefix.back() != '/';
  for (char c : prefix) {
    ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '/');
  }
  if (!ok) {
    throw InputError("", 0, "--prefix",
                     "must be letters, digits, '_' and '/', not starting or ending with '/', got '" + prefix + "'");
  }
}

Authority make_authority(const std::string& common_name, const Validity& validity) {
  Authority authority;
  authority.key = generate_key();
  authority.certificate =
      make_ca_certificate(authority.key, {"certificate authority", common_name}, validity);
  return authority;
}

// NAME's folder: key, certificate, permissions (plain and signed) and profile, written into
// `build_dir`, naming the files where `layout` will have them.
void write_participant(const Layout& layout, const fs::path& build_dir, const ParticipantSpec& spec,
                       const Authority& identity_ca, const Authority& permissions_ca, const std::string& prefix,
                       const std::string& base_profile, const std::string& base_profile_name,
                       const Validity& validity) {
  const fs::path final_dir = layout.participant(spec.name);
  const PrivateKey key = generate_key();
  const Certificate certificate =
      issue_certificate(identity_ca.certificate, identity_ca.key, key, {to_string(spec.role), spec.name}, validity);
  const std::string permissions = permissions_xml(spec.name, subject_text(certificate), spec.role, prefix, validity);

  SecurityFiles files;
  files.identity_ca = layout.identity_ca().string();
  files.identity_certificate = (final_dir / "cert.pem").string();
  files.private_key = (final_dir / "key.pem").string();
  files.permissions_ca = layout.permissions_ca().string();
  files.governance = layout.governance().string();
  files.permissions = (final_dir / "permissions.p7s").string();
  const std::string profile = secure_profile_xml(base_profile, base_profile_name, files);

  make_directory(build_dir, 0755);
  write(build_dir / "key.pem", to_pem(key), FileAccess::kOwnerOnly);
  write(build_dir / "cert.pem", to_pem(certificate));
  write(build_dir / "permissions.xml", permissions);
  write(build_dir / "permissions.p7s", smime_sign(permissions, permissions_ca.certificate, permissions_ca.key));
  write(build_dir / "profile.xml", profile);
}

Authority read_authority(const fs::path& certificate_file, const fs::path& key_file) {
  if (!fs::exists(key_file)) {
    throw InputError(key_file.string(), 0, "",
                     "the CA key is missing (kept offline?): put it back to add participants");
  }
  check_permissions(key_file.parent_path().string(), FileKind::kFolder);
  check_permissions(key_file.string(), FileKind::kPrivateKey);
  Authority authority{read_certificate(certificate_file.string()), read_private_key(key_file.string())};
  if (!key_matches(authority.certificate, authority.key)) {
    throw InputError(key_file.string(), 0, "", "is not the key of " + certificate_file.string());
  }
  return authority;
}

struct Manifest {
  std::string topic_prefix;
  std::string base_profile;
  std::string base_profile_name;
};

std::string manifest_yaml(const KeystoreOptions& options) {
  return "# helix DDS Security keystore, written by `helix security init`; `helix security add`\n"
         "# reads it to give new participants the same topics and transport settings.\n"
         "topic_prefix: " + options.topic_prefix + "\n"
         "base_profile: " + options.base_profile + "\n"
         "base_profile_name: " + options.base_profile_name + "\n";
}

// The keystore folder as an absolute path without a trailing separator.
fs::path keystore_root(const std::string& dir) {
  fs::path root = fs::absolute(dir).lexically_normal();
  return root.filename().empty() ? root.parent_path() : root;
}

Manifest read_manifest(const fs::path& file) {
  if (!fs::exists(file)) {
    throw InputError(file.string(), 0, "", "not found: is this a keystore made by `helix security init`?");
  }
  const config::YamlField root = config::YamlField::load_file(file.string());
  root.expect_only_keys({"topic_prefix", "base_profile", "base_profile_name"});
  return {root["topic_prefix"].as_string(), root["base_profile"].as_string(), root["base_profile_name"].as_string()};
}

}  // namespace

void check_participant_name(const std::string& name, const std::string& what) {
  bool ok = !name.empty() && name.size() <= 64 && std::isalnum(static_cast<unsigned char>(name.front()));
  for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-');
  if (!ok) {
    throw InputError("", 0, what,
                     "a participant name is 1-64 letters, digits, '_', '.' or '-', starting with a letter or "
                     "digit; got '" + name + "'");
  }
  if (name == "private" || name == "public" || name == kDaemonName) {
    throw InputError("", 0, what, "'" + name + "' is reserved in the keystore");
  }
}

std::vector<std::string> init_keystore(const std::string& dir, const std::vector<ParticipantSpec>& clients,
                                       const KeystoreOptions& options) {
  check_prefix(options.topic_prefix);
  const TimePoint now = current_time();
  const Validity validity = validity_for_days(options.days, now);
  const Validity ca_validity = validity_for_days(options.ca_days, now, "ca_days");
  if (!fs::is_regular_file(options.base_profile)) {
    throw InputError(options.base_profile, 0, "--base-profile", "profile file not found");
  }
  std::set<std::string> names;
  for (const ParticipantSpec& c : clients) {
    check_participant_name(c.name, std::string("--") + to_string(c.role));
    if (!names.insert(c.name).second) {
      throw InputError("", 0, std::string("--") + to_string(c.role), "'" + c.name + "' is given twice");
    }
  }
  const Layout layout{keystore_root(dir)};
  const bool exists = fs::exists(layout.root);
  if (exists && (!fs::is_directory(layout.root) || !fs::is_empty(layout.root))) {
    throw InputError(layout.root.string(), 0, "--dir", "already exists and is not empty: refusing to overwrite a keystore");
  }

  const fs::path build_root = make_temporary_directory(layout.root);
  try {
    make_directory(under(layout.private_dir(), layout, build_root), 0700);
    make_directory(under(layout.public_dir(), layout, build_root), 0755);
    // Two CAs, never one: with a shared CA a participant could sign its own permissions with
    // its identity key, and Fast DDS 2.9.1 does not check which CA signed them (CVE-2025-24807).
    const Authority identity_ca = make_authority("helix identity CA", ca_validity);
    const Authority permissions_ca = make_authority("helix permissions CA", ca_validity);
    write(under(layout.identity_ca_key(), layout, build_root), to_pem(identity_ca.key), FileAccess::kOwnerOnly);
    write(under(layout.permissions_ca_key(), layout, build_root), to_pem(permissions_ca.key), FileAccess::kOwnerOnly);
    write(under(layout.identity_ca(), layout, build_root), to_pem(identity_ca.certificate));
    write(under(layout.permissions_ca(), layout, build_root), to_pem(permissions_ca.certificate));
    const std::string governance = governance_xml(options.topic_prefix);
    write(under(layout.governance_xml(), layout, build_root), governance);
    write(under(layout.governance(), layout, build_root),
          smime_sign(governance, permissions_ca.certificate, permissions_ca.key));
    write(under(layout.manifest(), layout, build_root), manifest_yaml(options));

    std::vector<ParticipantSpec> everyone = {{kDaemonName, Role::kDaemon}};
    everyone.insert(everyone.end(), clients.begin(), clients.end());
    std::vector<std::string> profiles;
    for (const ParticipantSpec& p : everyone) {
      write_participant(layout, under(layout.participant(p.name), layout, build_root), p, identity_ca,
                        permissions_ca, options.topic_prefix, options.base_profile, options.base_profile_name,
                        validity);
      profiles.push_back((layout.participant(p.name) / "profile.xml").string());
    }
    ::chmod(build_root.c_str(), 0755);  // mkdtemp's 0700; the keys inside stay 0600 / 0700
    if (exists) fs::remove(layout.root);  // empty, checked above
    move_into_place(build_root, layout.root);
    return profiles;
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(build_root, ignored);
    throw;
  }
}

std::string add_participant(const std::string& dir, const ParticipantSpec& participant, int days) {
  return add_participant(dir, participant, validity_for_days(days));
}

std::string add_participant(const std::string& dir, const ParticipantSpec& participant, const Validity& validity) {
  check_participant_name(participant.name, std::string("--") + to_string(participant.role));
  const Layout layout{keystore_root(dir)};
  const Manifest manifest = read_manifest(layout.manifest());
  const fs::path target = layout.participant(participant.name);
  if (fs::exists(target)) {
    throw InputError(target.string(), 0, std::string("--") + to_string(participant.role),
                     "a participant of that name exists already");
  }
  const Authority identity_ca = read_authority(layout.identity_ca(), layout.identity_ca_key());
  const Authority permissions_ca = read_authority(layout.permissions_ca(), layout.permissions_ca_key());
  const fs::path build_dir = make_temporary_directory(layout.root / ("." + participant.name));
  try {
    write_participant(layout, build_dir, participant, identity_ca, permissions_ca, manifest.topic_prefix,
                      manifest.base_profile, manifest.base_profile_name, validity);
    move_into_place(build_dir, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(build_dir, ignored);
    throw;
  }
  return (target / "profile.xml").string();
}

}  // namespace helix::security
