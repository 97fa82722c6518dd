// The fixed-rate loop: sleeps to absolute deadlines on a Clock, measures each tick's wake-up
// latency (wake - deadline) and compute time (end of update() - wake), and counts overruns.
//
// An overrun is a tick whose work (update() and after_tick()) ends after the NEXT tick's
// deadline, so the next tick cannot start on time. It is counted as a compute overrun when
// the compute time alone exceeds the period, else as a late-wake overrun (the thread woke so
// late that an ordinary tick still ran past the next deadline: the scheduler's or the host's
// doing, not the work's). A tick that wakes late but finishes before the next deadline is not
// an overrun; its lateness is in the wake-up histogram. After an overrun the deadlines already
// passed are skipped rather than run in a burst, so a late tick never makes the arm move faster.
// Real-time safe after construction.
#pragma once

#include <array>
#include <cstdint>

#include "clock/clock.hpp"
#include "loop/latency_histogram.hpp"
#include "loop/stop_flag.hpp"
#include "types/motion_types.hpp"
#include "types/request_kinds.hpp"  // kTickCategories: compute time is kept per request kind

namespace helix::runtime {


struct LoopCounters {
  uint64_t ticks = 0;
  uint64_t overruns = 0;            // = compute_overruns + late_wake_overruns
  uint64_t compute_overruns = 0;    // compute time alone longer than the period
  uint64_t late_wake_overruns = 0;  // the rest: woke too late to finish before the next deadline
  uint64_t missed_deadlines = 0;    // deadlines skipped because of overruns
  uint64_t log_records_dropped = 0;  // per-tick log records the logging thread had no room for
  int consecutive_overruns = 0;
  // Periods skipped since the last punctual tick: one overrun of a loop stopped for 2 s (SIGSTOP,
  // a swapped-out host) skips 2000 at 1 kHz, which consecutive_overruns counts as 1.
  int64_t consecutive_missed_periods = 0;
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

// This tick's timing, as the loop measured it.
struct TickTiming {
  int64_t wakeup_latency_ns = 0;  // wake - deadline
  int64_t compute_ns = 0;         // update()'s duration
};

class LoopTask {
 public:
  virtual ~LoopTask() = default;
  // One tick; real-time safe. Returns the category (0 .. kTickCategories-1) its compute time
  // is counted under.
  virtual int update(const TickContext& context) = 0;
  // Right after update() has been timed (e.g. to log the tick with its timing); real-time safe.
  // counters are this loop's, for the task to add to (log_records_dropped).
  virtual void after_tick(const TickContext& context, const TickTiming& timing, LoopCounters& counters) {
    (void)context;
    (void)timing;
    (void)counters;
  }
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
