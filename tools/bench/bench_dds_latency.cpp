// bench_dds_latency: joint_state latency from helixd's loop to a client on loopback DDS.
// helixd stamps each sample with CLOCK_MONOTONIC when the loop hands it to the DDS bridge;
// this client takes each sample as it arrives and subtracts the stamp from its own
// CLOCK_MONOTONIC (same host, same clock). Prints p50, p99, p99.9, max and the samples lost.
// By default it starts its own helixd (simulated arm) on a private domain; --attach measures
// a helixd that is already running.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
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

extern char** environ;

namespace {

double percentile(std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const size_t index = std::min(sorted.size() - 1, static_cast<size_t>(p * (sorted.size() - 1) + 0.5));
  return sorted[index];
}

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
  bool attach = false;
  app.add_option("--domain", dds.domain_id, "DDS domain id")->capture_default_str();
  app.add_option("--prefix", dds.topic_prefix, "topic prefix")->capture_default_str();
  app.add_option("--seconds", seconds, "measurement time")->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--attach", attach, "measure a running helixd instead of starting one");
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
    yaml = std::regex_replace(yaml, std::regex("topic_prefix: *helix"),
                              "topic_prefix: " + dds.topic_prefix);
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
      std::sort(latency_us.begin(), latency_us.end());
      std::printf("joint_state latency helixd -> client (loopback UDP, %zu samples in %g s, %llu lost)\n",
                  latency_us.size(), seconds, static_cast<unsigned long long>(lost));
      std::printf("  p50 %.1f us  p99 %.1f us  p99.9 %.1f us  max %.1f us\n",
                  percentile(latency_us, 0.5), percentile(latency_us, 0.99),
                  percentile(latency_us, 0.999), latency_us.empty() ? 0.0 : latency_us.back());
    }
  }
  if (child > 0) {
    kill(child, SIGTERM);
    waitpid(child, nullptr, 0);
  }
  return status;
}
