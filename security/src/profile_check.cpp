#include "helix/security/profile_check.hpp"

#include <sys/stat.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "helix/input_error.hpp"
#include "helix/security/participant_profiles.hpp"
#include "helix/security/secure_profile.hpp"

namespace helix::security {

namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string trimmed(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\n");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\n") - first + 1);
}

// "CN=op, OU=operator,O=helix" -> "CN=op,OU=operator,O=helix": the spacing RFC 2253 allows
// around separators does not make another name (helix names have no escaped characters).
std::string normalized_name(const std::string& name) {
  std::string out;
  std::stringstream parts(name);
  std::string part;
  while (std::getline(parts, part, ',')) {
    const size_t equals = part.find('=');
    if (!out.empty()) out += ",";
    out += equals == std::string::npos ? trimmed(part)
                                       : trimmed(part.substr(0, equals)) + "=" + trimmed(part.substr(equals + 1));
  }
  return out;
}

// "2025-01-31T12:00:00" (UTC) as a time point; false if it is not that shape.
bool parse_time(const char* text, TimePoint& t) {
  std::tm tm{};
  if (text == nullptr ||
      std::sscanf(text, "%d-%d-%dT%d:%d:%d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min,
                  &tm.tm_sec) != 6) {
    return false;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  t = TimePoint(std::chrono::seconds(timegm(&tm)));
  return true;
}

// How validity times appear in the reasons the checks give.
constexpr const char* kShownTime = "%Y-%m-%d %H:%M:%S UTC";

class Checker {
 public:
  Checker(const Properties& properties, std::string profile_file)
      : properties_(properties), file_(std::move(profile_file)), text_(read_text(file_)) {}

  [[noreturn]] void fail(const std::string& property, const std::string& problem) const {
    throw InputError(file_, line_of(property), property, problem);
  }

  std::string require(const std::string& property) const {
    for (const auto& [name, value] : properties_) {
      if (name == property && !value.empty()) return value;
    }
    fail(property, "missing: a secure profile needs the authentication, access control and encryption plugins "
                   "with all their files");
  }

  void require_value(const std::string& property, const std::string& expected) const {
    const std::string value = require(property);
    if (value != expected) fail(property, "is '" + value + "', expected '" + expected + "'");
  }

  // The path of a file:// property, which must name an existing file by an absolute path.
  std::string path(const std::string& property) const {
    const std::string uri = require(property);
    if (uri.rfind("file://", 0) != 0) fail(property, "must be a file:// URI, got '" + uri + "'");
    const std::string file = uri.substr(7);
    if (!fs::path(file).is_absolute()) fail(property, "must name an absolute path, got '" + uri + "'");
    if (!fs::is_regular_file(file)) fail(property, file + ": no such file");
    return file;
  }

  Certificate certificate(const std::string& property) const {
    const std::string file = path(property);
    try {
      return read_certificate(file);
    } catch (const InputError& e) {
      fail(property, e.what());
    }
  }

  // The signed document's text, verified against the permissions CA and signed by it.
  std::string signed_by(const std::string& property, const Certificate& permissions_ca) const {
    const std::string file = path(property);
    const SignedDocument document = smime_verify(read_text(file), permissions_ca);
    if (!document.problem.empty()) fail(property, file + ": " + document.problem);
    if (!document.signer || !same_certificate(document.signer, permissions_ca)) {
      fail(property, file + ": not signed by the permissions CA itself (signer " +
                         (document.signer ? subject_text(document.signer) : std::string("unknown")) + ")");
    }
    return document.content;
  }

 private:
  // The line of <name>property</name> in the profile file; 0 when not found there.
  int line_of(const std::string& property) const {
    const size_t at = text_.find("<name>" + property + "</name>");
    if (at == std::string::npos) return 0;
    return 1 + static_cast<int>(std::count(text_.begin(), text_.begin() + static_cast<long>(at), '\n'));
  }

  const Properties& properties_;
  std::string file_;
  std::string text_;
};

const char* child_text(const XMLElement* parent, const char* name) {
  const XMLElement* e = parent != nullptr ? parent->FirstChildElement(name) : nullptr;
  return e != nullptr ? e->GetText() : nullptr;
}

// The grant of `subject` in the permissions text must exist and be valid at `now`.
void check_grant(const Checker& check, const std::string& permissions, const std::string& subject, TimePoint now) {
  XMLDocument doc;
  if (doc.Parse(permissions.c_str(), permissions.size()) != tinyxml2::XML_SUCCESS) {
    check.fail(property::kPermissions, std::string("the signed permissions are not XML: ") + doc.ErrorStr());
  }
  const XMLElement* root = doc.RootElement();
  const XMLElement* list = root != nullptr ? root->FirstChildElement("permissions") : nullptr;
  for (const XMLElement* grant = list != nullptr ? list->FirstChildElement("grant") : nullptr; grant != nullptr;
       grant = grant->NextSiblingElement("grant")) {
    const XMLElement* name = grant->FirstChildElement("subject_name");
    if (name == nullptr || name->GetText() == nullptr || normalized_name(name->GetText()) != normalized_name(subject)) {
      continue;
    }
    const XMLElement* validity = grant->FirstChildElement("validity");
    TimePoint from;
    TimePoint to;
    if (!parse_time(child_text(validity, "not_before"), from) || !parse_time(child_text(validity, "not_after"), to)) {
      check.fail(property::kPermissions, "the grant for " + subject + " has no readable validity");
    }
    if (now < from || now > to) {
      check.fail(property::kPermissions, "the grant for " + subject + " is valid from " + utc_text(from, kShownTime) + " to " +
                                             utc_text(to, kShownTime) + ", not now (" + utc_text(now, kShownTime) + ")");
    }
    return;
  }
  check.fail(property::kPermissions, "no grant for this participant's subject " + subject);
}

// The deepest folder holding both a and b (absolute and normal).
fs::path shared_folder(const fs::path& a, const fs::path& b) {
  fs::path shared;
  for (auto i = a.begin(), j = b.begin(); i != a.end() && j != b.end() && *i == *j; ++i, ++j) shared /= *i;
  return shared;
}

// Up to the folder the files share and no further: above a keystore is the owner's business
// (and /tmp, writable by all, is often there).
void check_file_permissions(const Checker& check, const std::string& profile_file) {
  std::vector<std::pair<fs::path, FileKind>> files = {
      {fs::absolute(profile_file).lexically_normal(), FileKind::kFile}};
  for (const char* property : {property::kIdentityCa, property::kIdentityCertificate,
                               property::kPermissionsCa, property::kGovernance, property::kPermissions}) {
    files.emplace_back(fs::path(check.path(property)).lexically_normal(), FileKind::kFile);
  }
  files.emplace_back(fs::path(check.path(property::kPrivateKey)).lexically_normal(), FileKind::kPrivateKey);
  fs::path top = files.front().first.parent_path();
  for (const auto& file : files) top = shared_folder(top, file.first.parent_path());
  std::set<fs::path> checked;
  for (const auto& [file, kind] : files) {
    check_permissions(file.string(), kind);
    for (fs::path folder = file.parent_path(); checked.insert(folder).second; folder = folder.parent_path()) {
      check_permissions(folder.string(), FileKind::kFolder);
      if (folder == top || folder == folder.parent_path()) break;
    }
  }
}

}  // namespace

void check_permissions(const std::string& path, FileKind kind) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw InputError(path, 0, "", std::string("cannot read its permissions: ") + std::strerror(errno));
  }
  const unsigned mode = st.st_mode & 07777;
  char octal[16];
  std::snprintf(octal, sizeof octal, "%04o", mode);
  const std::string shown = std::string(" (mode ") + octal + ")";
  if (kind == FileKind::kPrivateKey) {
    if ((mode & 077) == 0) return;
    throw InputError(path, 0, "",
                     std::string("private key is ") + ((mode & 044) != 0 ? "readable by" : "open to") +
                         " group or others" + shown + "; chmod 600 it");
  }
  if ((mode & 022) == 0) return;
  throw InputError(path, 0, "",
                   std::string(kind == FileKind::kFolder ? "folder is" : "is") +
                       " writable by group or others" + shown + "; chmod go-w it");
}

bool uses_security(const Properties& properties) {
  return std::any_of(properties.begin(), properties.end(),
                     [](const auto& p) { return p.first.rfind(property::kPrefix, 0) == 0; });
}

namespace {

// The <participant> profiles of a profile file, in file order (the first of a chain of siblings).
const XMLElement* first_participant_profile(const XMLDocument& doc) {
  const XMLElement* root = doc.RootElement();
  const XMLElement* profiles = root != nullptr ? root->FirstChildElement("profiles") : nullptr;
  return profiles != nullptr ? profiles->FirstChildElement("participant") : nullptr;
}

}  // namespace

std::vector<std::string> participant_profile_names(const std::string& profile_file) {
  XMLDocument doc;
  if (doc.LoadFile(profile_file.c_str()) != tinyxml2::XML_SUCCESS) return {};
  std::vector<std::string> names;
  for (const XMLElement* p = first_participant_profile(doc); p != nullptr; p = p->NextSiblingElement("participant")) {
    if (const char* name = p->Attribute("profile_name"); name != nullptr) names.emplace_back(name);
  }
  return names;
}

Properties read_profile_properties(const std::string& profile_file, const std::string& profile_name) {
  XMLDocument doc;
  if (doc.LoadFile(profile_file.c_str()) != tinyxml2::XML_SUCCESS) {
    throw InputError(profile_file, doc.ErrorLineNum(), "", std::string("not readable XML: ") + doc.ErrorStr());
  }
  for (const XMLElement* p = first_participant_profile(doc); p != nullptr; p = p->NextSiblingElement("participant")) {
    const char* name = p->Attribute("profile_name");
    if (name == nullptr || profile_name != name) continue;
    Properties properties;
    const XMLElement* rtps = p->FirstChildElement("rtps");
    const XMLElement* policy = rtps != nullptr ? rtps->FirstChildElement("propertiesPolicy") : nullptr;
    const XMLElement* list = policy != nullptr ? policy->FirstChildElement("properties") : nullptr;
    for (const XMLElement* q = list != nullptr ? list->FirstChildElement("property") : nullptr; q != nullptr;
         q = q->NextSiblingElement("property")) {
      const XMLElement* key = q->FirstChildElement("name");
      const XMLElement* value = q->FirstChildElement("value");
      properties.emplace_back(key != nullptr && key->GetText() != nullptr ? trimmed(key->GetText()) : "",
                              value != nullptr && value->GetText() != nullptr ? trimmed(value->GetText()) : "");
    }
    return properties;
  }
  throw InputError(profile_file, 0, "profile_name", "no participant profile named '" + profile_name + "'");
}

ParticipantIdentity check_security_properties(const Properties& properties, const std::string& profile_file,
                                              TimePoint now) {
  const Checker check(properties, profile_file);
  check.require_value(property::kAuthPlugin, property::kAuthPluginValue);
  check.require_value(property::kAccessPlugin, property::kAccessPluginValue);
  check.require_value(property::kCryptoPlugin, property::kCryptoPluginValue);

  const Certificate identity_ca = check.certificate(property::kIdentityCa);
  const Certificate permissions_ca = check.certificate(property::kPermissionsCa);
  if (same_certificate(identity_ca, permissions_ca)) {
    check.fail(property::kPermissionsCa,
               "is the identity CA: with one CA for both, a participant can sign its own permissions and "
               "Fast DDS 2.9.1 does not check which CA signed them (CVE-2025-24807); use a separate "
               "permissions CA (helix security init makes one)");
  }

  const Certificate certificate = check.certificate(property::kIdentityCertificate);
  if (const std::string problem = verification_problem(certificate, identity_ca, now); !problem.empty()) {
    check.fail(property::kIdentityCertificate,
               "does not verify against the identity CA: " + problem + " (valid until " +
                   utc_text(not_after(certificate), kShownTime) + ")");
  }
  const std::string key_file = check.path(property::kPrivateKey);
  PrivateKey key;
  try {
    key = read_private_key(key_file);
  } catch (const InputError& e) {
    check.fail(property::kPrivateKey, e.what());
  }
  if (!key_matches(certificate, key)) {
    check.fail(property::kPrivateKey, key_file + ": is not the key of the identity certificate");
  }

  check.signed_by(property::kGovernance, permissions_ca);
  const std::string subject = subject_text(certificate);
  check_grant(check, check.signed_by(property::kPermissions, permissions_ca), subject, now);
  check_file_permissions(check, profile_file);
  return {subject_entry(certificate, "OU"), subject_entry(certificate, "CN"), subject, not_after(certificate)};
}

}  // namespace helix::security
