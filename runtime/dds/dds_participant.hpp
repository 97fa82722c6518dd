// One DDS domain participant created FROM the XML profile (a participant QoS built in code
// would ignore the profile's transports and multicast), with one publisher, one subscriber and
// the topics under the settings' prefix. Set-up code: throws InputError, never used in the loop.
// A profile with DDS Security properties (dds.sec.*, e.g. from `helix security init`) fails
// closed: its files are checked first (security/profile_check.hpp) and any problem, or Fast
// DDS refusing them, throws; it never falls back to plain DDS.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "dds/dds_settings.hpp"
#include "helix/security/profile_check.hpp"

namespace helix::dds {

namespace fdds = eprosima::fastdds::dds;

class DdsParticipant {
 public:
  // participant_name shows in discovery (e.g. "helixd", "helixctl").
  DdsParticipant(const DdsSettings& settings, const std::string& participant_name,
                 fdds::DomainParticipantListener* listener = nullptr);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  const DdsSettings& settings() const { return settings_; }
  // Who this participant is under DDS Security; empty for a plain profile.
  const std::optional<security::ParticipantIdentity>& identity() const { return identity_; }
  fdds::DomainParticipant& participant() { return *participant_; }
  fdds::Publisher& publisher() { return *publisher_; }
  fdds::Subscriber& subscriber() { return *subscriber_; }

  // The topic "<prefix>/<leaf>" of the generated type PubSubType, created on first use.
  template <typename PubSubType>
  fdds::Topic& topic(const std::string& leaf) {
    fdds::TypeSupport type(new PubSubType());
    return topic_named(topic_name(settings_, leaf), type);
  }

  // The topic of exactly this name, outside the prefix: ROS 2's "rt/joint_states".
  template <typename PubSubType>
  fdds::Topic& topic_outside_prefix(const std::string& name) {
    fdds::TypeSupport type(new PubSubType());
    return topic_named(name, type);
  }

 private:
  fdds::Topic& topic_named(const std::string& name, fdds::TypeSupport type);

  DdsSettings settings_;
  std::optional<security::ParticipantIdentity> identity_;
  // Secure participants without a caller's listener: reports the participants DDS Security
  // refused (one line on stderr each), so "no daemon answered" has a visible cause.
  std::unique_ptr<fdds::DomainParticipantListener> refusal_reporter_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
};

}  // namespace helix::dds
