#include <cerrno>
#include <ctime>

#include "clock/clock.hpp"

namespace helix::runtime {

namespace {
constexpr int64_t kNsPerS = 1'000'000'000;

// Tells the core (and a hypervisor watching for pause loops) that this is a spin-wait.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace

int64_t SteadyClock::now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void SteadyClock::sleep_until_ns(int64_t deadline_ns) {
  const int64_t wake_ns = deadline_ns - spin_margin_ns_;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(wake_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(wake_ns % kNsPerS);
  // A signal (SIGINT for a clean stop) interrupts the sleep; with an absolute deadline the
  // retry cannot oversleep, and the stop flag is looked at right after this tick.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  if (spin_margin_ns_ > 0) {
    while (now_ns() < deadline_ns) cpu_relax();
  }
}

}  // namespace helix::runtime
