// helix-sim-driver: a simulated external arm driver for helixd's DDS backend (backend:
// external). It publishes the measured joint state on <prefix>/driver/joint_state at a fixed
// rate and follows the newest command from <prefix>/driver/joint_command with a first-order
// lag, like the in-daemon simulated arm. Runs until SIGINT/SIGTERM or --duration.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <ctime>
#include <iostream>
#include <vector>

#include "common/cli_exit.hpp"
#include "common/cli_number.hpp"
#include "dds/conversions.hpp"
#include "dds/dds_arm_backend.hpp"
#include "dds/dds_participant.hpp"
#include "dds/qos.hpp"
#include "helix/input_error.hpp"
#include "helix/msg/JointCommandPubSubTypes.h"
#include "helix/msg/JointStatePubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::atomic<bool> g_stop{false};

void advance(timespec& t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}

int run(const helix::dds::DdsSettings& dds, int joints, std::vector<double> q, double rate_hz,
        double lag_s, double duration_s) {
  helix::dds::DdsParticipant participant(dds, "helix-sim-driver");
  fdds::DataWriter* writer = participant.publisher().create_datawriter(
      &participant.topic<helix::msg::JointStatePubSubType>(helix::dds::kDriverStateLeaf),
      helix::dds::stream_writer_qos());
  fdds::DataReader* reader = participant.subscriber().create_datareader(
      &participant.topic<helix::msg::JointCommandPubSubType>(helix::dds::kDriverCommandLeaf),
      helix::dds::stream_reader_qos(8));
  if (writer == nullptr || reader == nullptr) {
    throw helix::InputError("", 0, "dds", "could not create the driver's writer or reader");
  }
  const double dt = 1.0 / rate_hz;
  const double alpha = lag_s > 0.0 ? 1.0 - std::exp(-dt / lag_s) : 1.0;
  std::vector<double> q_cmd = q;
  helix::runtime::JointStateSample state;
  state.joint_count = static_cast<uint8_t>(joints);
  helix::msg::JointState state_msg;
  helix::msg::JointCommand command_msg;
  fdds::SampleInfo info;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const long period_ns = static_cast<long>(1e9 / rate_hz + 0.5);
  const uint64_t ticks = duration_s > 0.0 ? static_cast<uint64_t>(duration_s * rate_hz) : 0;
  for (uint64_t tick = 0; !g_stop.load() && (ticks == 0 || tick < ticks); ++tick) {
    while (reader->take_next_sample(&command_msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (command_msg.joint_count() != joints) {
        std::cerr << "helix-sim-driver: command for " << int(command_msg.joint_count())
                  << " joints ignored (this arm has " << joints << ")\n";
        continue;
      }
      for (int i = 0; i < joints; ++i) q_cmd[i] = command_msg.q()[i];
    }
    for (int i = 0; i < joints; ++i) {
      const double step = alpha * (q_cmd[i] - q[i]);
      q[i] += step;
      state.q[i] = q[i];
      state.dq[i] = step / dt;
    }
    state.sequence = tick;
    state.time_s = static_cast<double>(tick) * dt;
    helix::dds::to_idl(state, helix::dds::monotonic_now_ns(), state_msg);
    writer->write(&state_msg);
    advance(next, period_ns);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
  participant.subscriber().delete_datareader(reader);
  participant.publisher().delete_datawriter(writer);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"helix-sim-driver: a simulated arm behind helixd's DDS backend"};
  helix::dds::DdsSettings dds;
  int joints = 7;
  std::vector<double> q0_deg{0, 0, 0, -90, 0, 90, 0};  // the chapter 3 start pose
  double rate_hz = 1000.0;
  double lag_s = 0.005;
  double duration_s = 0.0;
  bool dds_log = false;
  app.add_option("--profile", dds.profile_file, "Fast DDS XML profile file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--profile-name", dds.profile_name, "participant profile")->capture_default_str();
  app.add_option("--domain", dds.domain_id, "DDS domain id (default: ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, helix::dds::kMaxDomainId))
      ->capture_default_str();
  app.add_option("--prefix", dds.topic_prefix, "topic prefix (as helixd's)")->capture_default_str();
  app.add_option("--joints", joints, "joint count")->check(CLI::Range(1, 8))->capture_default_str();
  app.add_option("--q0-deg", q0_deg, "initial joint values, degrees")->capture_default_str();
  app.add_option("--rate", rate_hz, "state rate, Hz")->check(helix::cli::kFiniteNumber & CLI::Range(1.0, 10000.0))
      ->capture_default_str();
  app.add_option("--lag", lag_s, "first-order lag time constant, s (0: none)")
      ->check(helix::cli::kFiniteNumber & CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--duration", duration_s, "stop after this many seconds (0: run until SIGINT)")
      ->check(helix::cli::kFiniteNumber & CLI::NonNegativeNumber);
  app.add_flag("--dds-log", dds_log, "show Fast DDS's own log");
  if (const std::optional<int> status = helix::cli::parse_command_line(app, argc, argv, "helix-sim-driver")) {
    return *status;
  }
  if (static_cast<int>(q0_deg.size()) != joints) {
    std::cerr << "helix-sim-driver: --q0-deg needs " << joints << " values, got "
              << q0_deg.size() << "\n";
    return helix::cli::kExitBadInput;
  }
  helix::dds::show_fast_dds_log(dds_log);
  std::vector<double> q(static_cast<size_t>(joints));
  for (int i = 0; i < joints; ++i) q[i] = q0_deg[i] * M_PI / 180.0;
  std::signal(SIGINT, [](int) { g_stop.store(true); });
  std::signal(SIGTERM, [](int) { g_stop.store(true); });
  try {
    // ROS_DOMAIN_ID replaces the default domain; an explicit --domain is more specific still.
    if (app.get_option("--domain")->count() == 0) helix::dds::apply_ros_domain_id(dds);
    return run(dds, joints, q, rate_hz, lag_s, duration_s);
  } catch (const helix::InputError& e) {
    std::cerr << "helix-sim-driver: " << e.what() << "\n";
    return helix::cli::kExitBadInput;
  }
}
