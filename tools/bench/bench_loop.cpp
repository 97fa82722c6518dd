// bench_loop: helixd's controller loop at its configured rate (1 kHz) on the steady clock with
// the simulated arm, cycling through every request kind, for --seconds (default 60). Prints
// the wake-up latency (p50, p99, p99.9, max), the compute time per tick for each request kind
// (p50, p99, max) and the overruns (compute vs late wake-up, see loop/fixed_rate_loop.hpp).
// --mode baseline runs the same loop with no work at all (the same FixedRateLoop, so the same
// clock_nanosleep(TIMER_ABSTIME) sleeps and the same statistics): the jitter the machine has by
// itself. --mode stall only reads the clock in a busy loop (no sleep, no system call): every
// gap between two reads is time the thread did not run, taken by the kernel or, on a virtual
// machine, by the host; a gap longer than the period makes any loop miss a deadline, whatever
// it does. --mode both runs the baseline, then the loop; --mode all the stall probe first.
// --spin-margin-us overrides the config's spin_margin_us. Prints the load average before and
// after each run. A plain executable, not a test: timing depends on the machine.
#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <vector>

#include "backend/simulated_arm.hpp"
#include "clock/clock.hpp"
#include "config/daemon_config.hpp"
#include "controller/controller.hpp"
#include "daemon/daemon.hpp"
#include "loop/off_loop_worker.hpp"
#include "helix/input_error.hpp"

namespace {

using namespace helix::runtime;

constexpr double kDeg = std::numbers::pi / 180.0;

helix::runtime::StopFlag g_stop;
void on_signal(int) { g_stop.request(); }

// Feeds a fixed cycle of requests: each waits for the previous one's final reply, except the
// stop, which is sent a while into the move before it (so it really decelerates). Real-time
// safe: fixed arrays, no allocation.
class CyclingIo final : public ControllerIo {
 public:
  struct Step {
    MotionRequest request;
    bool wait_for_previous = true;  // false: send `delay_ticks` after the previous was sent
    int delay_ticks = 0;
  };

  explicit CyclingIo(std::vector<Step> steps) : steps_(std::move(steps)) {}

  bool poll_request(MotionRequest& request) override {
    const Step& s = steps_[next_];
    const bool due = s.wait_for_previous ? previous_done_ && tick_ >= done_tick_ + 20
                                         : tick_ >= sent_tick_ + static_cast<uint64_t>(s.delay_ticks);
    if (!due) return false;
    request = s.request;
    request.id = ++id_;
    current_kind_ = request.kind;
    sent_tick_ = tick_;
    previous_done_ = false;
    next_ = (next_ + 1) % steps_.size();
    return true;
  }
  void publish_reply(const MotionReply& reply) override {
    if (reply.request_id != id_) return;
    const size_t k = static_cast<size_t>(current_kind_);
    if (reply.kind == ReplyKind::kAccepted) return;
    if (reply.kind == ReplyKind::kCompleted) ++completed_[k];
    if (reply.kind == ReplyKind::kFailed) ++failed_[k];
    if (reply.kind == ReplyKind::kRejected) ++rejected_[k];
    previous_done_ = true;
    done_tick_ = tick_;
  }
  void publish_joint_state(const JointStateSample& state) override { tick_ = state.sequence; }
  void publish_joint_command(const JointCommandSample&) override {}
  void publish_status(const ControllerStatus&) override {}
  // As helixd's DDS bridge does: a trajectory is planned on a worker thread, not in the tick.
  bool run_off_loop(OffLoopJob& job) override { return worker_.submit(job); }

  void print_outcomes() const {
    for (size_t k = 0; k < completed_.size(); ++k) {
      if (completed_[k] + failed_[k] + rejected_[k] == 0) continue;
      std::printf("  %-12s completed %llu, failed %llu, rejected %llu\n", to_string(static_cast<RequestKind>(k)),
                  static_cast<unsigned long long>(completed_[k]), static_cast<unsigned long long>(failed_[k]),
                  static_cast<unsigned long long>(rejected_[k]));
    }
  }

 private:
  std::vector<Step> steps_;
  size_t next_ = 0;
  uint32_t id_ = 0;
  RequestKind current_kind_ = RequestKind::kHold;
  uint64_t tick_ = 0;
  uint64_t sent_tick_ = 0;
  uint64_t done_tick_ = 0;
  bool previous_done_ = true;
  static constexpr size_t kKinds = kRequestKindCount;
  std::array<uint64_t, kKinds> completed_{}, failed_{}, rejected_{};
  OffLoopWorker worker_;
};

MotionRequest joints(const std::vector<double>& q_deg, double speed_scale) {
  MotionRequest r;
  r.kind = RequestKind::kMoveJoints;
  r.joint_count = static_cast<uint8_t>(q_deg.size());
  for (size_t i = 0; i < q_deg.size(); ++i) r.q_target[i] = q_deg[i] * kDeg;
  r.speed_scale = speed_scale;
  return r;
}

std::vector<CyclingIo::Step> request_cycle() {
  MotionRequest pose;  // the chapter 3 start pose of the cylinder tool's tip
  pose.kind = RequestKind::kMovePose;
  pose.ik_method = IkMethod::kDls;
  const double c = std::sqrt(0.5);
  pose.T_target = {c, c, 0, 0.5545, c, -c, 0, 0, 0, 0, -1, 0.5245, 0, 0, 0, 1};
  MotionRequest linear = pose;  // a straight line 10 cm forward and 5 cm down from there
  linear.kind = RequestKind::kMoveLinear;
  linear.T_target[3] += 0.10;
  linear.T_target[11] -= 0.05;
  MotionRequest point;  // chapter 3 forward reach with its wall, keeping the tool axis
  point.kind = RequestKind::kMovePoint;
  point.p_goal = {0.75, 0.0, 0.3};
  point.keep_axis = true;
  point.wall_count = 1;
  point.walls[0] = {{0, 0, 1}, {0, 0, 0.29}};
  MotionRequest stop;
  stop.kind = RequestKind::kStop;
  MotionRequest hold;
  hold.kind = RequestKind::kHold;
  // execute_trajectory: 12 waypoints around the start, timed (quintic, 0.4 s apart) and
  // untimed (timed by helix); their payloads live as long as the program.
  static TrajectoryPayload timed, untimed;
  for (TrajectoryPayload* t : {&timed, &untimed}) {
    t->point_count = 12;
    t->joint_count = 7;
    t->has_times = t == &timed;
    t->has_velocities = t->has_accelerations = t == &timed;
    const double start_deg[7] = {0, 0, 0, -90, 0, 90, 0};
    for (size_t k = 0; k < 12; ++k) {
      const double phase = 2.0 * M_PI * static_cast<double>(k + 1) / 12.0;
      t->time_from_start_s[k] = 0.4 * static_cast<double>(k + 1);
      for (size_t i = 0; i < 7; ++i) {
        t->q[k][i] = (start_deg[i] + 15.0 * std::sin(phase + static_cast<double>(i))) * kDeg;
        t->dq[k][i] = t->ddq[k][i] = 0.0;
      }
    }
  }
  MotionRequest timed_request, untimed_request;
  timed_request.kind = untimed_request.kind = RequestKind::kExecuteTrajectory;
  timed_request.trajectory = &timed;
  untimed_request.trajectory = &untimed;
  return {
      {joints({20, -10, 10, -100, 10, 100, 20}, 0.5)},
      {pose},
      {linear},
      {point},
      {joints({-30, 20, -20, -120, -20, 120, -40}, 1.0)},
      {stop, false, 250},
      {hold},
      {joints({0, 0, 0, -90, 0, 90, 0}, 1.0)},
      {timed_request},
      {untimed_request},
  };
}

void print_histogram(const char* name, const LatencyHistogram& h, bool with_p999) {
  if (h.total() == 0) return;
  std::printf("  %-12s ticks %8llu   p50 %8.2f us   p99 %8.2f us", name, static_cast<unsigned long long>(h.total()),
              static_cast<double>(h.percentile_ns(0.50)) * 1e-3, static_cast<double>(h.percentile_ns(0.99)) * 1e-3);
  if (with_p999) std::printf("   p99.9 %8.2f us", static_cast<double>(h.percentile_ns(0.999)) * 1e-3);
  std::printf("   max %8.2f us\n", static_cast<double>(h.max_ns()) * 1e-3);
}

// The baseline: a tick that does nothing.
class NoWork final : public LoopTask {
 public:
  int update(const TickContext&) override { return 0; }
};

void print_load(const char* when) {
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) == 3) std::printf("load average %s: %.2f %.2f %.2f\n", when, load[0], load[1], load[2]);
}

void print_overruns(const LoopCounters& counters) {
  std::printf("ticks %llu, overruns %llu (compute %llu, late wake-up %llu; missed deadlines %llu)\n",
              static_cast<unsigned long long>(counters.ticks), static_cast<unsigned long long>(counters.overruns),
              static_cast<unsigned long long>(counters.compute_overruns),
              static_cast<unsigned long long>(counters.late_wake_overruns),
              static_cast<unsigned long long>(counters.missed_deadlines));
  std::printf("wake-up latency (wake - deadline):\n");
  print_histogram("all", counters.wakeup_latency, true);
}

void run_baseline(const helix::config::DaemonConfig& config, double seconds) {
  std::printf("baseline: %.0f s at %g Hz, the same loop with no work (spin margin %.0f us)\n", seconds, config.rate_hz,
              config.spin_margin_us);
  print_load("before");
  std::fflush(stdout);
  const std::string warning = enter_real_time(80);
  if (!warning.empty()) std::fprintf(stderr, "%s\n", warning.c_str());
  SteadyClock clock(config.spin_margin_ns());
  auto loop = std::make_unique<FixedRateLoop>(clock, config.period_ns());
  NoWork task;
  loop->run(task, g_stop, static_cast<uint64_t>(seconds * config.rate_hz));
  print_overruns(loop->counters());
  print_load("after");
}

// Busy-reads the clock for `seconds`: the gaps the thread was not running. No sleep, so the
// CPU never idles (on a VM: the host never sees an idle vCPU to deschedule).
void run_stall_probe(const helix::config::DaemonConfig& config, double seconds) {
  std::printf("stall probe: %.0f s reading the clock in a busy loop (no sleep, no system call)\n", seconds);
  print_load("before");
  std::fflush(stdout);
  const int64_t period_ns = config.period_ns();
  SteadyClock clock;  // final: its reads are direct clock_gettime (vDSO) calls
  const int64_t end_ns = clock.now_ns() + static_cast<int64_t>(seconds * 1e9);
  LatencyHistogram gaps;  // only gaps over 10 us: the reads themselves take ~20 ns
  uint64_t over_100us = 0, over_half_period = 0, over_period = 0;
  int64_t previous_ns = clock.now_ns();
  while (previous_ns < end_ns && !g_stop.requested()) {
    const int64_t now_ns = clock.now_ns();
    const int64_t gap_ns = now_ns - previous_ns;
    previous_ns = now_ns;
    if (gap_ns < 10'000) continue;
    gaps.record(gap_ns);
    over_100us += gap_ns > 100'000;
    over_half_period += gap_ns > period_ns / 2;
    over_period += gap_ns > period_ns;
  }
  std::printf("gaps > 10 us %llu, > 100 us %llu, > half the period %llu, > the period (%.0f us) %llu\n",
              static_cast<unsigned long long>(gaps.total()), static_cast<unsigned long long>(over_100us),
              static_cast<unsigned long long>(over_half_period), static_cast<double>(period_ns) * 1e-3,
              static_cast<unsigned long long>(over_period));
  print_histogram("gaps > 10us", gaps, true);
  print_load("after");
}

void run_controller_loop(const helix::config::DaemonConfig& config, double seconds) {
  CyclingIo io(request_cycle());
  SimulatedArm arm(config.sim_initial_q_rad, config.sim_lag_time_constant_s);
  SteadyClock clock(config.spin_margin_ns());
  LoopCounters counters;
  DaemonOptions options;
  options.max_ticks = static_cast<uint64_t>(seconds * config.rate_hz);
  options.real_time = true;  // prints the one warning line when not permitted
  options.counters_out = &counters;
  std::printf("bench_loop: %.0f s at %g Hz on the steady clock, simulated arm, model %s, tool %s, spin margin %.0f us\n",
              seconds, config.rate_hz, config.robot.name.c_str(), config.tool.c_str(), config.spin_margin_us);
  print_load("before");
  std::fflush(stdout);
  run_daemon(config, clock, io, arm, g_stop, options);
  print_overruns(counters);
  std::printf("compute time per tick, by what the tick did:\n");
  for (int c = 0; c < kTickCategories; ++c) {
    print_histogram(category_name(c), counters.compute_by_category[static_cast<size_t>(c)], false);
  }
  print_histogram("all", counters.compute, true);
  std::printf("requests:\n");
  io.print_outcomes();
  print_load("after");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_loop: helixd's loop on the steady clock with the simulated arm"};
  std::string config_file = HELIX_DEFAULT_DAEMON_CONFIG;
  double seconds = 60.0;
  std::string mode = "loop";
  double spin_margin_us = -1.0;
  app.add_option("--config", config_file, "daemon settings (YAML)")->capture_default_str();
  app.add_option("--seconds", seconds, "how long to run (each run, with --mode both)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--mode", mode,
                 "loop: the controller loop; baseline: the same loop with no work; both: baseline then loop; "
                 "stall: a busy clock-reading loop (the machine's own stalls); all: stall, baseline, loop")
      ->capture_default_str()
      ->check(CLI::IsMember({"loop", "baseline", "both", "stall", "all"}));
  app.add_option("--spin-margin-us", spin_margin_us, "override the config's spin_margin_us (0: sleep to the deadline)");
  CLI11_PARSE(app, argc, argv);
  try {
    helix::config::DaemonConfig config = helix::config::load_daemon_config(config_file);
    if (spin_margin_us >= 0.0) {
      if (spin_margin_us > 0.5e6 / config.rate_hz) {
        std::fprintf(stderr, "bench_loop: --spin-margin-us must be at most half the period\n");
        return 2;
      }
      config.spin_margin_us = spin_margin_us;
    }
    std::signal(SIGINT, on_signal);
    const bool all = mode == "all";
    if (all || mode == "stall") run_stall_probe(config, seconds);
    if (all) std::printf("\n");
    if (all || mode == "both" || mode == "baseline") run_baseline(config, seconds);
    if (all || mode == "both") std::printf("\n");
    if (all || mode == "both" || mode == "loop") run_controller_loop(config, seconds);
    return 0;
  } catch (const helix::InputError& e) {
    std::fprintf(stderr, "bench_loop: %s\n", e.what());
    return 2;
  }
}
