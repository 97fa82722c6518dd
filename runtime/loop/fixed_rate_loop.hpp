// The fixed-rate loop: sleeps to absolute deadlines on a Clock, measures each tick's wake-up
// latency (wake - deadline) and compute time (end - wake), counts overruns (a tick that ends
// after the next deadline) and skips the deadlines it missed rather than bursting to catch up,
// so a late tick never makes the arm move faster. Real-time safe after construction.
#pragma once

#include <array>
#include <cstdint>

#include "clock/clock.hpp"
#include "controller/motion_types.hpp"
#include "loop/latency_histogram.hpp"
#include "loop/stop_flag.hpp"

namespace helix::runtime {

inline constexpr int kTickCategories = 8;  // compute time is kept per category (request kind)

struct LoopCounters {
  uint64_t ticks = 0;
  uint64_t overruns = 0;
  uint64_t missed_deadlines = 0;  // deadlines skipped because of overruns
  int consecutive_overruns = 0;
  LatencyHistogram wakeup_latency;
  LatencyHistogram compute;                                   // every tick
  std::array<LatencyHistogram, kTickCategories> compute_by_category;

  void clear();
  LoopStatistics statistics() const;  // the summary ControllerStatus carries
};

struct TickContext {
  uint64_t tick = 0;          // ticks run before this one
  int64_t deadline_ns = 0;    // this tick's deadline on the loop's clock
  double time_s = 0.0;        // deadline - start of the loop
  double period_s = 0.0;
  const LoopCounters* counters = nullptr;  // up to the previous tick
};

class LoopTask {
 public:
  virtual ~LoopTask() = default;
  // One tick; real-time safe. Returns the category (0 .. kTickCategories-1) its compute time
  // is counted under.
  virtual int update(const TickContext& context) = 0;
};

class FixedRateLoop {
 public:
  FixedRateLoop(Clock& clock, int64_t period_ns) : clock_(clock), period_ns_(period_ns) {}

  // Runs ticks until stop is requested or max_ticks (0: no limit) have run; returns the
  // number of ticks run. The first tick runs at once (its deadline is the start).
  uint64_t run(LoopTask& task, const StopFlag& stop, uint64_t max_ticks);

  const LoopCounters& counters() const { return counters_; }
  LoopCounters& counters() { return counters_; }
  int64_t period_ns() const { return period_ns_; }

 private:
  Clock& clock_;
  int64_t period_ns_;
  LoopCounters counters_;
};

}  // namespace helix::runtime
