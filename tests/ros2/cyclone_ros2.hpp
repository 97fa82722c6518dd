// What every Cyclone DDS tool of ros2_cyclone_test sets up as rmw_cyclonedds would, without
// ROS: a participant on the domain with CYCLONEDDS_URI pointing at the given config, a topic
// whose type carries ROS 2's name (<pkg>::msg::dds_::<Type>_; idlc names types after the IDL's
// modules), and ROS 2's default QoS with plain CDR.
#pragma once

#include <dds/dds.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace helix::testing {

struct CycloneRos2Topic {
  dds_entity_t participant = 0;
  dds_entity_t topic = 0;
};

// False, with "<who>: <call>: <error>" on stderr, when Cyclone refuses.
inline bool open_ros2_topic(const char* who, int domain, const std::string& config, dds_topic_descriptor_t descriptor,
                            const char* ros2_type_name, const std::string& topic_name, CycloneRos2Topic& out) {
  setenv("CYCLONEDDS_URI", ("file://" + config).c_str(), 1);
  out.participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (out.participant < 0) {
    std::fprintf(stderr, "%s: dds_create_participant: %s\n", who, dds_strretcode(out.participant));
    return false;
  }
  descriptor.m_typename = ros2_type_name;
  out.topic = dds_create_topic(out.participant, &descriptor, topic_name.c_str(), nullptr, nullptr);
  if (out.topic < 0) {
    std::fprintf(stderr, "%s: dds_create_topic: %s\n", who, dds_strretcode(out.topic));
    return false;
  }
  return true;
}

// rmw_qos_profile_default (reliable, volatile, keep last 10), XCDR1 as rmw_cyclonedds asks for.
// The caller deletes it (dds_delete_qos).
inline dds_qos_t* ros2_default_qos() {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

}  // namespace helix::testing
