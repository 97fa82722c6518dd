#include "script/async_csv_log.hpp"

namespace helix::runtime {

AsyncCsvLog::AsyncCsvLog(const std::string& file, int joint_count) : csv_(file, joint_count) {}

AsyncCsvLog::~AsyncCsvLog() {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
  drain();  // never started, or rows pushed after the thread's last look
}

void AsyncCsvLog::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void AsyncCsvLog::on_tick(const TickRecord& record) {
  if (!queue_.push(record)) dropped_.fetch_add(1, std::memory_order_relaxed);
}

void AsyncCsvLog::run() {
  while (!stop_.load(std::memory_order_relaxed)) {
    drain();
    std::this_thread::sleep_for(kPollInterval);
  }
  drain();
}

void AsyncCsvLog::drain() {
  uint64_t n = 0;
  queue_.consume_all([this, &n](const TickRecord& r) {
    csv_.on_tick(r);
    ++n;
  });
  if (n > 0) written_.fetch_add(n, std::memory_order_relaxed);
}

}  // namespace helix::runtime
