// helixd under DDS Security, as processes on the loopback: helixd on a keystore's helixd
// profile, helixctl on an operator's or an observer's; a plain participant, a foreign identity
// and clients that skip helix's own checks (Fast DDS participants made directly in this
// process: what a hostile client would run) try their luck. "The arm did not move" is read
// back as the operator would, with helixctl state. Each test has its own DDS domain (170..179)
// and keystore, so the tests run in parallel with the rest of the suite; 178 has no helixd.
#include <arpa/inet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

#include "child_process.hpp"
#include "dds/conversions.hpp"
#include "dds/dds_client.hpp"
#include "dds/dds_participant.hpp"
#include "dds/qos.hpp"
#include "helix/msg/MotionRequestPubSubTypes.h"
#include "helix/security/keystore.hpp"
#include "helix/security/pki.hpp"
#include "helix/security/secure_profile.hpp"
#include "temp_file.hpp"

namespace helix::security {
namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
using helix::testing::ChildProcess;
using helix::testing::CommandResult;
using helix::testing::read_text_file;
using helix::testing::run_command;
using helix::testing::TempDir;
using Seconds = std::chrono::duration<double>;

const std::string kBin = HELIX_BIN_DIR;
const std::string kSource = HELIX_SOURCE_DIR;
const std::string kLoopbackProfile = kSource + "/config/dds/loopback.xml";
// The simulated arm's start (config/helixd.yaml), rad, as helixctl state prints it.
const std::vector<double> kStart = {0, 0, 0, -M_PI / 2, 0, M_PI / 2, 0};

// The joint values of `helixctl state` output ("seq N t T q q1 ... qN"); empty if none.
std::vector<double> joint_values(const std::string& output) {
  std::vector<double> q;
  const size_t at = output.find(" q ");
  if (at == std::string::npos) return q;
  std::istringstream in(output.substr(at + 3));
  double v = 0;
  while (in >> v) q.push_back(v);
  return q;
}

bool near(const std::vector<double>& a, const std::vector<double>& b, double tolerance = 1e-3) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > tolerance) return false;
  }
  return true;
}

std::string text(const std::vector<double>& q) {
  std::ostringstream out;
  for (double v : q) out << v << " ";
  return out.str();
}

// A keystore (helixd, operator "op", observer "obs", driver "drv") for the test's prefix,
// and helixd on it.
class SecureArm {
 public:
  explicit SecureArm(int domain)
      : domain_(domain), prefix_("s" + std::to_string(domain)), scratch_("helix-secure-" + std::to_string(domain)) {
    KeystoreOptions options;
    options.topic_prefix = prefix_;
    options.base_profile = kLoopbackProfile;
    init_keystore(keystore(), {{"op", Role::kOperator}, {"obs", Role::kObserver}, {"drv", Role::kDriver}}, options);
  }

  std::string keystore() const { return scratch_.file("ks"); }
  std::string profile(const std::string& name) const { return keystore() + "/" + name + "/profile.xml"; }
  std::string file(const std::string& relative) const { return keystore() + "/" + relative; }
  const TempDir& scratch() const { return scratch_; }
  int domain() const { return domain_; }
  const std::string& prefix() const { return prefix_; }

  // helixd on config/helixd.yaml, on this domain and prefix, with `profile_file` (the
  // keystore's helixd profile unless told; "" for plain DDS) and `backend`.
  ChildProcess& start_daemon(const std::string& profile_file, const std::string& backend = "simulated") {
    std::string yaml = read_text_file(kSource + "/config/helixd.yaml");
    yaml = std::regex_replace(yaml, std::regex("backend: *simulated"), "backend: " + backend);
    // A driver descheduled for 50 ms on a loaded machine is not a lost arm here.
    yaml = std::regex_replace(yaml, std::regex("stale_state_timeout_s: *0\\.05"), "stale_state_timeout_s: 0.5");
    yaml = std::regex_replace(yaml, std::regex("robot_model: *panda.yaml"), "robot_model: " + kSource + "/config/panda.yaml");
    yaml = std::regex_replace(yaml, std::regex("domain_id: *0"), "domain_id: " + std::to_string(domain_));
    std::string dds = "topic_prefix: " + prefix_;
    if (!profile_file.empty()) dds += "\n  profile_file: " + profile_file + "\n  profile_name: helix_secure";
    yaml = std::regex_replace(yaml, std::regex("topic_prefix: *helix"), dds);
    const std::string config = scratch_.write("helixd-" + std::to_string(daemons_.size()) + ".yaml", yaml);
    daemons_.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{kBin + "/helixd", "--config", config},
        scratch_.file("helixd-" + std::to_string(daemons_.size()) + ".log")));
    return *daemons_.back();
  }
  ChildProcess& start_daemon() { return start_daemon(profile("helixd")); }

  // helix-sim-driver as the keystore's participant `name`, on this domain and prefix.
  ChildProcess& start_driver(const std::string& name) {
    daemons_.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{kBin + "/helix-sim-driver", "--profile", profile(name), "--profile-name",
                                 "helix_secure", "--domain", std::to_string(domain_), "--prefix", prefix_},
        scratch_.file("driver-" + name + ".log")));
    return *daemons_.back();
  }

  // helixctl as `name` of the keystore (or with `profile_file`), on this domain and prefix.
  std::string ctl_with(const std::string& profile_file, const std::string& arguments, double timeout_s = 20) const {
    std::ostringstream command;
    command << kBin << "/helixctl --profile " << profile_file << " --profile-name helix_secure --domain " << domain_
            << " --prefix " << prefix_ << " --timeout " << timeout_s << " " << arguments;
    return command.str();
  }
  std::string ctl(const std::string& name, const std::string& arguments, double timeout_s = 20) const {
    return ctl_with(profile(name), arguments, timeout_s);
  }
  std::string plain_ctl(const std::string& arguments, double timeout_s) const {
    std::ostringstream command;
    command << kBin << "/helixctl --domain " << domain_ << " --prefix " << prefix_ << " --timeout " << timeout_s << " "
            << arguments;
    return command.str();
  }

  // Where the arm is, read by the operator; empty if it could not be read.
  std::vector<double> joints() const { return joint_values(run_command(ctl("op", "state")).output); }

 private:
  int domain_;
  std::string prefix_;
  TempDir scratch_;
  std::vector<std::unique_ptr<ChildProcess>> daemons_;
};

// A Fast DDS participant made here from the loopback profile plus `properties`, without
// helix's checks, with a motion_request writer (a client built without helix) or reader (a
// daemon's side, for the shared-CA case).
class RawClient {
 public:
  enum class Endpoint { kRequestWriter, kRequestReader };

  RawClient(int domain, const std::string& prefix, const Properties& properties,
            Endpoint endpoint = Endpoint::kRequestWriter) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    factory->load_XML_profiles_file(kLoopbackProfile);  // a second load only reports the profile exists
    fdds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(dds::kDefaultProfileName, qos) != ReturnCode::RETCODE_OK) return;
    qos.name("raw-client");
    for (const auto& [name, value] : properties) qos.properties().properties().emplace_back(name, value);
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos);
    if (participant_ == nullptr) return;
    fdds::TypeSupport type(new msg::MotionRequestPubSubType());
    type.register_type(participant_);
    fdds::Topic* topic = participant_->create_topic(prefix + "/motion_request", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) return;
    if (endpoint == Endpoint::kRequestWriter) {
      fdds::Publisher* publisher = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
      if (publisher != nullptr) writer_ = publisher->create_datawriter(topic, dds::request_writer_qos());
    } else {
      fdds::Subscriber* subscriber = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
      if (subscriber != nullptr) reader_ = subscriber->create_datareader(topic, dds::request_reader_qos());
    }
  }
  ~RawClient() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  bool created() const { return participant_ != nullptr; }
  bool has_writer() const { return writer_ != nullptr; }
  bool has_reader() const { return reader_ != nullptr; }

  // True once the other side (helixd's reader, or some writer) matched within `timeout`.
  bool wait_matched(Seconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      int32_t matched = 0;
      if (writer_ != nullptr) {
        fdds::PublicationMatchedStatus status;
        writer_->get_publication_matched_status(status);
        matched = status.current_count;
      } else if (reader_ != nullptr) {
        fdds::SubscriptionMatchedStatus status;
        reader_->get_subscription_matched_status(status);
        matched = status.current_count;
      }
      if (matched > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  bool move_joints(const std::vector<double>& q) {
    runtime::MotionRequest request;
    request.id = 4242;
    request.kind = runtime::RequestKind::kMoveJoints;
    request.joint_count = static_cast<uint8_t>(q.size());
    for (size_t i = 0; i < q.size(); ++i) request.q_target[i] = q[i];
    msg::MotionRequest wire;
    dds::to_idl(request, wire);
    return writer_->write(&wire, fdds::HANDLE_NIL) == ReturnCode::RETCODE_OK;
  }

 private:
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

SecurityFiles files_of(const SecureArm& arm, const std::string& name) {
  SecurityFiles f;
  f.identity_ca = arm.file("public/identity_ca.cert.pem");
  f.identity_certificate = arm.file(name + "/cert.pem");
  f.private_key = arm.file(name + "/key.pem");
  f.permissions_ca = arm.file("public/permissions_ca.cert.pem");
  f.governance = arm.file("public/governance.p7s");
  f.permissions = arm.file(name + "/permissions.p7s");
  return f;
}

Properties properties_of(const SecurityFiles& files) {
  Properties out;
  for (const auto& p : security_properties(files)) out.push_back(p);
  return out;
}

bool wait_for_daemon(const SecureArm& arm, ChildProcess& daemon) {
  const CommandResult r = run_command(arm.ctl("op", "status"));
  return r.exit_code == 0 && daemon.running();
}

const std::vector<double> kTarget = {10 * M_PI / 180, -10 * M_PI / 180, 5 * M_PI / 180, -100 * M_PI / 180, 0,
                                     95 * M_PI / 180, 10 * M_PI / 180};
const std::string kTargetArguments = "move-joints --deg 10 -10 5 -100 0 95 10";

TEST(SecureHelixd, TheOperatorMovesTheArmTheObserverOnlyWatches) {
  SecureArm arm(170);
  ChildProcess& daemon = arm.start_daemon();
  ASSERT_TRUE(wait_for_daemon(arm, daemon)) << daemon.log();
  EXPECT_NE(daemon.log().find("helixd: running"), std::string::npos) << daemon.log();
  // The keystore grants helix's own topics only: helixd says that each ROS 2 topic is idle.
  for (const char* idle : {"grant no rt/joint_states: not written",
                           "grant no rt/joint_trajectory_controller/controller_state: not written",
                           "grant no rt/joint_trajectory_controller/joint_trajectory: not read"}) {
    EXPECT_NE(daemon.log().find(idle), std::string::npos) << idle << "\n" << daemon.log();
  }

  CommandResult r = run_command(arm.ctl("op", kTargetArguments));
  ASSERT_EQ(r.exit_code, 0) << r.output << daemon.log();
  EXPECT_NE(r.output.find("completed"), std::string::npos) << r.output;

  r = run_command(arm.ctl("obs", "state"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(near(joint_values(r.output), kTarget)) << r.output;
  r = run_command(arm.ctl("obs", "status"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("state "), std::string::npos) << r.output;
  // The keystore's profile.xml holds one participant profile: --profile alone names it.
  std::string without_name = arm.ctl("obs", "status");
  without_name.replace(without_name.find(" --profile-name helix_secure"), 28, "");
  r = run_command(without_name);
  EXPECT_EQ(r.exit_code, 0) << without_name << "\n" << r.output;
  EXPECT_NE(r.output.find("state "), std::string::npos) << r.output;

  // The observer may not create a motion_request writer: refused before anything is sent.
  r = run_command(arm.ctl("obs", "move-joints --deg 0 0 0 -90 0 90 0"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("helixctl: not permitted to command this daemon (observer identity obs)"),
            std::string::npos)
      << r.output;
  // That one line is all it prints: Fast DDS's own log (ten coloured [SECURITY Error] lines)
  // only with --dds-log.
  EXPECT_EQ(r.output.find("SECURITY"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  r = run_command(arm.ctl("obs", "--dds-log move-joints --deg 0 0 0 -90 0 90 0"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("SECURITY"), std::string::npos) << r.output;
  r = run_command(arm.ctl("obs", "stop"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_TRUE(near(arm.joints(), kTarget)) << text(arm.joints());
  EXPECT_TRUE(daemon.running());
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
}

// backend: external under DDS Security: helixd commands a driver that holds the driver identity.
TEST(SecureHelixd, TheDriverIdentityCarriesTheExternalBackend) {
  SecureArm arm(179);
  ChildProcess& driver = arm.start_driver("drv");
  ChildProcess& daemon = arm.start_daemon(arm.profile("helixd"), "external");
  ASSERT_TRUE(wait_for_daemon(arm, daemon)) << daemon.log() << driver.log();
  const CommandResult r = run_command(arm.ctl("op", kTargetArguments));
  ASSERT_EQ(r.exit_code, 0) << r.output << daemon.log() << driver.log();
  EXPECT_NE(r.output.find("completed"), std::string::npos) << r.output;
  EXPECT_TRUE(near(arm.joints(), kTarget)) << text(arm.joints());
  EXPECT_TRUE(driver.running()) << driver.log();
  EXPECT_EQ(daemon.stop(), 0) << daemon.log();
  EXPECT_EQ(driver.stop(), 0) << driver.log();
}

TEST(SecureHelixd, APlainParticipantSeesNothingAndGetsNoAnswer) {
  SecureArm arm(171);
  ChildProcess& daemon = arm.start_daemon();
  ASSERT_TRUE(wait_for_daemon(arm, daemon)) << daemon.log();

  dds::DdsSettings plain;
  plain.domain_id = arm.domain();
  plain.topic_prefix = arm.prefix();
  dds::DdsParticipant participant(plain, "plain");
  EXPECT_FALSE(participant.identity().has_value());
  dds::DdsClient client(participant);
  EXPECT_FALSE(client.wait_for_streams(Seconds(5))) << "a plain reader matched helixd's streams";
  runtime::JointStateSample state;
  uint64_t stamp = 0;
  EXPECT_FALSE(client.next_state(state, stamp, Seconds(1)));
  EXPECT_FALSE(client.wait_for_daemon(Seconds(3))) << "a plain writer matched helixd's request reader";
  runtime::MotionRequest request;
  request.id = 99;
  request.kind = runtime::RequestKind::kMoveJoints;
  request.joint_count = 7;
  for (size_t i = 0; i < kTarget.size(); ++i) request.q_target[i] = kTarget[i];
  EXPECT_EQ(client.send(request), dds::SendStatus::kWritten);  // to nobody
  runtime::MotionReply reply;
  EXPECT_FALSE(client.next_reply(reply, Seconds(3)));

  const CommandResult r = run_command(arm.plain_ctl(kTargetArguments, 3));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  // DDS tells the plain client nothing of the refusal: the message names the likely cause.
  EXPECT_NE(r.output.find("no helixd answered"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(a secure daemon refuses unauthenticated clients: give --profile)"), std::string::npos)
      << r.output;
  EXPECT_TRUE(near(arm.joints(), kStart)) << text(arm.joints());
  EXPECT_TRUE(daemon.running());
}

TEST(SecureHelixd, AnIdentityFromAnotherCaIsRefused) {
  SecureArm arm(172);
  ChildProcess& daemon = arm.start_daemon();
  ASSERT_TRUE(wait_for_daemon(arm, daemon)) << daemon.log();
  // A complete keystore of its own for the same prefix: every file checks out locally.
  TempDir other("helix-secure-other");
  KeystoreOptions options;
  options.topic_prefix = arm.prefix();
  options.base_profile = kLoopbackProfile;
  init_keystore(other.file("ks"), {{"op", Role::kOperator}}, options);

  const CommandResult r = run_command(arm.ctl_with(other.file("ks/op/profile.xml"), kTargetArguments, 5));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no helixd answered"), std::string::npos) << r.output;
  // The side that verifies the other's certificate in the handshake reports it (which side
  // that is depends on the two participants' GUIDs).
  EXPECT_NE((r.output + daemon.log()).find("DDS Security refused participant"), std::string::npos)
      << r.output << daemon.log();
  EXPECT_TRUE(near(arm.joints(), kStart)) << text(arm.joints());
  EXPECT_TRUE(daemon.running());
}

// The observer's identity with permissions granting it motion_request, signed by its own
// identity key (and a governance signed the same way), its permissions CA pointed at the
// identity CA so that its own Fast DDS accepts them.
SecurityFiles self_signed_observer(const SecureArm& arm) {
  const Certificate cert = read_certificate(arm.file("obs/cert.pem"));
  const PrivateKey key = read_private_key(arm.file("obs/key.pem"));
  const std::string own_grant =
      permissions_xml("obs", subject_text(cert), Role::kOperator, arm.prefix(), validity_for_days(1));
  SecurityFiles forged = files_of(arm, "obs");
  forged.permissions_ca = arm.file("public/identity_ca.cert.pem");
  forged.permissions = arm.scratch().write("forged_permissions.p7s", smime_sign(own_grant, cert, key));
  forged.governance =
      arm.scratch().write("forged_governance.p7s", smime_sign(read_text_file(arm.file("public/governance.xml")), cert, key));
  return forged;
}

// CVE-2025-24807: Fast DDS 2.9.1 accepts permissions signed by any certificate that chains to
// the permissions CA. The observer signs permissions granting itself motion_request with its
// own identity key (and a governance to match), and points its permissions CA at the identity
// CA so that its own Fast DDS accepts them. helixd's permissions CA is another one: refused.
// Control: the same raw client on the operator's genuine files moves the arm, so the refusal
// is the signature's doing, not the raw client's.
TEST(SecureHelixd, AClientThatSignsItsOwnPermissionsIsRefused) {
  SecureArm arm(173);
  ChildProcess& daemon = arm.start_daemon();
  ASSERT_TRUE(wait_for_daemon(arm, daemon)) << daemon.log();

  const SecurityFiles forged = self_signed_observer(arm);
  {
    RawClient rogue(arm.domain(), arm.prefix(), properties_of(forged));
    ASSERT_TRUE(rogue.created()) << "Fast DDS refused the forged files locally: the test proves nothing";
    ASSERT_TRUE(rogue.has_writer()) << "the forged grant did not give a motion_request writer locally";
    EXPECT_FALSE(rogue.wait_matched(Seconds(8))) << "helixd matched a writer with self-signed permissions";
    EXPECT_TRUE(rogue.move_joints(kTarget));
    std::this_thread::sleep_for(std::chrono::seconds(3));  // helixd waits up to 2 s for a reply reader
  }
  EXPECT_TRUE(near(arm.joints(), kStart)) << text(arm.joints());

  {
    RawClient genuine(arm.domain(), arm.prefix(), properties_of(files_of(arm, "op")));
    ASSERT_TRUE(genuine.created());
    ASSERT_TRUE(genuine.wait_matched(Seconds(20))) << daemon.log();
    EXPECT_TRUE(genuine.move_joints(kTarget));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!near(arm.joints(), kTarget) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  EXPECT_TRUE(near(arm.joints(), kTarget)) << text(arm.joints());
  EXPECT_TRUE(daemon.running());
}

// Why the keystore has two CAs, pinned down on this Fast DDS (2.9.1, CVE-2025-24807): a daemon
// whose permissions CA is the identity CA (its documents signed by the identity CA) matches the
// self-signed observer's motion_request writer. With the keystore's separate permissions CA the
// same daemon side does not. If Fast DDS is upgraded to a fixed release, the first expectation
// fails: then the fix is in, and this test should say so instead.
TEST(SecureHelixd, OneCaForBothWouldLetASelfSignedClientIn) {
  SecureArm arm(178);
  const SecurityFiles forged = self_signed_observer(arm);
  const Certificate identity_ca = read_certificate(arm.file("public/identity_ca.cert.pem"));
  const PrivateKey identity_ca_key = read_private_key(arm.file("private/identity_ca.key.pem"));
  SecurityFiles shared = files_of(arm, "helixd");
  shared.permissions_ca = arm.file("public/identity_ca.cert.pem");
  shared.governance = arm.scratch().write(
      "shared_governance.p7s",
      smime_sign(read_text_file(arm.file("public/governance.xml")), identity_ca, identity_ca_key));
  shared.permissions = arm.scratch().write(
      "shared_permissions.p7s", smime_sign(read_text_file(arm.file("helixd/permissions.xml")), identity_ca, identity_ca_key));
  {
    RawClient daemon_side(arm.domain(), arm.prefix(), properties_of(shared), RawClient::Endpoint::kRequestReader);
    RawClient rogue(arm.domain(), arm.prefix(), properties_of(forged));
    ASSERT_TRUE(daemon_side.has_reader() && rogue.has_writer());
    EXPECT_TRUE(daemon_side.wait_matched(Seconds(20))) << "one CA for both: the self-signed writer was refused";
  }
  RawClient daemon_side(arm.domain(), arm.prefix(), properties_of(files_of(arm, "helixd")),
                        RawClient::Endpoint::kRequestReader);
  RawClient rogue(arm.domain(), arm.prefix(), properties_of(forged));
  ASSERT_TRUE(daemon_side.has_reader() && rogue.has_writer());
  EXPECT_FALSE(daemon_side.wait_matched(Seconds(8))) << "separate CAs: the self-signed writer was matched";
}

void replace_in_file(const std::string& file, const std::string& from, const std::string& to) {
  std::string content = read_text_file(file);
  const size_t at = content.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file;
  content.replace(at, from.size(), to);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << content;
}

TEST(SecureHelixd, ATamperedGovernanceOrPermissionsFileStopsThatParticipant) {
  SecureArm arm(174);
  const std::string governance = arm.file("public/governance.p7s");
  const std::string original = read_text_file(governance);
  // Encryption of the requests turned off in the signed governance.
  replace_in_file(governance, "<data_protection_kind>ENCRYPT", "<data_protection_kind>NONE");
  {
    ChildProcess& daemon = arm.start_daemon();
    ASSERT_TRUE(daemon.wait_for_exit(std::chrono::seconds(20))) << "helixd ran on a tampered governance";
    EXPECT_EQ(daemon.exit_code(), 2);
    const std::string log = daemon.log();
    EXPECT_NE(log.find("Access-Permissions.governance': "), std::string::npos) << log;
    EXPECT_NE(log.find("the signature does not verify"), std::string::npos) << log;
    EXPECT_EQ(log.find("helixd: running"), std::string::npos) << log;
    // Without helix's check Fast DDS refuses it too: no participant, secure or plain.
    RawClient raw(arm.domain(), arm.prefix(), properties_of(files_of(arm, "helixd")));
    EXPECT_FALSE(raw.created());
  }
  std::ofstream(governance, std::ios::binary | std::ios::trunc) << original;

  ChildProcess& daemon = arm.start_daemon();
  ASSERT_TRUE(wait_for_daemon(arm, daemon)) << daemon.log();
  // The observer's permissions, a publish grant for motion_request slipped in.
  replace_in_file(arm.file("obs/permissions.p7s"), "<subscribe>",
                  "<publish><topics><topic>" + arm.prefix() + "/motion_request</topic></topics></publish><subscribe>");
  CommandResult r = run_command(arm.ctl("obs", kTargetArguments));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("Access-Permissions.permissions': "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the signature does not verify"), std::string::npos) << r.output;
  {
    RawClient raw(arm.domain(), arm.prefix(), properties_of(files_of(arm, "obs")));
    EXPECT_FALSE(raw.created()) << "Fast DDS accepted tampered permissions";
  }
  EXPECT_TRUE(near(arm.joints(), kStart)) << text(arm.joints());
  EXPECT_TRUE(daemon.running());
}

TEST(SecureHelixd, AnExpiredCertificateIsRefused) {
  SecureArm arm(175);
  const TimePoint now = current_time();
  const Validity expired{now - std::chrono::hours(72), now - std::chrono::hours(24)};
  // helixd's own identity re-issued as expired by the keystore's identity CA.
  const Certificate ca = read_certificate(arm.file("public/identity_ca.cert.pem"));
  const PrivateKey ca_key = read_private_key(arm.file("private/identity_ca.key.pem"));
  const PrivateKey daemon_key = read_private_key(arm.file("helixd/key.pem"));
  const std::string fresh = read_text_file(arm.file("helixd/cert.pem"));
  std::ofstream(arm.file("helixd/cert.pem"), std::ios::trunc)
      << to_pem(issue_certificate(ca, ca_key, daemon_key, {"daemon", "helixd"}, expired));
  {
    ChildProcess& daemon = arm.start_daemon();
    ASSERT_TRUE(daemon.wait_for_exit(std::chrono::seconds(20))) << "helixd ran on an expired certificate";
    EXPECT_EQ(daemon.exit_code(), 2);
    EXPECT_NE(daemon.log().find("PKI-DH.identity_certificate': does not verify against the identity CA: certificate has expired"),
              std::string::npos)
        << daemon.log();
    RawClient raw(arm.domain(), arm.prefix(), properties_of(files_of(arm, "helixd")));
    EXPECT_FALSE(raw.created()) << "Fast DDS accepted an expired identity";
  }
  std::ofstream(arm.file("helixd/cert.pem"), std::ios::trunc) << fresh;

  ChildProcess& daemon = arm.start_daemon();
  ASSERT_TRUE(wait_for_daemon(arm, daemon)) << daemon.log();
  const std::string late = add_participant(arm.keystore(), {"late", Role::kOperator}, expired);
  const CommandResult r = run_command(arm.ctl_with(late, kTargetArguments, 5));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("certificate has expired"), std::string::npos) << r.output;
  RawClient raw(arm.domain(), arm.prefix(), properties_of(files_of(arm, "late")));
  EXPECT_FALSE(raw.created()) << "Fast DDS accepted an expired identity";
  EXPECT_TRUE(near(arm.joints(), kStart)) << text(arm.joints());
}

// helixd runs the permission check of `helix security check`: a key others may read, or a
// profile or folder others may change, and it does not start; with the modes put back it does.
TEST(SecureHelixd, AKeyOthersMayReadOrAFileOthersMayChangeStopsIt) {
  SecureArm arm(180);
  const std::vector<std::tuple<std::string, mode_t, std::string>> cases = {
      {arm.file("helixd/key.pem"), 0644,
       "private key is readable by group or others (mode 0644); chmod 600 it"},
      {arm.file("helixd/profile.xml"), 0666, "is writable by group or others (mode 0666); chmod go-w it"},
      {arm.file("public"), 0777, "folder is writable by group or others (mode 0777); chmod go-w it"}};
  for (const auto& [file, mode, problem] : cases) {
    struct stat st {};
    ASSERT_EQ(::stat(file.c_str(), &st), 0) << file;
    ASSERT_EQ(::chmod(file.c_str(), mode), 0) << file;
    ChildProcess& daemon = arm.start_daemon();
    ASSERT_TRUE(daemon.wait_for_exit(std::chrono::seconds(20)))
        << "helixd ran with " << file << " open to others";
    EXPECT_EQ(daemon.exit_code(), 2);
    EXPECT_NE(daemon.log().find(file + ": " + problem), std::string::npos) << daemon.log();
    ASSERT_EQ(::chmod(file.c_str(), st.st_mode & 07777), 0) << file;
  }
  ChildProcess& daemon = arm.start_daemon();
  ASSERT_TRUE(wait_for_daemon(arm, daemon)) << daemon.log();
  EXPECT_TRUE(daemon.running());
}

// Every UDP datagram on the loopback interface to or from a port range, read with a packet
// socket on lo (what tcpdump -i lo sees; needs CAP_NET_RAW, which CI has as root).
class LoopbackCapture {
 public:
  // Whether this process may open a packet socket at all (root or CAP_NET_RAW); without it
  // the capture test is skipped with that reason rather than failed.
  static bool permitted() {
    const int fd = ::socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_IP));
    if (fd < 0) return errno != EPERM && errno != EACCES;
    ::close(fd);
    return true;
  }
  LoopbackCapture(uint16_t first_port, uint16_t last_port) : first_(first_port), last_(last_port) {
    fd_ = ::socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_IP));
    if (fd_ < 0) {
      error_ = std::string("packet socket: ") + std::strerror(errno);
      return;
    }
    const int buffer = 8 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
    sockaddr_ll address{};
    address.sll_family = AF_PACKET;
    address.sll_protocol = htons(ETH_P_IP);
    address.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      error_ = std::string("bind to lo: ") + std::strerror(errno);
      return;
    }
    thread_ = std::thread([this] { run(); });
  }
  ~LoopbackCapture() {
    stop();
    if (fd_ >= 0) ::close(fd_);
  }
  const std::string& error() const { return error_; }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }
  // UDP payloads seen, one a datagram.
  std::vector<std::string> payloads() {
    std::lock_guard<std::mutex> lock(mutex_);
    return payloads_;
  }

 private:
  void run() {
    std::vector<char> packet(65536);
    while (running_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      const ssize_t n = ::recv(fd_, packet.data(), packet.size(), 0);
      if (n < static_cast<ssize_t>(sizeof(iphdr))) continue;
      const auto* ip = reinterpret_cast<const iphdr*>(packet.data());
      const size_t ip_length = ip->ihl * 4u;
      if (ip->protocol != IPPROTO_UDP || static_cast<size_t>(n) < ip_length + sizeof(udphdr)) continue;
      const auto* udp = reinterpret_cast<const udphdr*>(packet.data() + ip_length);
      const uint16_t source = ntohs(udp->source);
      const uint16_t destination = ntohs(udp->dest);
      const bool ours = (source >= first_ && source <= last_) || (destination >= first_ && destination <= last_);
      if (!ours) continue;
      const size_t offset = ip_length + sizeof(udphdr);
      std::lock_guard<std::mutex> lock(mutex_);
      payloads_.emplace_back(packet.data() + offset, static_cast<size_t>(n) - offset);
    }
  }

  uint16_t first_;
  uint16_t last_;
  int fd_ = -1;
  std::string error_;
  std::atomic<bool> running_{true};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::string> payloads_;
};

// The goal position of a move_pose, as it appears in the CDR of the motion_request (little-
// endian doubles): values no other traffic carries. (A move_joints target would not do: the
// signed, not encrypted, joint_command stream ends on exactly those values.)
const std::vector<double> kMarkedPosition = {0.40123457, 0.01234568, 0.40234567};

std::string marked_arguments() {
  std::ostringstream out;
  out.precision(17);
  out << "--no-wait move-pose --method dls --rpy 180 0 0 --deg --xyz";
  for (double v : kMarkedPosition) out << " " << v;
  return out.str();
}

// How many datagrams carry any of the marked doubles in the clear.
int plaintext_datagrams(const std::vector<std::string>& payloads) {
  int count = 0;
  for (const std::string& payload : payloads) {
    for (double v : kMarkedPosition) {
      char bytes[sizeof(double)];
      std::memcpy(bytes, &v, sizeof v);
      if (payload.find(std::string(bytes, sizeof bytes)) != std::string::npos) {
        ++count;
        break;
      }
    }
  }
  return count;
}

// Sends the marked request to a daemon on `daemon_profile` ("" = plain) and returns the
// datagrams of the domain seen meanwhile.
std::vector<std::string> capture_marked_request(SecureArm& arm, const std::string& daemon_profile,
                                                const std::string& client_profile) {
  const uint16_t first_port = static_cast<uint16_t>(7400 + 250 * arm.domain());
  LoopbackCapture capture(first_port, static_cast<uint16_t>(first_port + 249));
  EXPECT_EQ(capture.error(), "") << "reading the loopback needs root (CAP_NET_RAW)";
  if (!capture.error().empty()) return {};
  ChildProcess& daemon = arm.start_daemon(daemon_profile);
  const std::string command = client_profile.empty() ? arm.plain_ctl(marked_arguments(), 20)
                                                     : arm.ctl_with(client_profile, marked_arguments());
  const CommandResult r = run_command(command);
  EXPECT_EQ(r.exit_code, 0) << r.output << daemon.log();
  EXPECT_NE(r.output.find("accepted"), std::string::npos) << r.output;  // helixd read it
  daemon.stop();
  capture.stop();
  return capture.payloads();
}

TEST(SecureHelixd, TheOperatorsRequestIsNotInPlaintextOnTheLoopback) {
  if (!LoopbackCapture::permitted()) {
    GTEST_SKIP() << "reading the loopback's datagrams needs root or CAP_NET_RAW (run as root to include this check)";
  }
  SecureArm arm(176);
  const std::vector<std::string> secure = capture_marked_request(arm, arm.profile("helixd"), arm.profile("op"));
  // The same request on plain DDS, another domain: the capture does see the marked doubles.
  SecureArm plain(177);
  const std::vector<std::string> clear = capture_marked_request(plain, "", "");
  std::printf("loopback datagrams: secure run %zu (%d with the request's joint values), plain run %zu (%d)\n",
              secure.size(), plaintext_datagrams(secure), clear.size(), plaintext_datagrams(clear));
  EXPECT_GT(secure.size(), 100u);
  EXPECT_EQ(plaintext_datagrams(secure), 0);
  EXPECT_GT(plaintext_datagrams(clear), 0) << "the capture cannot see requests: the secure result means nothing";
}

}  // namespace
}  // namespace helix::security
