#include "script/async_csv_log.hpp"

#include <cstring>

namespace helix::runtime {

AsyncCsvLog::AsyncCsvLog(const std::string& file, int joint_count, uint64_t max_file_bytes)
    : format_(joint_count), file_(file, format_.header(), max_file_bytes) {}

AsyncCsvLog::~AsyncCsvLog() { stop(); }

void AsyncCsvLog::stop() {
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

namespace {

std::string failure_of(const RotatingLogFile& file) {
  return "cannot " + file.failed_step() + " " + file.path() + ": " + std::strerror(file.error()) + " after " +
         std::to_string(file.rows_written()) + " rows";
}

}  // namespace

std::string AsyncCsvLog::fault_description() const {
  if (!file_.faulted()) return "";
  return failure_of(file_) + "; " + std::to_string(file_.rows_lost()) + " rows not written";
}

void AsyncCsvLog::flush_block() {
  if (rows_in_block_ == 0) return;
  const bool was_faulted = file_.faulted();
  if (file_.write_rows(block_, used_, rows_in_block_)) {
    written_.fetch_add(rows_in_block_, std::memory_order_relaxed);
  } else {
    lost_.fetch_add(rows_in_block_, std::memory_order_relaxed);
    if (!was_faulted) {
      faulted_.store(true, std::memory_order_release);
      if (on_fault_) on_fault_(failure_of(file_) + "; logging stopped, the loop runs on");
    }
  }
  used_ = 0;
  rows_in_block_ = 0;
}

void AsyncCsvLog::drain() {
  queue_.consume_all([this](const TickRecord& r) {
    if (sizeof block_ - used_ < CsvFormat::kMaxRowBytes) flush_block();
    used_ += format_.row(r, block_ + used_);
    ++rows_in_block_;
  });
  flush_block();
}

}  // namespace helix::runtime
