// The loop's sense of time: the steady clock in real runs, a simulated clock in deterministic
// runs and tests. Times are nanoseconds on a monotonic axis with an arbitrary origin.
#pragma once

#include <cstdint>

namespace helix::runtime {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual int64_t now_ns() = 0;
  // Returns once now_ns() >= deadline_ns (immediately when the deadline has passed).
  // Real-time safe: no allocation, no lock.
  virtual void sleep_until_ns(int64_t deadline_ns) = 0;
};

// CLOCK_MONOTONIC with absolute-deadline sleeps (clock_nanosleep, TIMER_ABSTIME), so a late
// wake-up never shifts the following deadlines. With a spin margin it sleeps to
// deadline - margin and busy-waits on the clock for the rest: the timer's usual wake-up
// latency (tens of us on a VM) falls inside the margin, so the thread is running at the
// deadline; a wake-up later than the margin is as late as without it.
class SteadyClock final : public Clock {
 public:
  explicit SteadyClock(int64_t spin_margin_ns = 0) : spin_margin_ns_(spin_margin_ns) {}
  int64_t now_ns() override;
  void sleep_until_ns(int64_t deadline_ns) override;
  int64_t spin_margin_ns() const { return spin_margin_ns_; }

 private:
  int64_t spin_margin_ns_;
};

// Time advances only when the loop sleeps (to exactly the deadline) or when a test says so:
// every run is the same run.
class SimulatedClock : public Clock {
 public:
  explicit SimulatedClock(int64_t start_ns = 0) : now_ns_(start_ns) {}
  int64_t now_ns() override { return now_ns_; }
  void sleep_until_ns(int64_t deadline_ns) override {
    if (deadline_ns > now_ns_) now_ns_ = deadline_ns;
  }
  void advance_ns(int64_t delta_ns) { now_ns_ += delta_ns; }

 private:
  int64_t now_ns_;
};

}  // namespace helix::runtime
