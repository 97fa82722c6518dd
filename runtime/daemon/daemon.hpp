// helixd's core as a function: main() builds the clock, the ControllerIo (script runner or DDS
// bridge) and the ArmBackend (simulated arm or external driver) and hands them in. Set-up
// (model, limits, workspaces) happens before the first tick and may throw InputError; after
// that, everything the loop calls is real-time safe.
//
// Threading: run_daemon runs the loop on the calling thread. The ControllerIo and ArmBackend
// methods are called from that thread only (see their headers); their own threads (DDS) must
// be running before the call and are left alone. With options.real_time the calling thread is
// switched to SCHED_FIFO and memory is locked (mlockall) when permitted, else one warning line
// goes to stderr and the loop runs best-effort. SIGINT/SIGTERM handling belongs to main: it
// raises the StopFlag, and run_daemon returns after the current tick.
#pragma once

#include <cstdint>
#include <array>
#include <memory>
#include <string>

#include "backend/arm_backend.hpp"
#include "clock/clock.hpp"
#include "config/daemon_config.hpp"
#include "controller/controller_io.hpp"
#include "loop/fixed_rate_loop.hpp"
#include "loop/stop_flag.hpp"

namespace helix::runtime {

// One row of the per-tick log: what the CSV logger (or a test) sees after each tick.
struct TickRecord {
  uint64_t tick = 0;
  double time_s = 0.0;
  ControllerState state = ControllerState::kIdle;
  uint32_t active_request_id = 0;
  int joint_count = 0;
  std::array<double, kMaxJoints> q{};     // measured
  std::array<double, kMaxJoints> q_cmd{}; // commanded (after the limit enforcer)
  int64_t wakeup_latency_ns = 0;          // this tick's (0 on the simulated clock)
  int64_t compute_ns = 0;
};

// Called on the loop thread after every tick. In sim-time runs it may write a file (time is
// simulated, so I/O cannot make a tick late); in real runs it must be real-time safe
// (AsyncCsvLog: a lock-free hand-off to a logging thread).
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void on_tick(const TickRecord& record) = 0;
  // Records it could not take so far (a full queue); they are in the loop statistics.
  virtual uint64_t dropped_records() const { return 0; }
};

struct DaemonOptions {
  uint64_t max_ticks = 0;             // 0: until the StopFlag is raised
  bool real_time = false;             // try mlockall + SCHED_FIFO for the calling thread
  int sched_priority = 80;
  TickObserver* observer = nullptr;   // optional
  LoopCounters* counters_out = nullptr;  // optional: the loop statistics at the end
};

// Runs the controller loop until stopped (or max_ticks). Returns 0 after a clean stop, 1 when
// the controller ended in fault. Throws InputError during set-up (e.g. backend joint count
// differs from the model's).
int run_daemon(const config::DaemonConfig& config, Clock& clock, ControllerIo& io,
               ArmBackend& backend, StopFlag& stop, const DaemonOptions& options = {});

// The in-process simulated arm the config describes (backend: simulated).
std::unique_ptr<ArmBackend> make_simulated_arm(const config::DaemonConfig& config);

// The one warning helixd prints when it cannot get real-time scheduling; "" when it got it.
// Exposed so tests and the DDS main can check it without running a loop.
std::string enter_real_time(int sched_priority);

}  // namespace helix::runtime
