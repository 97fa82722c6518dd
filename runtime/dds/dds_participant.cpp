#include "dds/dds_participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <mutex>
#include <set>

#include "helix/input_error.hpp"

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

}  // namespace

DdsParticipant::DdsParticipant(const DdsSettings& settings, const std::string& participant_name,
                               fdds::DomainParticipantListener* listener)
    : settings_(settings) {
  validate(settings_);
  load_profile_file(settings_.profile_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(settings_.profile_name, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw InputError(settings_.profile_file, 0, "dds.profile_name",
                     "no participant profile named '" + settings_.profile_name + "'");
  }
  qos.name(participant_name);  // only the name: transports and locators stay the profile's
  participant_ = factory->create_participant(
      static_cast<fdds::DomainId_t>(settings_.domain_id), qos, listener,
      listener != nullptr ? fdds::StatusMask::all() : fdds::StatusMask::none());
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

fdds::Topic& DdsParticipant::topic(const std::string& leaf, fdds::TypeSupport type) {
  const std::string name = topic_name(settings_, leaf);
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
