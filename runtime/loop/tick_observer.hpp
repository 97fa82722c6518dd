// What run_daemon hands an observer after every tick (daemon/daemon.hpp, DaemonOptions): one
// row of the per-tick log, and the interface the CSV logs (script/csv_log.hpp,
// script/async_csv_log.hpp) implement.
#pragma once

#include <array>
#include <cstdint>

#include "types/motion_types.hpp"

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

}  // namespace helix::runtime
