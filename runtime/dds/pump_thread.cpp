#include "dds/pump_thread.hpp"

#include <cerrno>
#include <ctime>

namespace helix::dds {

PumpThread::PumpThread(std::function<void()> pump, std::chrono::microseconds period)
    : pump_(std::move(pump)), period_(period) {
  sem_init(&wake_, 0, 0);
  thread_ = std::thread([this] { run(); });
}

PumpThread::~PumpThread() {
  stop();
  sem_destroy(&wake_);
}

void PumpThread::wake() noexcept {
  // acq_rel: the caller's hand-over happens before this add, and the pump thread's read of the
  // count (acquire) then sees the hand-over. Only the add that finds 0 has to post: a non-zero
  // count means the thread has not yet reset it, and it re-pumps when the reset fails.
  if (wakes_.fetch_add(1, std::memory_order_acq_rel) != 0) return;
  posts_.fetch_add(1, std::memory_order_relaxed);
  sem_post(&wake_);
}

void PumpThread::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  sem_post(&wake_);
  thread_.join();
}

void PumpThread::pump_until_no_new_wakes() {
  uint32_t seen = wakes_.load(std::memory_order_acquire);
  for (;;) {
    pump_();
    // Unchanged since we looked: everything woken for was handed over before that look, so
    // this pump served it; the next wake finds 0 and posts. Changed: a wake came while we
    // pumped and did not post; `seen` now holds the new count, and we pump again.
    if (wakes_.compare_exchange_strong(seen, 0, std::memory_order_acq_rel,
                                       std::memory_order_acquire)) {
      return;
    }
  }
}

void PumpThread::run() {
  while (!stop_.load(std::memory_order_acquire)) {
    timespec deadline{};
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    const long period_ns = static_cast<long>(period_.count()) * 1000L;
    deadline.tv_nsec += period_ns % 1000000000L;
    deadline.tv_sec += period_ns / 1000000000L + deadline.tv_nsec / 1000000000L;
    deadline.tv_nsec %= 1000000000L;
    while (sem_clockwait(&wake_, CLOCK_MONOTONIC, &deadline) != 0 && errno == EINTR) {
    }
    // A post whose wake we serve below (its count is still in wakes_): one pump serves it too.
    while (sem_trywait(&wake_) == 0) {
    }
    pump_until_no_new_wakes();
  }
  pump_();  // flush what the producers handed over last
}

}  // namespace helix::dds
