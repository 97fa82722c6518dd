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
#include <memory>
#include <string>

#include "backend/arm_backend.hpp"
#include "clock/clock.hpp"
#include "config/daemon_config.hpp"
#include "controller/controller_io.hpp"
#include "loop/fixed_rate_loop.hpp"
#include "loop/stop_flag.hpp"
#include "loop/tick_observer.hpp"

namespace helix::runtime {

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
