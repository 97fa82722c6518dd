// helixd: the control daemon. Normal runs: the fixed-rate loop on the steady clock, requests
// and state over DDS, the simulated arm or an external driver as the config says.
// --sim-time runs: a script of requests on the simulated clock and the simulated arm, headless
// and deterministic, with a per-tick CSV log.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "backend/simulated_arm.hpp"
#include "common/cli_exit.hpp"
#include "common/cli_number.hpp"
#include "clock/clock.hpp"
#include "config/data_files.hpp"
#include "config/daemon_config.hpp"
#include "controller/request_validation.hpp"
#include "daemon/daemon.hpp"
#include "helix/input_error.hpp"
#include "script/async_csv_log.hpp"
#include "script/csv_log.hpp"
#include "script/script.hpp"
#ifdef HELIX_HAVE_DDS
#include "dds/daemon_presence.hpp"
#include "dds/dds_arm_backend.hpp"
#include "dds/dds_controller_io.hpp"
#include "dds/dds_participant.hpp"
#include "dds/dds_settings.hpp"
#endif

namespace {

helix::runtime::StopFlag g_stop;
#ifdef HELIX_HAVE_DDS
// How long helixd looks for another daemon on its topics before it starts.
constexpr std::chrono::milliseconds kRivalDiscovery{1000};
// How long it waits for an external driver's first joint state.
constexpr double kDriverWait = 10.0;
#endif

void on_signal(int) { g_stop.request(); }

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// Replays the script; prints one line per request; 0 when every request completed, else 1.
int run_sim_time(const helix::config::DaemonConfig& config, const std::string& script_file, uint64_t ticks,
                 const std::string& log_file) {
  using namespace helix::runtime;
  ScriptIo io(load_script(script_file));
  SimulatedArm arm(config.sim_initial_q_rad, config.sim_lag_time_constant_s);
  SimulatedClock clock;
  std::unique_ptr<CsvLog> log;
  if (!log_file.empty()) log = std::make_unique<CsvLog>(log_file, config.joint_count());
  DaemonOptions options;
  options.max_ticks = ticks;
  options.observer = log.get();
  const int status = run_daemon(config, clock, io, arm, g_stop, options);
  // The log appears whole or not at all: written beside its path, renamed into place here.
  bool log_failed = false;
  if (log) {
    try {
      log->commit();
    } catch (const helix::InputError& e) {
      std::fprintf(stderr, "helixd: log %s\n", e.what());
      log_failed = true;
    }
  }

  int unfinished = 0;
  for (const ScriptEntry& e : io.entries()) {
    const RecordedReply* r = io.final_reply(e.request.id);
    std::printf("helixd: request %u (%s, tick %llu): ", static_cast<unsigned>(e.request.id),
                to_string(e.request.kind), static_cast<unsigned long long>(e.tick));
    if (r == nullptr) {
      std::printf("no reply (not released within %llu ticks)\n", static_cast<unsigned long long>(ticks));
      ++unfinished;
      continue;
    }
    std::printf("%s at tick %llu%s%s\n", to_string(r->reply.kind), static_cast<unsigned long long>(r->tick),
                r->reply.reason[0] != '\0' ? ": " : "", r->reply.reason.data());
    if (r->reply.kind != ReplyKind::kCompleted) ++unfinished;
  }
  // The last status published (at the status rate: it may be a few ticks old).
  std::printf("helixd: enforcer cuts %llu, signal violations %llu\n",
              static_cast<unsigned long long>(io.last_status().enforcer_cuts),
              static_cast<unsigned long long>(io.last_status().signal_violations));
  if (status != 0) std::printf("helixd: ended in fault: %s\n", io.last_status().fault_reason.data());
  if (unfinished > 0) {
    std::printf("helixd: %d of %zu requests did not complete\n", unfinished, io.entries().size());
    return helix::cli::kExitFailed;  // 3 is "no daemon answered", which a script run never is
  }
  if (log_failed) return helix::cli::kExitFailed;
  return status;
}

#ifdef HELIX_HAVE_DDS
// One line a ROS 2 topic: what it carries, or why it is idle. Under DDS Security the keystore's
// permissions grant helix's own topics only, so the rt/ topics are neither written nor read.
void print_ros2_topics(const helix::config::DaemonConfig& config, const helix::dds::Ros2Settings& ros2,
                       const helix::dds::DdsControllerIo& io) {
  constexpr const char* kNoGrant = "DDS Security's permissions grant no";
  if (io.ros2_joint_states_writing()) {
    std::fprintf(stderr, "helixd: ROS 2: /joint_states (%s) at %g Hz, joints %s..%s, frame %s\n",
                 helix::dds::kRos2JointStatesTopic, config.ros2.joint_states_rate_hz, ros2.joint_names.front().c_str(),
                 ros2.joint_names.back().c_str(), ros2.frame_id.c_str());
  } else {
    std::fprintf(stderr, "helixd: ROS 2: %s %s: not written\n", kNoGrant, helix::dds::kRos2JointStatesTopic);
  }
  const std::string state_topic = helix::dds::ros2_controller_state_topic(config.ros2.controller_name);
  if (io.ros2_controller_state_writing()) {
    std::fprintf(stderr, "helixd: ROS 2: /%s/controller_state at %g Hz\n", config.ros2.controller_name.c_str(),
                 config.ros2.controller_state_rate_hz);
  } else {
    std::fprintf(stderr, "helixd: ROS 2: %s %s: not written\n", kNoGrant, state_topic.c_str());
  }
  const std::string trajectory_topic = helix::dds::ros2_joint_trajectory_topic(config.ros2.controller_name);
  if (io.ros2_joint_trajectory_reading()) {
    std::fprintf(stderr, "helixd: ROS 2: /%s/joint_trajectory read\n", config.ros2.controller_name.c_str());
  } else {
    std::fprintf(stderr, "helixd: ROS 2: %s %s: not read\n", kNoGrant, trajectory_topic.c_str());
  }
}
#endif

int run_real_time(const helix::config::DaemonConfig& config, const std::string& log_file, uint64_t log_max_bytes) {
  using namespace helix::runtime;
#ifdef HELIX_HAVE_DDS
  helix::dds::DdsSettings settings;
  if (!config.dds.profile_file.empty()) settings.profile_file = config.dds.profile_file;
  if (!config.dds.profile_name.empty()) settings.profile_name = config.dds.profile_name;
  if (!config.dds.topic_prefix.empty()) settings.topic_prefix = config.dds.topic_prefix;
  settings.domain_id = config.dds.domain_id;
  const bool domain_from_ros = helix::dds::apply_ros_domain_id(settings);  // ROS 2's shells set it
  helix::dds::validate(settings);
  helix::dds::DdsParticipant participant(settings, "helixd");
  // One daemon per domain and prefix: two would both execute every request. Looked for before
  // any writer of ours exists (discovery on loopback takes tens of ms); a daemon that appears
  // later faults the loop (DdsControllerIo's watch, transport_fault).
  if (helix::dds::other_daemons_within(participant, kRivalDiscovery, &g_stop) > 0) {
    std::fprintf(stderr, "helixd: another helixd already publishes on DDS domain %d, topics %s/...: not starting\n",
                 settings.domain_id, settings.topic_prefix.c_str());
    return 1;
  }
  const helix::dds::Ros2Settings ros2 = helix::dds::ros2_settings(config);
  helix::dds::DdsControllerIo io(participant, config.ros2.enabled ? &ros2 : nullptr);
  std::unique_ptr<ArmBackend> backend;
  if (config.backend == helix::config::BackendKind::kSimulated) {
    backend = make_simulated_arm(config);
  } else {
    auto driver = std::make_unique<helix::dds::DdsArmBackend>(participant, config.joint_count(),
                                                              kDriverWait, &g_stop);
    if (!driver->started()) {
      std::fprintf(stderr, "helixd: stopped while waiting for the external driver\n");
      return 0;
    }
    backend = std::move(driver);
  }
  SteadyClock clock(config.spin_margin_ns());
  LoopCounters counters;
  DaemonOptions options;
  options.real_time = true;
  options.counters_out = &counters;
  // The loop hands each tick's row to the logging thread; it never writes the file itself.
  std::unique_ptr<AsyncCsvLog> log;
  if (!log_file.empty()) {
    log = std::make_unique<AsyncCsvLog>(log_file, config.joint_count(), log_max_bytes);
    log->set_on_fault([](const std::string& what) { std::fprintf(stderr, "helixd: log %s\n", what.c_str()); });
    log->start();
    options.observer = log.get();
  }
  std::fprintf(stderr, "helixd: running at %g Hz, backend %s, DDS domain %d%s, topics %s/...\n", config.rate_hz,
               config.backend == helix::config::BackendKind::kSimulated ? "simulated" : "external",
               settings.domain_id, domain_from_ros ? " (ROS_DOMAIN_ID)" : "", settings.topic_prefix.c_str());
  if (config.ros2.enabled) print_ros2_topics(config, ros2, io);
  const int status = run_daemon(config, clock, io, *backend, g_stop, options);
  bool log_failed = false;
  if (log) {
    log->stop();  // the logging thread writes what is queued
    std::fprintf(stderr, "helixd: log %s: %llu rows written, %llu rows dropped (logging queue full)", log_file.c_str(),
                 static_cast<unsigned long long>(log->written_records()),
                 static_cast<unsigned long long>(log->queue_dropped()));
    if (log->rotations() > 0) {
      std::fprintf(stderr, ", rotated %llu times (the previous file is %s.1)",
                   static_cast<unsigned long long>(log->rotations()), log_file.c_str());
    }
    std::fprintf(stderr, "\n");
    if (log->faulted()) {
      std::fprintf(stderr, "helixd: log %s\n", log->fault_description().c_str());
      log_failed = true;
    }
    log.reset();
  }
  const LoopStatistics stats = counters.statistics();
  std::fprintf(stderr,
               "helixd: %llu ticks, %llu overruns (compute %llu, late wake-up %llu); wake-up p50 %.1f us, p99 %.1f us, "
               "max %.1f us; compute p99 %.1f us, max %.1f us\n",
               static_cast<unsigned long long>(counters.ticks), static_cast<unsigned long long>(counters.overruns),
               static_cast<unsigned long long>(counters.compute_overruns),
               static_cast<unsigned long long>(counters.late_wake_overruns), stats.wakeup_latency_p50_us,
               stats.wakeup_latency_p99_us, stats.wakeup_latency_max_us, stats.compute_p99_us, stats.compute_max_us);
  std::fprintf(stderr, "helixd: stopped%s%s\n", status != 0 ? " (in fault)" : "",
               log_failed ? " (the log is incomplete)" : "");
  return status != 0 || !log_failed ? status : helix::cli::kExitFailed;
#else
  (void)config;
  (void)log_file;
  (void)log_max_bytes;
  std::fprintf(stderr, "helixd: built without DDS: only --sim-time runs are possible\n");
  return 2;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"helixd: the helix control daemon (fixed-rate loop, limit enforcer, DDS)"};
  std::string config_file = helix::config::data_file("config/helixd.yaml", HELIX_DEFAULT_DAEMON_CONFIG);
  bool sim_time = false;
  std::string script_file;
  std::string log_file;
  uint64_t ticks = 0;
  double log_max_mb = static_cast<double>(helix::runtime::AsyncCsvLog::kDefaultMaxFileBytes >> 20);
  app.add_option("--config", config_file, "daemon settings (YAML)")->capture_default_str();
  app.add_flag("--sim-time", sim_time, "run a script on simulated time, headless and deterministic");
  app.add_option("--script", script_file, "--sim-time: the YAML list of requests");
  app.add_option("--ticks", ticks, "--sim-time: number of ticks to run");
  app.add_option("--log", log_file,
                 "per-tick CSV log (--sim-time: written atomically at the end; steady clock: by a logging thread, "
                 "whole rows, rotated by size)");
  [[maybe_unused]] bool dds_log = false;
  app.add_flag("--dds-log", dds_log, "show Fast DDS's own log (off: helixd names each refusal in one line)");
  app.add_option("--log-max-mb", log_max_mb,
                 "steady clock: rotate the log beyond this size to FILE.1 (one previous file kept); 0: never")
      ->check(helix::cli::kFiniteNumber & CLI::Range(0.0, 1e6))
      ->capture_default_str();
  return helix::cli::run_command_line(app, argc, argv, "helixd", [&] {
    if (sim_time && (script_file.empty() || ticks == 0)) {
      throw CLI::ValidationError("--sim-time", "needs --script FILE and --ticks N");
    }
    if (!sim_time && (!script_file.empty() || ticks != 0)) {
      throw CLI::ValidationError("--script/--ticks", "only with --sim-time");
    }
    const helix::config::DaemonConfig config = helix::config::load_daemon_config(config_file);
#ifdef HELIX_HAVE_DDS
    helix::dds::show_fast_dds_log(dds_log);
#endif
    install_signal_handlers();
    // A file size limit (ulimit -f) must fail the log's writes (EFBIG: counted, reported), not
    // kill the daemon with SIGXFSZ.
    std::signal(SIGXFSZ, SIG_IGN);
    const auto log_max_bytes = static_cast<uint64_t>(log_max_mb * 1024.0 * 1024.0);
    return sim_time ? run_sim_time(config, script_file, ticks, log_file) : run_real_time(config, log_file, log_max_bytes);
  });
}
