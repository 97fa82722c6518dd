// `helix security`'s keystore, checked from outside where possible: the openssl command line
// (an implementation independent of ours) reads the CAs, verifies the identity chains and the
// S/MIME signatures; tinyxml2 reads the documents and profiles. Then the profile check refuses
// every kind of broken file with its reason.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <tinyxml2.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "helix/input_error.hpp"
#include "helix/security/keystore.hpp"
#include "helix/security/pki.hpp"
#include "helix/security/profile_check.hpp"
#include "helix/security/secure_profile.hpp"
#include "temp_file.hpp"

namespace helix::security {
namespace {

namespace fs = std::filesystem;
using helix::testing::read_text_file;
using helix::testing::run_command;
using helix::testing::TempDir;

const std::string kLoopbackProfile = std::string(HELIX_SOURCE_DIR) + "/config/dds/loopback.xml";

KeystoreOptions options(const std::string& prefix = "helix") {
  KeystoreOptions o;
  o.topic_prefix = prefix;
  o.base_profile = kLoopbackProfile;
  return o;
}

// A keystore with helixd, one operator and one observer, made once per test.
class Keystore : public ::testing::Test {
 protected:
  void SetUp() override {
    profiles_ = init_keystore(dir_, {{"op", Role::kOperator}, {"obs", Role::kObserver}, {"drv", Role::kDriver}},
                              options("arm1"));
  }
  std::string path(const std::string& relative) const { return dir_ + "/" + relative; }
  std::string openssl(const std::string& arguments) const { return "openssl " + arguments; }

  TempDir scratch_{"helix-keystore"};
  std::string dir_ = scratch_.file("ks");
  std::vector<std::string> profiles_;
};

mode_t mode_of(const std::string& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return 0;
  return st.st_mode & 0777;
}

void replace_in_file(const std::string& file, const std::string& from, const std::string& to) {
  std::string text = read_text_file(file);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file;
  text.replace(at, from.size(), to);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

// The check's failure message for a profile, or "" when it passes.
std::string check_problem(const std::string& profile, TimePoint now = current_time()) {
  try {
    check_security_properties(read_profile_properties(profile, kSecureProfileName), profile, now);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

TEST_F(Keystore, TwoSeparateP256CasWithDigitalSignatureAndKeyCertSign) {
  std::set<std::string> fingerprints;
  for (const std::string ca : {"identity_ca", "permissions_ca"}) {
    const auto text = run_command(openssl("x509 -noout -text -in " + path("public/" + ca + ".cert.pem")));
    ASSERT_EQ(text.exit_code, 0) << text.output;
    EXPECT_NE(text.output.find("ASN1 OID: prime256v1"), std::string::npos) << ca << text.output;
    EXPECT_NE(text.output.find("Signature Algorithm: ecdsa-with-SHA256"), std::string::npos) << ca;
    EXPECT_NE(text.output.find("CA:TRUE"), std::string::npos) << ca;
    EXPECT_NE(text.output.find("Digital Signature, Certificate Sign"), std::string::npos) << ca << text.output;
    // Self-signed: each verifies against itself.
    const auto self = run_command(openssl("verify -CAfile " + path("public/" + ca + ".cert.pem") + " " +
                                          path("public/" + ca + ".cert.pem")));
    EXPECT_EQ(self.exit_code, 0) << self.output;
    fingerprints.insert(
        run_command(openssl("x509 -noout -fingerprint -sha256 -in " + path("public/" + ca + ".cert.pem"))).output);
  }
  EXPECT_EQ(fingerprints.size(), 2u) << "the identity and permissions CAs are one certificate";
}

TEST_F(Keystore, IdentitiesChainToTheIdentityCaOnly) {
  for (const std::string name : {"helixd", "op", "obs"}) {
    const std::string cert = path(name + "/cert.pem");
    const auto ok = run_command(openssl("verify -CAfile " + path("public/identity_ca.cert.pem") + " " + cert));
    EXPECT_EQ(ok.exit_code, 0) << name << ": " << ok.output;
    const auto wrong = run_command(openssl("verify -CAfile " + path("public/permissions_ca.cert.pem") + " " + cert));
    EXPECT_NE(wrong.exit_code, 0) << name << " verifies against the permissions CA";
    const auto text = run_command(openssl("x509 -noout -text -in " + cert));
    EXPECT_NE(text.output.find("CA:FALSE"), std::string::npos) << name;
    EXPECT_NE(text.output.find("ASN1 OID: prime256v1"), std::string::npos) << name;
    // The key belongs to the certificate: same public key.
    const auto from_key = run_command(openssl("pkey -pubout -in " + path(name + "/key.pem")));
    const auto from_cert = run_command(openssl("x509 -noout -pubkey -in " + cert));
    EXPECT_EQ(from_key.output, from_cert.output) << name;
  }
  const auto subject = run_command(openssl("x509 -noout -subject -nameopt RFC2253 -in " + path("obs/cert.pem")));
  EXPECT_EQ(subject.output, "subject=CN=obs,OU=observer,O=helix\n");
}

TEST_F(Keystore, PrivateKeysAreOwnerOnly) {
  for (const std::string key : {"private/identity_ca.key.pem", "private/permissions_ca.key.pem", "helixd/key.pem",
                                "op/key.pem", "obs/key.pem"}) {
    EXPECT_EQ(mode_of(path(key)), 0600u) << key;
  }
  EXPECT_EQ(mode_of(path("private")), 0700u);
  EXPECT_EQ(mode_of(path("public/identity_ca.cert.pem")) & 0600u, 0600u);
  // No temporary folder or file is left beside or inside the keystore.
  for (const auto& entry : fs::recursive_directory_iterator(scratch_.path())) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST_F(Keystore, DocumentsAreSignedByThePermissionsCa) {
  for (const std::string document : {"public/governance", "helixd/permissions", "op/permissions", "obs/permissions"}) {
    const auto verified = run_command(openssl("smime -verify -in " + path(document + ".p7s") + " -CAfile " +
                                              path("public/permissions_ca.cert.pem") + " -text"));
    ASSERT_EQ(verified.exit_code, 0) << document << ": " << verified.output;
    std::string content = verified.output;  // S/MIME's canonical text has CRLF line ends
    content.erase(std::remove(content.begin(), content.end(), '\r'), content.end());
    EXPECT_NE(content.find(read_text_file(path(document + ".xml"))), std::string::npos) << document << content;
    const auto wrong = run_command(openssl("smime -verify -in " + path(document + ".p7s") + " -CAfile " +
                                           path("public/identity_ca.cert.pem") + " -text"));
    EXPECT_NE(wrong.exit_code, 0) << document << " verifies against the identity CA";
  }
}

const tinyxml2::XMLElement* first(const tinyxml2::XMLElement* e, std::initializer_list<const char*> path) {
  for (const char* name : path) e = e != nullptr ? e->FirstChildElement(name) : nullptr;
  return e;
}

std::string text_of(const tinyxml2::XMLElement* e) { return e != nullptr && e->GetText() ? e->GetText() : ""; }

TEST_F(Keystore, GovernanceClosesTheDomainAndEncryptsTheCommandTopics) {
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(path("public/governance.xml").c_str()), tinyxml2::XML_SUCCESS);
  const auto* rule = first(doc.RootElement(), {"domain_access_rules", "domain_rule"});
  ASSERT_NE(rule, nullptr);
  EXPECT_EQ(text_of(first(rule, {"allow_unauthenticated_participants"})), "false");
  EXPECT_EQ(text_of(first(rule, {"enable_join_access_control"})), "true");
  EXPECT_EQ(text_of(first(rule, {"domains", "id_range", "max"})), "232");
  std::map<std::string, std::string> data_protection;
  for (const auto* t = first(rule, {"topic_access_rules", "topic_rule"}); t != nullptr;
       t = t->NextSiblingElement("topic_rule")) {
    const std::string expression = text_of(t->FirstChildElement("topic_expression"));
    data_protection[expression] = text_of(t->FirstChildElement("data_protection_kind"));
    EXPECT_EQ(text_of(t->FirstChildElement("enable_read_access_control")), "true") << expression;
    EXPECT_EQ(text_of(t->FirstChildElement("enable_write_access_control")), "true") << expression;
  }
  EXPECT_EQ(data_protection["arm1/motion_request"], "ENCRYPT");
  EXPECT_EQ(data_protection["arm1/trajectory_request"], "ENCRYPT");
  EXPECT_EQ(data_protection["arm1/motion_reply"], "ENCRYPT");
  EXPECT_EQ(data_protection["*"], "SIGN");  // the state, command and status streams
  EXPECT_EQ(data_protection.size(), 4u);
}

struct Grant {
  std::string subject;
  std::set<std::string> publish, subscribe;
  std::string default_rule;
};

Grant read_grant(const std::string& file) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(file.c_str()), tinyxml2::XML_SUCCESS) << file;
  Grant g;
  const auto* grant = first(doc.RootElement(), {"permissions", "grant"});
  if (grant == nullptr) return g;
  EXPECT_EQ(grant->NextSiblingElement("grant"), nullptr) << "one grant per participant";
  g.subject = text_of(grant->FirstChildElement("subject_name"));
  g.default_rule = text_of(grant->FirstChildElement("default"));
  const auto* allow = grant->FirstChildElement("allow_rule");
  for (const auto* kind : {"publish", "subscribe"}) {
    for (const auto* p = allow->FirstChildElement(kind); p != nullptr; p = p->NextSiblingElement(kind)) {
      for (const auto* t = first(p, {"topics", "topic"}); t != nullptr; t = t->NextSiblingElement("topic")) {
        (std::string(kind) == "publish" ? g.publish : g.subscribe).insert(text_of(t));
      }
    }
  }
  EXPECT_EQ(allow->NextSiblingElement("allow_rule"), nullptr);
  EXPECT_EQ(grant->FirstChildElement("deny_rule"), nullptr);
  return g;
}

TEST_F(Keystore, EachRoleIsGrantedItsTopicsAndNothingElse) {
  const Grant daemon = read_grant(path("helixd/permissions.xml"));
  EXPECT_EQ(daemon.subject, "CN=helixd,OU=daemon,O=helix");
  EXPECT_EQ(daemon.publish, (std::set<std::string>{"arm1/joint_state", "arm1/joint_command",
                                                    "arm1/controller_status", "arm1/motion_reply",
                                                    "arm1/driver/joint_command"}));
  EXPECT_EQ(daemon.subscribe, (std::set<std::string>{"arm1/motion_request", "arm1/trajectory_request", "arm1/controller_status",
                                                      "arm1/driver/joint_state"}));
  const Grant op = read_grant(path("op/permissions.xml"));
  EXPECT_EQ(op.subject, "CN=op,OU=operator,O=helix");
  EXPECT_EQ(op.publish, (std::set<std::string>{"arm1/motion_request", "arm1/trajectory_request"}));
  EXPECT_EQ(op.subscribe, (std::set<std::string>{"arm1/joint_state", "arm1/joint_command",
                                                  "arm1/controller_status", "arm1/motion_reply"}));
  const Grant obs = read_grant(path("obs/permissions.xml"));
  EXPECT_EQ(obs.subject, "CN=obs,OU=observer,O=helix");
  EXPECT_TRUE(obs.publish.empty());
  EXPECT_EQ(obs.subscribe, (std::set<std::string>{"arm1/joint_state", "arm1/joint_command", "arm1/controller_status"}));
  const Grant drv = read_grant(path("drv/permissions.xml"));
  EXPECT_EQ(drv.subject, "CN=drv,OU=driver,O=helix");
  EXPECT_EQ(drv.publish, (std::set<std::string>{"arm1/driver/joint_state"}));
  EXPECT_EQ(drv.subscribe, (std::set<std::string>{"arm1/driver/joint_command"}));
  for (const Grant& g : {daemon, op, obs, drv}) EXPECT_EQ(g.default_rule, "DENY") << g.subject;
}

TEST_F(Keystore, ProfilesAreTheLoopbackTransportPlusSecurityWithAbsoluteFileUris) {
  ASSERT_EQ(profiles_.size(), 4u);
  EXPECT_EQ(profiles_[0], fs::absolute(path("helixd/profile.xml")).lexically_normal().string());
  for (const std::string& profile : profiles_) {
    tinyxml2::XMLDocument doc;
    ASSERT_EQ(doc.LoadFile(profile.c_str()), tinyxml2::XML_SUCCESS) << profile;
    const auto* profiles = first(doc.RootElement(), {"profiles"});
    ASSERT_NE(profiles, nullptr);
    const auto* participant = profiles->FirstChildElement("participant");
    ASSERT_NE(participant, nullptr);
    EXPECT_STREQ(participant->Attribute("profile_name"), "helix_secure");
    EXPECT_EQ(participant->NextSiblingElement("participant"), nullptr) << "one participant profile";
    EXPECT_EQ(text_of(first(participant, {"rtps", "useBuiltinTransports"})), "false");
    EXPECT_EQ(text_of(first(profiles, {"transport_descriptors", "transport_descriptor", "interfaceWhiteList",
                                       "address"})),
              "127.0.0.1");
    const Properties properties = read_profile_properties(profile, kSecureProfileName);
    EXPECT_EQ(properties.size(), 9u);
    for (const auto& [name, value] : properties) {
      if (value.rfind("builtin.", 0) == 0) continue;
      ASSERT_EQ(value.rfind("file:///", 0), 0u) << name << " = " << value;
      EXPECT_TRUE(fs::is_regular_file(value.substr(7))) << name << " = " << value;
    }
    EXPECT_EQ(check_problem(profile), "") << profile;
  }
}

TEST_F(Keystore, AddSignsANewClientWithTheSameCas) {
  const std::string identity_ca = read_text_file(path("public/identity_ca.cert.pem"));
  const std::string permissions_ca = read_text_file(path("public/permissions_ca.cert.pem"));
  const std::string governance = read_text_file(path("public/governance.p7s"));
  const std::string profile = add_participant(dir_, {"late", Role::kOperator}, 30);
  EXPECT_EQ(profile, fs::absolute(path("late/profile.xml")).lexically_normal().string());
  EXPECT_EQ(read_text_file(path("public/identity_ca.cert.pem")), identity_ca);
  EXPECT_EQ(read_text_file(path("public/permissions_ca.cert.pem")), permissions_ca);
  EXPECT_EQ(read_text_file(path("public/governance.p7s")), governance);
  EXPECT_EQ(run_command(openssl("verify -CAfile " + path("public/identity_ca.cert.pem") + " " +
                                path("late/cert.pem")))
                .exit_code,
            0);
  EXPECT_EQ(read_grant(path("late/permissions.xml")).publish,
            (std::set<std::string>{"arm1/motion_request", "arm1/trajectory_request"}));
  EXPECT_EQ(mode_of(path("late/key.pem")), 0600u);
  EXPECT_EQ(check_problem(profile), "");

  EXPECT_THROW(add_participant(dir_, {"late", Role::kObserver}, 30), InputError);  // exists
  EXPECT_THROW(add_participant(dir_, {"bad/name", Role::kObserver}, 30), InputError);
  EXPECT_THROW(add_participant(scratch_.file("nowhere"), {"x", Role::kObserver}, 30), InputError);
  fs::rename(path("private"), scratch_.file("offline"));  // CA keys kept elsewhere
  try {
    add_participant(dir_, {"later", Role::kObserver}, 30);
    ADD_FAILURE() << "added a participant without the CA keys";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the CA key is missing"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path("later")));
}

TEST(KeystoreInit, RefusesBadInputAndLeavesNothingBehind) {
  TempDir scratch("helix-keystore-bad");
  auto refused = [&](const std::string& dir, const std::vector<ParticipantSpec>& clients, const KeystoreOptions& o,
                     const std::string& reason) {
    try {
      init_keystore(dir, clients, o);
      ADD_FAILURE() << "accepted: " << reason;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  };
  const std::string dir = scratch.file("ks");
  refused(dir, {{"op", Role::kOperator}, {"op", Role::kObserver}}, options(), "given twice");
  refused(dir, {{"helixd", Role::kOperator}}, options(), "reserved");
  refused(dir, {{"private", Role::kObserver}}, options(), "reserved");
  refused(dir, {{"-x", Role::kOperator}}, options(), "participant name");
  refused(dir, {{"op", Role::kOperator}}, options("/bad"), "--prefix");
  KeystoreOptions missing_profile = options();
  missing_profile.base_profile_name = "no_such_profile";
  refused(dir, {{"op", Role::kOperator}}, missing_profile, "no_such_profile");
  EXPECT_FALSE(fs::exists(dir));
  for (const auto& entry : fs::directory_iterator(scratch.path())) ADD_FAILURE() << "left " << entry.path();

  fs::create_directories(scratch.file("full"));
  scratch.write("full/something", "");
  refused(scratch.file("full"), {{"op", Role::kOperator}}, options(), "not empty");
  fs::create_directories(scratch.file("empty"));
  EXPECT_EQ(init_keystore(scratch.file("empty"), {{"op", Role::kOperator}}, options()).size(), 2u);
}

// Copies the profile with one property's value replaced.
std::string profile_with(const std::string& profile, const std::string& property, const std::string& value,
                         const TempDir& scratch, const std::string& name) {
  std::string text = read_text_file(profile);
  const std::string key = "<name>" + std::string(property) + "</name>";
  const size_t at = text.find(key);
  const size_t open = text.find("<value>", at) + 7;
  const size_t close = text.find("</value>", open);
  text.replace(open, close - open, value);
  return scratch.write(name, text);
}

TEST_F(Keystore, TheCheckRefusesEveryBrokenFileWithItsReason) {
  const std::string op = path("op/profile.xml");
  ASSERT_EQ(check_problem(op), "");

  // A tampered governance (encryption of requests turned off) or permissions (a grant added).
  const std::string original_governance = read_text_file(path("public/governance.p7s"));
  replace_in_file(path("public/governance.p7s"), "<data_protection_kind>ENCRYPT", "<data_protection_kind>NONE");
  std::string problem = check_problem(op);
  EXPECT_NE(problem.find("governance': "), std::string::npos) << problem;
  EXPECT_NE(problem.find("the signature does not verify"), std::string::npos) << problem;
  std::ofstream(path("public/governance.p7s"), std::ios::trunc) << original_governance;
  replace_in_file(path("obs/permissions.p7s"), "<subscribe>", "<publish><topics><topic>arm1/motion_request</topic></topics></publish><subscribe>");
  problem = check_problem(path("obs/profile.xml"));
  EXPECT_NE(problem.find("Access-Permissions.permissions': "), std::string::npos) << problem;
  EXPECT_NE(problem.find("the signature does not verify"), std::string::npos) << problem;
  // file:line: the line of the property in the profile.
  EXPECT_EQ(problem.rfind(fs::absolute(path("obs/profile.xml")).lexically_normal().string() + ":", 0), 0u) << problem;

  // A client that signs its own permissions with its identity key: the signature is fine
  // against the identity CA, not against the permissions CA.
  const Certificate op_cert = read_certificate(path("op/cert.pem"));
  const PrivateKey op_key = read_private_key(path("op/key.pem"));
  scratch_.write("self.p7s", smime_sign(read_text_file(path("op/permissions.xml")), op_cert, op_key));
  problem = check_problem(profile_with(op, property::kPermissions, "file://" + scratch_.file("self.p7s"), scratch_, "self.xml"));
  EXPECT_NE(problem.find("the signature does not verify"), std::string::npos) << problem;
  // ... and if it points its permissions CA at the identity CA to make that verify, the
  // shared CA itself is refused (CVE-2025-24807).
  const std::string shared = profile_with(profile_with(op, property::kPermissions, "file://" + scratch_.file("self.p7s"),
                                                       scratch_, "shared1.xml"),
                                          property::kPermissionsCa, "file://" + path("public/identity_ca.cert.pem"),
                                          scratch_, "shared.xml");
  problem = check_problem(shared);
  EXPECT_NE(problem.find("CVE-2025-24807"), std::string::npos) << problem;

  // Another keystore's identity, or its permissions.
  TempDir other_scratch("helix-keystore-other");
  init_keystore(other_scratch.file("ks"), {{"op", Role::kOperator}}, options("arm1"));
  problem = check_problem(profile_with(op, property::kIdentityCertificate, "file://" + other_scratch.file("ks/op/cert.pem"),
                                       scratch_, "foreign_cert.xml"));
  EXPECT_NE(problem.find("does not verify against the identity CA"), std::string::npos) << problem;
  problem = check_problem(profile_with(op, property::kPrivateKey, "file://" + path("obs/key.pem"), scratch_, "wrong_key.xml"));
  EXPECT_NE(problem.find("is not the key of the identity certificate"), std::string::npos) << problem;
  problem = check_problem(profile_with(op, property::kPermissions, "file://" + path("helixd/permissions.p7s"), scratch_,
                                       "wrong_grant.xml"));
  EXPECT_NE(problem.find("no grant for this participant's subject CN=op,OU=operator,O=helix"), std::string::npos)
      << problem;

  // Plugins and files.
  problem = check_problem(profile_with(op, property::kCryptoPlugin, "", scratch_, "no_crypto.xml"));
  EXPECT_NE(problem.find("dds.sec.crypto.plugin': missing"), std::string::npos) << problem;
  problem = check_problem(profile_with(op, property::kGovernance, "file://" + path("public/nothing.p7s"), scratch_,
                                       "no_file.xml"));
  EXPECT_NE(problem.find("no such file"), std::string::npos) << problem;
  problem = check_problem(profile_with(op, property::kGovernance, "public/governance.p7s", scratch_, "relative.xml"));
  EXPECT_NE(problem.find("must be a file:// URI"), std::string::npos) << problem;

  // Expiry: the same profile a year and a day from now.
  problem = check_problem(op, current_time() + std::chrono::hours(24 * 366));
  EXPECT_NE(problem.find("certificate has expired"), std::string::npos) << problem;
}

TEST_F(Keystore, AnExpiredParticipantIsRefused) {
  const TimePoint now = current_time();
  const std::string profile =
      add_participant(dir_, {"expired", Role::kOperator}, Validity{now - std::chrono::hours(48), now - std::chrono::hours(24)});
  const std::string problem = check_problem(profile);
  EXPECT_NE(problem.find("certificate has expired"), std::string::npos) << problem;
  const auto text = run_command(openssl("verify -CAfile " + path("public/identity_ca.cert.pem") + " " +
                                        path("expired/cert.pem")));
  EXPECT_NE(text.exit_code, 0);
  EXPECT_NE(text.output.find("expired"), std::string::npos) << text.output;
}

// How the check names a keystore file: its absolute path.
std::string shown(const std::string& file) { return fs::absolute(file).lexically_normal().string(); }

// A private key others may read, or a file or folder others may change (a profile or document
// anyone may replace can name their own CA), is refused with the path and its mode; with the
// mode put back the profile checks out again.
TEST_F(Keystore, TheCheckRefusesFilesOthersMayReadOrChange) {
  const std::string daemon = path("helixd/profile.xml");
  ASSERT_EQ(check_problem(daemon), "");
  auto refused = [&](const std::string& file, mode_t mode, const std::string& problem) {
    const mode_t original = mode_of(file);
    ASSERT_EQ(::chmod(file.c_str(), mode), 0) << file;
    const std::string message = check_problem(daemon);
    EXPECT_NE(message.find(shown(file) + ": " + problem), std::string::npos) << file << ": " << message;
    ASSERT_EQ(::chmod(file.c_str(), original), 0) << file;
    EXPECT_EQ(check_problem(daemon), "") << file;
  };
  const std::string key = path("helixd/key.pem");
  refused(key, 0644, "private key is readable by group or others (mode 0644); chmod 600 it");
  refused(key, 0640, "private key is readable by group or others (mode 0640); chmod 600 it");
  refused(key, 0604, "private key is readable by group or others (mode 0604); chmod 600 it");
  refused(key, 0620, "private key is open to group or others (mode 0620); chmod 600 it");
  for (const std::string file :
       {"helixd/profile.xml", "helixd/permissions.p7s", "helixd/cert.pem", "public/governance.p7s",
        "public/identity_ca.cert.pem", "public/permissions_ca.cert.pem"}) {
    refused(path(file), 0666, "is writable by group or others (mode 0666); chmod go-w it");
    refused(path(file), 0664, "is writable by group or others (mode 0664); chmod go-w it");
  }
  refused(path("public/governance.p7s"), 0646, "is writable by group or others (mode 0646); chmod go-w it");
  for (const std::string& folder : {path("helixd"), path("public"), dir_}) {
    refused(folder, 0777, "folder is writable by group or others (mode 0777); chmod go-w it");
    refused(folder, 0775, "folder is writable by group or others (mode 0775); chmod go-w it");
  }
  refused(dir_, 01777, "folder is writable by group or others (mode 1777); chmod go-w it");

  // Stricter than needed passes: a key only its owner may read, documents nobody may write.
  ASSERT_EQ(::chmod(key.c_str(), 0400), 0);
  ASSERT_EQ(::chmod(path("public/governance.p7s").c_str(), 0444), 0);
  ASSERT_EQ(::chmod(path("helixd").c_str(), 0700), 0);
  EXPECT_EQ(check_problem(daemon), "");
  ASSERT_EQ(::chmod(path("helixd").c_str(), 0755), 0);

  // The tool refuses the same way, with bad input's status.
  ASSERT_EQ(::chmod(key.c_str(), 0644), 0);
  const auto r = run_command(std::string(HELIX_BIN_DIR) + "/helix security check --profile " + daemon);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(
      r.output.find(shown(key) + ": private key is readable by group or others (mode 0644); chmod 600 it"),
      std::string::npos)
      << r.output;
  ASSERT_EQ(::chmod(key.c_str(), 0600), 0);

  // `add` does not sign with a CA key others may read.
  const std::string ca_key = path("private/identity_ca.key.pem");
  ASSERT_EQ(::chmod(ca_key.c_str(), 0644), 0);
  try {
    add_participant(dir_, {"late", Role::kOperator}, 30);
    ADD_FAILURE() << "signed with a CA key others may read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(shown(ca_key) +
                                         ": private key is readable by group or others (mode 0644)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(path("late")));
}

// One character of helixd's key changed inside the private scalar: the key still parses and
// still carries the certificate's public key, so it "matches" the certificate, but it is no key
// pair (openssl pkey -check says so) and every handshake with it would fail in silence.
TEST_F(Keystore, TheCheckRefusesACorruptedPrivateKey) {
  const std::string key = path("helixd/key.pem");
  std::string text = read_text_file(key);
  // PKCS#8 of a P-256 key: 36 bytes of header (48 base64 characters), then the 32 bytes of the
  // private scalar, then the public point.
  const std::string header = "-----BEGIN PRIVATE KEY-----\nMIGHAgEAMBMGByqGSM49AgEGCCqGSM49AwEHBG0wawIBAQQg";
  ASSERT_EQ(text.rfind(header, 0), 0u) << text;
  char& scalar = text[header.size() + 8];
  scalar = scalar == 'A' ? 'B' : 'A';
  std::ofstream(key, std::ios::binary | std::ios::trunc) << text;
  ASSERT_EQ(mode_of(key), 0600u);
  const auto checked = run_command(openssl("pkey -check -noout -in " + key));
  EXPECT_NE(checked.exit_code, 0) << checked.output;
  EXPECT_EQ(run_command(openssl("pkey -pubout -in " + key)).output,
            run_command(openssl("x509 -noout -pubkey -in " + path("helixd/cert.pem"))).output);

  const std::string problem = check_problem(path("helixd/profile.xml"));
  EXPECT_NE(problem.find("PKI-DH.private_key': " + shown(key) + ": not a valid private key ("),
            std::string::npos)
      << problem;
  const auto r = run_command(std::string(HELIX_BIN_DIR) + "/helix security check --profile " +
                             path("helixd/profile.xml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(shown(key) + ": not a valid private key ("), std::string::npos) << r.output;
}

// A umask of 002 (user private groups) must not make the keystore's files group-writable, which
// its own check would then refuse.
TEST(KeystoreInit, APermissiveUmaskMakesNoFileOthersMayChange) {
  TempDir scratch("helix-keystore-umask");
  const mode_t previous = ::umask(0002);
  std::vector<std::string> profiles;
  try {
    profiles = init_keystore(scratch.file("ks"), {{"op", Role::kOperator}}, options());
  } catch (...) {
    ::umask(previous);
    throw;
  }
  ::umask(previous);
  for (const auto& entry : fs::recursive_directory_iterator(scratch.file("ks"))) {
    EXPECT_EQ(mode_of(entry.path().string()) & 022u, 0u) << entry.path();
  }
  for (const std::string& profile : profiles) EXPECT_EQ(check_problem(profile), "") << profile;
}

// X.509's GeneralizedTime ends at 9999-12-31T23:59:59Z.
constexpr long long kLastX509Second = 253402300799;

TEST(KeystoreInit, ValidityEndsNoLaterThan9999) {
  const TimePoint now = current_time();
  const long long most = (kLastX509Second - now.time_since_epoch().count()) / 86400;
  const std::string bound = "'--days': must be 1.." + std::to_string(most) +
                            " (certificates cannot be valid past 9999-12-31), got ";
  for (const long long days : {0LL, -1LL, most + 1, 100000000LL, 2147483647LL}) {
    try {
      validity_for_days(static_cast<int>(days), now);
      ADD_FAILURE() << "accepted " << days << " days";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bound + std::to_string(days)), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(utc_text(validity_for_days(static_cast<int>(most), now).not_after, "%Y-%m-%d"), "9999-12-31");

  TempDir scratch("helix-keystore-days");
  KeystoreOptions o = options();
  o.days = static_cast<int>(most + 1);
  EXPECT_THROW(init_keystore(scratch.file("ks"), {{"op", Role::kOperator}}, o), InputError);
  o = options();
  o.ca_days = static_cast<int>(most + 1);
  EXPECT_THROW(init_keystore(scratch.file("ks"), {{"op", Role::kOperator}}, o), InputError);
  for (const auto& entry : fs::directory_iterator(scratch.path())) ADD_FAILURE() << "left " << entry.path();

  // The longest validity there is: the files say 9999 and check out.
  o = options();
  o.days = static_cast<int>(most - 1);  // a day's margin for midnight UTC while the test runs
  o.ca_days = o.days;
  const std::vector<std::string> profiles = init_keystore(scratch.file("ks"), {{"op", Role::kOperator}}, o);
  const auto end = run_command("openssl x509 -noout -enddate -in " + scratch.file("ks/helixd/cert.pem"));
  EXPECT_NE(end.output.find(" 9999 GMT"), std::string::npos) << end.output;
  EXPECT_EQ(utc_text(not_after(read_certificate(scratch.file("ks/helixd/cert.pem"))), "%Y"), "9999");
  EXPECT_NE(read_text_file(scratch.file("ks/op/permissions.xml")).find("<not_after>9999-12-"),
            std::string::npos);
  for (const std::string& profile : profiles) EXPECT_EQ(check_problem(profile), "") << profile;
}

TEST(HelixSecurityCommand, InitAddAndCheckFromTheCommandLine) {
  TempDir scratch("helix-security-cli");
  const std::string helix = std::string(HELIX_BIN_DIR) + "/helix security ";
  const std::string dir = scratch.file("ks");
  auto r = run_command(helix + "init --dir " + dir + " --operator alice bob --observer carol --prefix lab/arm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("operator alice"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("observer carol"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("daemon   helixd"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("profile_name: helix_secure"), std::string::npos) << r.output;
  EXPECT_EQ(read_grant(dir + "/bob/permissions.xml").publish,
            (std::set<std::string>{"lab/arm/motion_request", "lab/arm/trajectory_request"}));

  r = run_command(helix + "add --dir " + dir + " --observer dave");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("observer dave"), std::string::npos) << r.output;
  r = run_command(helix + "check --profile " + dir + "/dave/profile.xml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ok: observer identity dave (CN=dave,OU=observer,O=helix)"), std::string::npos) << r.output;

  r = run_command(helix + "init --dir " + dir + " --operator eve");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not empty"), std::string::npos) << r.output;
  r = run_command(helix + "add --dir " + dir + " --operator alice");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run_command(helix + "check --profile " + std::string(HELIX_SOURCE_DIR) + "/config/dds/loopback.xml --profile-name helix_loopback");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a secure profile"), std::string::npos) << r.output;
  replace_in_file(dir + "/public/governance.p7s", "<allow_unauthenticated_participants>false",
                  "<allow_unauthenticated_participants>true");
  r = run_command(helix + "check --profile " + dir + "/alice/profile.xml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("governance': "), std::string::npos) << r.output;
}

// The UTC date `days` from now, as the tool prints it.
std::string date_in_days(long long days) {
  const time_t t = ::time(nullptr) + static_cast<time_t>(days * 86400);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d", &tm);
  return text;
}

TEST(HelixSecurityCommand, DaysPastTheX509RangeAreRefusedBeforeAnythingIsWritten) {
  TempDir scratch("helix-security-days");
  const std::string helix = std::string(HELIX_BIN_DIR) + "/helix security ";
  const std::string dir = scratch.file("ks");
  for (const std::string days :
       {"0", "-5", "100000000", "2147483648", "99999999999999999999999", "1e3", "7x"}) {
    const auto r = run_command(helix + "init --dir " + dir + " --operator alice --days " + days);
    EXPECT_EQ(r.exit_code, 2) << days << ": " << r.output;
    EXPECT_NE(r.output.find("'--days': must be 1.."), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(" (certificates cannot be valid past 9999-12-31), got " + days + "\n"),
              std::string::npos)
        << r.output;
    // No bound of hundreds of digits: the longest number is what was given.
    size_t longest = 0;
    for (size_t at = r.output.find_first_of("0123456789"); at != std::string::npos;
         at = r.output.find_first_of("0123456789", at)) {
      const size_t end = r.output.find_first_not_of("0123456789", at);
      longest = std::max(longest, (end == std::string::npos ? r.output.size() : end) - at);
      at = end;
    }
    EXPECT_LE(longest, std::max<size_t>(days.size(), 7)) << r.output;
    EXPECT_FALSE(fs::exists(dir)) << days;
    for (const auto& entry : fs::directory_iterator(scratch.path()))
      ADD_FAILURE() << days << " left " << entry.path();
  }

  // 100000 days fit (to about 2300): the date printed is the certificates'.
  const std::string before = date_in_days(100000);
  auto r = run_command(helix + "init --dir " + dir + " --operator alice --days 100000");
  const std::string after = date_in_days(100000);
  // The day may turn between the two dates taken around the command: either one.
  const auto says_valid_until = [&](const std::string& output, const std::string& phrase) {
    return output.find(phrase + before) != std::string::npos || output.find(phrase + after) != std::string::npos;
  };
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(says_valid_until(r.output, "certificates valid until ")) << before << "\n" << r.output;
  r = run_command(helix + "check --profile " + dir + "/alice/profile.xml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(says_valid_until(r.output, "certificate valid until ")) << before << "\n" << r.output;

  r = run_command(helix + "add --dir " + dir + " --observer bob --days 0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("(certificates cannot be valid past 9999-12-31), got 0\n"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir + "/bob"));
}

}  // namespace
}  // namespace helix::security
