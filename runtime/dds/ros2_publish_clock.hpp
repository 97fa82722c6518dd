// What helixd's ROS 2 publishers (joint states, controller state) share: decimating the loop's
// samples to a topic's rate, on the controller's tick time so that a 1 kHz loop at 250 Hz
// publishes every 4th tick whatever the DDS thread's timing; and header.stamp on
// CLOCK_REALTIME (ROS 2's time) for a sample stamped on CLOCK_MONOTONIC when the loop handed
// it over. DDS thread only.
#pragma once

#include <time.h>

#include <cstdint>

#include "builtin_interfaces/msg/Time.h"

namespace helix::dds {

class Ros2RateDecimator {
 public:
  explicit Ros2RateDecimator(double rate_hz) : period_s_(1.0 / rate_hz) {}

  // Whether the sample at controller time time_s is to be published.
  bool due(double time_s) {
    if (next_due_s_ >= 0.0 && time_s + kDueSlack_s < next_due_s_) return false;
    // The next one a period after this one was due; after a gap (dropped samples), a period
    // after this one.
    next_due_s_ = next_due_s_ < 0.0 ? time_s + period_s_ : next_due_s_ + period_s_;
    if (next_due_s_ + kDueSlack_s <= time_s) next_due_s_ = time_s + period_s_;
    return true;
  }

 private:
  // Controller times are sums of periods: a due time may come out an ulp after the tick that
  // should meet it. Far below any period.
  static constexpr double kDueSlack_s = 1e-9;
  double period_s_;
  double next_due_s_ = -1.0;  // < 0: the first sample is due
};

// The wall-clock time of the hand-over: now on CLOCK_REALTIME less the time since then.
inline void set_realtime_stamp(builtin_interfaces::msg::Time& stamp, uint64_t stamp_monotonic_ns) {
  auto clock_ns = [](clockid_t clock) {
    timespec t{};
    clock_gettime(clock, &t);
    return static_cast<int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
  };
  const int64_t age_ns = clock_ns(CLOCK_MONOTONIC) - static_cast<int64_t>(stamp_monotonic_ns);
  const int64_t stamp_ns = clock_ns(CLOCK_REALTIME) - (age_ns > 0 ? age_ns : 0);
  stamp.sec(static_cast<int32_t>(stamp_ns / 1'000'000'000));
  stamp.nanosec(static_cast<uint32_t>(stamp_ns % 1'000'000'000));
}

}  // namespace helix::dds
