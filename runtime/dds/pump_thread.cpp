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

void PumpThread::wake() noexcept { sem_post(&wake_); }

void PumpThread::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  sem_post(&wake_);
  thread_.join();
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
    // Many wakes may have piled up while we pumped: one pump serves them all.
    while (sem_trywait(&wake_) == 0) {
    }
    pump_();
  }
  pump_();  // flush what the producers handed over last
}

}  // namespace helix::dds
