#include "dds/dds_participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastrtps/config.h>
#include <cstdio>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include "helix/input_error.hpp"
#include "helix/security/participant_profiles.hpp"

namespace helix::dds {

namespace {

using eprosima::fastrtps::types::ReturnCode_t;

// The factory keeps loaded profiles for the whole process; load each file once.
void load_profile_file(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(file) != 0) return;
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK) {
    throw InputError(file, 0, "dds.profile", "Fast DDS could not load this XML profile file");
  }
  loaded.insert(file);
}

// The profile to create the participant from: the one named, except that the default name on a
// file holding exactly one participant profile means that one (a keystore's profile.xml holds
// one: --profile-name need not be typed every time).
std::string chosen_profile(const DdsSettings& settings) {
  if (settings.profile_name != kDefaultProfileName) return settings.profile_name;
  const std::vector<std::string> names = security::participant_profile_names(settings.profile_file);
  return names.size() == 1 ? names.front() : settings.profile_name;
}

security::Properties properties_of(const fdds::DomainParticipantQos& qos) {
  security::Properties properties;
  for (const auto& p : qos.properties().properties()) properties.emplace_back(p.name(), p.value());
  return properties;
}

#if HAVE_SECURITY
class RefusalReporter final : public fdds::DomainParticipantListener {
 public:
  explicit RefusalReporter(std::string participant_name) : name_(std::move(participant_name)) {}

  void onParticipantAuthentication(fdds::DomainParticipant*,
                                     eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);  // Fast DDS retries the handshake: once each
      if (!reported_.insert(info.guid).second) return;
    }
    std::ostringstream guid;
    guid << info.guid;
    std::fprintf(stderr, "%s: DDS Security refused participant %s (authentication failed)\n", name_.c_str(),
                 guid.str().c_str());
  }

 private:
  std::string name_;
  std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GUID_t> reported_;
};
#endif

}  // namespace

DdsParticipant::DdsParticipant(const DdsSettings& settings, const std::string& participant_name,
                               fdds::DomainParticipantListener* listener)
    : settings_(settings) {
  validate(settings_);
  load_profile_file(settings_.profile_file);
  settings_.profile_name = chosen_profile(settings_);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(settings_.profile_name, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw InputError(settings_.profile_file, 0, "dds.profile_name",
                     "no participant profile named '" + settings_.profile_name + "'");
  }
  qos.name(participant_name);  // only the name: transports and locators stay the profile's
  const security::Properties properties = properties_of(qos);
  if (security::uses_security(properties)) {
#if HAVE_SECURITY
    identity_ = security::check_security_properties(properties, settings_.profile_file);
    if (listener == nullptr) {
      refusal_reporter_ = std::make_unique<RefusalReporter>(participant_name);
      listener = refusal_reporter_.get();
    }
#else
    throw InputError(settings_.profile_file, 0, settings_.profile_name,
                     "asks for DDS Security, but this Fast DDS is built without it: refusing to run plain DDS");
#endif
  }
  // Only the caller's listener hears every status; the refusal reporter needs none (Fast DDS
  // reports authentication regardless of the mask).
  participant_ = factory->create_participant(
      static_cast<fdds::DomainId_t>(settings_.domain_id), qos, listener,
      listener != nullptr && !refusal_reporter_ ? fdds::StatusMask::all() : fdds::StatusMask::none());
  if (participant_ == nullptr && identity_) {
    throw InputError(settings_.profile_file, 0, "dds",
                     "Fast DDS refused the DDS Security settings of profile '" + settings_.profile_name +
                         "' (its log says why); not falling back to plain DDS");
  }
  if (participant_ == nullptr) {
    throw InputError(settings_.profile_file, 0, "dds",
                     "Fast DDS could not create a participant on domain " +
                         std::to_string(settings_.domain_id) + " from profile '" +
                         settings_.profile_name + "'");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw InputError("", 0, "dds", "Fast DDS could not create a publisher or subscriber");
  }
}

DdsParticipant::~DdsParticipant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic& DdsParticipant::topic_named(const std::string& name, fdds::TypeSupport type) {
  if (auto it = topics_.find(name); it != topics_.end()) return *it->second;
  type.register_type(participant_);  // registering a type twice is harmless
  fdds::Topic* created =
      participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) {
    throw InputError("", 0, "dds", "Fast DDS could not create topic '" + name + "'");
  }
  topics_.emplace(name, created);
  return *created;
}

}  // namespace helix::dds
