// `helix security init|add|check`: the DDS Security keystore of helixd and its clients
// (security/: two CAs, identities, signed governance and permissions, secure profiles).
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config/data_files.hpp"
#include "helix/input_error.hpp"
#include "helix/security/keystore.hpp"
#include "helix/security/profile_check.hpp"
#include "helix/security/secure_profile.hpp"

namespace helix::cli {
namespace {

using namespace helix::security;
namespace fs = std::filesystem;

struct SecurityOptions {
  std::string dir;
  std::vector<std::string> operators;
  std::vector<std::string> observers;
  std::vector<std::string> drivers;
  KeystoreOptions keystore;
  // As text, checked by parse_validity_days: CLI11 reads "010" as octal, and its range checks
  // print their double bounds in full (309 digits).
  std::string days = std::to_string(KeystoreOptions{}.days);
  std::string profile;
  std::string profile_name = kSecureProfileName;
};

std::vector<ParticipantSpec> clients_of(const SecurityOptions& o) {
  std::vector<ParticipantSpec> clients;
  for (const std::string& name : o.operators) clients.push_back({name, Role::kOperator});
  for (const std::string& name : o.observers) clients.push_back({name, Role::kObserver});
  for (const std::string& name : o.drivers) clients.push_back({name, Role::kDriver});
  return clients;
}

ParticipantIdentity checked_participant(const std::string& profile) {
  return check_security_properties(read_profile_properties(profile, kSecureProfileName), profile);
}

void print_participant(const ParticipantIdentity& id, const std::string& profile) {
  std::printf("  %-8s %-16s %s\n", id.role.c_str(), id.name.c_str(), profile.c_str());
}

void run_init(const SecurityOptions& o) {
  KeystoreOptions keystore = o.keystore;
  keystore.days = parse_validity_days(o.days);
  const std::vector<std::string> profiles = init_keystore(o.dir, clients_of(o), keystore);
  std::vector<ParticipantIdentity> ids;
  for (const std::string& profile : profiles) ids.push_back(checked_participant(profile));
  const std::string root = fs::path(profiles.front()).parent_path().parent_path().string();  // DIR/helixd/..
  std::printf(
      "keystore %s: identity CA and permissions CA (separate), topics %s/..., certificates valid until %s\n",
      root.c_str(), keystore.topic_prefix.c_str(),
      utc_text(ids.front().certificate_expires, "%Y-%m-%d").c_str());
  for (size_t i = 0; i < profiles.size(); ++i) print_participant(ids[i], profiles[i]);
  std::printf("helixd.yaml:  dds: {profile_file: %s/helixd/profile.xml, profile_name: %s}\n", root.c_str(),
              kSecureProfileName);
  if (!o.operators.empty()) {
    std::printf("helixctl:     helixctl --profile %s/%s/profile.xml --profile-name %s status\n", root.c_str(),
                o.operators.front().c_str(), kSecureProfileName);
  }
  std::printf("CA keys in %s/private (0600): keep them off the robot; `helix security add` needs them\n",
              root.c_str());
}

void run_add(const SecurityOptions& o) {
  const std::vector<ParticipantSpec> clients = clients_of(o);
  if (clients.size() != 1) throw InputError("", 0, "--operator/--observer/--driver", "give exactly one participant to add");
  const std::string profile = add_participant(o.dir, clients.front(), parse_validity_days(o.days));
  print_participant(checked_participant(profile), profile);
}

void run_check(const SecurityOptions& o) {
  const Properties properties = read_profile_properties(o.profile, o.profile_name);
  if (!uses_security(properties)) {
    throw InputError(o.profile, 0, o.profile_name, "not a secure profile: it has no dds.sec.* properties");
  }
  const ParticipantIdentity id = check_security_properties(properties, o.profile);
  std::printf("ok: %s identity %s (%s), certificate valid until %s; governance and permissions signed by the "
              "permissions CA\n",
              id.role.c_str(), id.name.c_str(), id.subject.c_str(), utc_text(id.certificate_expires, "%Y-%m-%d").c_str());
}

}  // namespace

void register_security_command(CLI::App& app) {
  auto options = std::make_shared<SecurityOptions>();
  SecurityOptions& o = *options;
  o.keystore.base_profile = config::data_file("config/dds/loopback.xml", HELIX_DEFAULT_DDS_PROFILE);
  auto* security = app.add_subcommand("security", "DDS Security keystore for helixd and its clients");
  security->require_subcommand(1);

  auto* init = security->add_subcommand("init", "create the CAs, governance and identities in a new folder");
  init->add_option("--dir", o.dir, "keystore folder (must not exist, or be empty)")->required();
  init->add_option("--operator", o.operators, "client that may command helixd (one or more)")->required();
  init->add_option("--observer", o.observers, "client that may only watch");
  init->add_option("--driver", o.drivers, "external arm driver (backend: external)");
  init->add_option("--prefix", o.keystore.topic_prefix, "helixd's topic prefix")->capture_default_str();
  init->add_option("--days", o.days, "validity of identities and permissions (ending by 9999-12-31)")
      ->type_name("INT")
      ->capture_default_str();
  init->add_option("--base-profile", o.keystore.base_profile, "Fast DDS XML file with the transport settings")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  init->add_option("--base-profile-name", o.keystore.base_profile_name, "participant profile in that file")
      ->capture_default_str();
  init->callback([options] { run_init(*options); });

  auto* add = security->add_subcommand("add", "one more client, signed by the keystore's existing CAs");
  add->add_option("--dir", o.dir, "keystore folder")->required();
  add->add_option("--operator", o.operators, "client that may command helixd")->expected(1);
  add->add_option("--observer", o.observers, "client that may only watch")->expected(1);
  add->add_option("--driver", o.drivers, "external arm driver (backend: external)")->expected(1);
  add->add_option("--days", o.days, "validity of the identity and permissions (ending by 9999-12-31)")
      ->type_name("INT")
      ->capture_default_str();
  add->callback([options] { run_add(*options); });

  auto* check = security->add_subcommand("check", "check a secure profile's files as helixd would");
  check->add_option("--profile", o.profile, "participant profile file")->required()->check(CLI::ExistingFile);
  check->add_option("--profile-name", o.profile_name, "participant profile in that file")->capture_default_str();
  check->callback([options] { run_check(*options); });
}

}  // namespace helix::cli
