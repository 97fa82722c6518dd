#include <cerrno>
#include <ctime>

#include "clock/clock.hpp"

namespace helix::runtime {

namespace {
constexpr int64_t kNsPerS = 1'000'000'000;
}

int64_t SteadyClock::now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void SteadyClock::sleep_until_ns(int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  // A signal (SIGINT for a clean stop) interrupts the sleep; with an absolute deadline the
  // retry cannot oversleep, and the stop flag is looked at right after this tick.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace helix::runtime
