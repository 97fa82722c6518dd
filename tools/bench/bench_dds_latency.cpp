// bench_dds_latency: joint_state latency from helixd's loop to a client on loopback DDS, and
// the round trip of a motion request (write -> helixd's first reply).
// helixd stamps each sample with CLOCK_MONOTONIC when the loop hands it to the DDS bridge;
// this client takes each sample as it arrives and subtracts the stamp from its own
// CLOCK_MONOTONIC (same host, same clock). Prints p50, p99, p99.9, max and the samples lost.
// Then it sends --requests hold requests one after another, each once the previous one was
// answered, and prints the same percentiles of the time to the first reply.
// By default it starts its own helixd (simulated arm) on a private domain; --attach measures
// a helixd that is already running. --profile / --profile-name choose the client's participant
// profile and --daemon-profile the started helixd's (DDS Security: an operator's and helixd's
// profile.xml from `helix security init`). --ros2 on|unread|off starts helixd with its ROS 2
// topics on (this client then also subscribes rt/joint_states; unread: it does not, e.g. when a
// subscriber of its own process is started beside it) or off, to compare them.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <memory>
#include <stdexcept>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dds/conversions.hpp"
#include "dds/dds_client.hpp"
#include "dds/dds_participant.hpp"
#include "dds/qos.hpp"
#include "dds/ros2_joint_states.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

extern char** environ;

namespace {

void print_percentiles(std::vector<double>& values_us) {
  std::sort(values_us.begin(), values_us.end());
  auto at = [&](double p) {
    if (values_us.empty()) return 0.0;
    return values_us[std::min(values_us.size() - 1, static_cast<size_t>(p * (values_us.size() - 1) + 0.5))];
  };
  std::printf("  p50 %.1f us  p99 %.1f us  p99.9 %.1f us  max %.1f us\n", at(0.5), at(0.99), at(0.999),
              values_us.empty() ? 0.0 : values_us.back());
}

// Write -> first reply (accepted or rejected) of `count` hold requests, one at a time.
std::vector<double> request_round_trips(helix::dds::DdsClient& client, int count, int& unanswered) {
  std::vector<double> round_trip_us;
  round_trip_us.reserve(static_cast<size_t>(count));
  helix::runtime::MotionRequest request;
  request.kind = helix::runtime::RequestKind::kHold;
  for (int i = 0; i <= count; ++i) {  // request 0 warms up (helixd may still be matching)
    request.id = 0x7e000000u + static_cast<uint32_t>(i);
    const auto start = std::chrono::steady_clock::now();
    if (client.send(request) != helix::dds::SendStatus::kWritten) {
      ++unanswered;
      continue;
    }
    helix::runtime::MotionReply reply;
    bool answered = false;
    const auto deadline = start + std::chrono::seconds(5);
    while (!answered && std::chrono::steady_clock::now() < deadline) {
      answered = client.next_reply(reply, std::chrono::milliseconds(100)) && reply.request_id == request.id &&
                 (reply.kind == helix::runtime::ReplyKind::kAccepted || reply.kind == helix::runtime::ReplyKind::kRejected);
    }
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    if (!answered) {
      ++unanswered;
    } else if (i > 0) {
      round_trip_us.push_back(us);
    }
  }
  return round_trip_us;
}


// A ROS 2 subscriber of /joint_states on the default QoS: takes and counts every sample (on a
// Fast DDS thread), so helixd really serialises and sends them.
class Ros2JointStatesCounter final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit Ros2JointStatesCounter(helix::dds::DdsParticipant& participant) : participant_(participant) {
    reader_ = participant_.subscriber().create_datareader(
        &participant_.topic_outside_prefix<sensor_msgs::msg::JointStatePubSubType>(helix::dds::kRos2JointStatesTopic),
        helix::dds::ros2_default_reader_qos(), this);
    if (reader_ == nullptr) throw std::runtime_error("could not create the rt/joint_states reader");
  }
  ~Ros2JointStatesCounter() override {
    reader_->set_listener(nullptr);
    participant_.subscriber().delete_datareader(reader_);
  }
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&message_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) received_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  uint64_t received() const { return received_.load(std::memory_order_relaxed); }

 private:
  helix::dds::DdsParticipant& participant_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  sensor_msgs::msg::JointState message_;
  std::atomic<uint64_t> received_{0};
};

pid_t spawn_helixd(const std::string& config_file) {
  const std::string helixd = std::string(HELIX_BIN_DIR) + "/helixd";
  std::vector<char*> args = {const_cast<char*>(helixd.c_str()), const_cast<char*>("--config"),
                             const_cast<char*>(config_file.c_str()), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return -1;
  return pid;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_dds_latency: helixd -> client joint_state latency on loopback DDS"};
  helix::dds::DdsSettings dds;
  dds.domain_id = 200;
  dds.topic_prefix = "bench";
  double seconds = 10.0;
  int requests = 200;
  bool attach = false;
  std::string daemon_profile;
  app.add_option("--profile", dds.profile_file, "this client's Fast DDS XML profile file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--profile-name", dds.profile_name, "participant profile in that file")->capture_default_str();
  app.add_option("--daemon-profile", daemon_profile,
                 "profile file of the helixd started here (profile name: --profile-name)")
      ->check(CLI::ExistingFile);
  app.add_option("--requests", requests, "hold requests for the round trip (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--domain", dds.domain_id, "DDS domain id")->capture_default_str();
  app.add_option("--prefix", dds.topic_prefix, "topic prefix")->capture_default_str();
  app.add_option("--seconds", seconds, "measurement time")->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--attach", attach, "measure a running helixd instead of starting one");
  std::string ros2 = "on";
  app.add_option("--ros2", ros2,
                 "the started helixd's ros2.enabled; on: this client also subscribes rt/joint_states (as a ROS 2 "
                 "node on its default QoS would); unread: on, but this client does not subscribe it")
      ->check(CLI::IsMember({"on", "unread", "off"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  pid_t child = -1;
  if (!attach) {
    std::ifstream in(std::string(HELIX_SOURCE_DIR) + "/config/helixd.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    yaml = std::regex_replace(yaml, std::regex("robot_model: *panda.yaml"),
                              std::string("robot_model: ") + HELIX_SOURCE_DIR + "/config/panda.yaml");
    yaml = std::regex_replace(yaml, std::regex("domain_id: *0"),
                              "domain_id: " + std::to_string(dds.domain_id));
    std::string dds_yaml = "topic_prefix: " + dds.topic_prefix;
    if (!daemon_profile.empty()) {
      dds_yaml += "\n  profile_file: " + daemon_profile + "\n  profile_name: " + dds.profile_name;
    }
    yaml = std::regex_replace(yaml, std::regex("topic_prefix: *helix"), dds_yaml);
    if (ros2 == "off") yaml = std::regex_replace(yaml, std::regex("enabled: *true"), "enabled: false");
    const std::string config_file = "/tmp/bench_dds_latency_helixd.yaml";
    std::ofstream(config_file) << yaml;
    child = spawn_helixd(config_file);
    if (child < 0) {
      std::fprintf(stderr, "bench_dds_latency: could not start helixd\n");
      return 1;
    }
  }
  int status = 0;
  {
    helix::dds::DdsParticipant participant(dds, "bench_dds_latency");
    helix::dds::DdsClient client(participant, 256);
    std::unique_ptr<Ros2JointStatesCounter> ros2_counter;
    if (ros2 == "on") ros2_counter = std::make_unique<Ros2JointStatesCounter>(participant);
    if (!client.wait_for_streams(std::chrono::seconds(20))) {
      std::fprintf(stderr, "bench_dds_latency: no helixd on domain %d prefix %s\n", dds.domain_id,
                   dds.topic_prefix.c_str());
      status = 1;
    } else {
      helix::runtime::JointStateSample state;
      uint64_t stamp = 0;
      // Warm-up: let discovery settle and the first bursts pass.
      const auto warm_end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
      while (std::chrono::steady_clock::now() < warm_end) client.next_state(state, stamp, std::chrono::milliseconds(100));
      std::vector<double> latency_us;
      latency_us.reserve(static_cast<size_t>(seconds * 1100));
      uint64_t last = 0;
      uint64_t lost = 0;
      bool first = true;
      const auto end = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(seconds));
      while (std::chrono::steady_clock::now() < end) {
        if (!client.next_state(state, stamp, std::chrono::milliseconds(100))) continue;
        const uint64_t now = helix::dds::monotonic_now_ns();
        latency_us.push_back(static_cast<double>(now - stamp) * 1e-3);
        if (!first && state.sequence > last + 1) lost += state.sequence - last - 1;
        first = false;
        last = state.sequence;
      }
      std::printf("profile %s (%s)%s\n", dds.profile_name.c_str(), dds.profile_file.c_str(),
                  participant.identity() ? " with DDS Security" : "");
      std::printf("joint_state latency helixd -> client (loopback UDP, %zu samples in %g s, %llu lost)\n",
                  latency_us.size(), seconds, static_cast<unsigned long long>(lost));
      print_percentiles(latency_us);
      if (ros2_counter) {
        const uint64_t received = ros2_counter->received();
        std::printf("rt/joint_states (ROS 2 default QoS) received %llu samples since start-up\n",
                    static_cast<unsigned long long>(received));
      } else if (ros2 == "unread") {
        std::printf("rt/joint_states: written by helixd, not subscribed by this client\n");
      } else {
        std::printf("rt/joint_states: not subscribed (--ros2 off: helixd runs with ros2.enabled: false)\n");
      }
      if (requests > 0) {
        int unanswered = 0;
        if (!client.wait_for_daemon(std::chrono::seconds(20))) {
          std::fprintf(stderr, "bench_dds_latency: helixd's request reader never matched\n");
          status = 1;
        } else {
          std::vector<double> round_trip_us = request_round_trips(client, requests, unanswered);
          std::printf("request round trip client -> helixd -> client (hold, write to first reply, %zu of %d, %d "
                      "unanswered)\n",
                      round_trip_us.size(), requests, unanswered);
          print_percentiles(round_trip_us);
          if (unanswered > 0) status = 1;
        }
      }
    }
  }
  if (child > 0) {
    kill(child, SIGTERM);
    waitpid(child, nullptr, 0);
  }
  return status;
}
