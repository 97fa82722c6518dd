// What every Cyclone DDS tool of ros2_cyclone_test sets up as rmw_cyclonedds would, without
// ROS: a participant on the domain with CYCLONEDDS_URI pointing at the given config, a topic
// whose type carries ROS 2's name (<pkg>::msg::dds_::<Type>_; idlc names types after the IDL's
// modules), and ROS 2's default QoS with plain CDR.
#pragma once

#include <dds/dds.h>

#include <csignal>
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

// The subscriber probes' command line: --domain D --seconds S --config X, and --controller C
// when with_controller. False, after printing the usage, when one is missing or extra.
struct ProbeArguments {
  int domain = -1;
  double seconds = 0.0;
  std::string config;
  std::string controller;
};

inline bool parse_probe_arguments(int argc, char** argv, bool with_controller, ProbeArguments& out) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--domain") {
      out.domain = std::atoi(argv[i + 1]);
    } else if (key == "--seconds") {
      out.seconds = std::atof(argv[i + 1]);
    } else if (key == "--config") {
      out.config = argv[i + 1];
    } else if (with_controller && key == "--controller") {
      out.controller = argv[i + 1];
    }
  }
  const int expected_argc = with_controller ? 9 : 7;
  if (out.domain < 0 || out.seconds <= 0.0 || out.config.empty() ||
      (with_controller && out.controller.empty()) || argc != expected_argc) {
    std::fprintf(stderr, "usage: %s --domain D --seconds S --config CYCLONE.xml%s\n", argv[0],
                 with_controller ? " --controller C" : "");
    return false;
  }
  return true;
}

// Set by SIGTERM and SIGINT once install_stop_signals ran: the probes end their read early.
inline volatile std::sig_atomic_t g_probe_stop = 0;

inline void install_stop_signals() {
  std::signal(SIGTERM, [](int) { g_probe_stop = 1; });
  std::signal(SIGINT, [](int) { g_probe_stop = 1; });
}

// A reader of the opened topic with ROS 2's default QoS. Prints "matched" once a writer
// matches, then hands each valid sample (taken into *message) to on_sample until `seconds`
// have passed or a stop signal came. Returns the samples received, -1 if Cyclone refused the
// reader.
template <typename Message, typename OnSample>
long read_ros2_samples(const CycloneRos2Topic& opened, Message* message, double seconds, OnSample on_sample) {
  dds_qos_t* qos = ros2_default_qos();
  const dds_entity_t reader = dds_create_reader(opened.participant, opened.topic, qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0) {
    std::fprintf(stderr, "probe: dds_create_reader: %s\n", dds_strretcode(reader));
    return -1;
  }
  void* samples[1] = {message};
  dds_sample_info_t info[1];
  bool matched = false;
  long received = 0;
  const dds_time_t deadline = dds_time() + static_cast<dds_duration_t>(seconds * 1e9);
  while (g_probe_stop == 0 && dds_time() < deadline) {
    if (!matched) {
      dds_subscription_matched_status_t status{};
      if (dds_get_subscription_matched_status(reader, &status) == DDS_RETCODE_OK &&
          status.current_count > 0) {
        matched = true;
        std::printf("matched\n");
      }
    }
    const dds_return_t n = dds_take(reader, samples, info, 1, 1);
    if (n <= 0) {
      dds_sleepfor(DDS_MSECS(2));
      continue;
    }
    if (!info[0].valid_data) continue;
    ++received;
    on_sample(*message);
  }
  return received;
}

}  // namespace helix::testing
