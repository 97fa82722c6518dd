// The per-tick CSV log of steady-clock runs (helixd --log): the loop thread copies each tick's
// record into a lock-free single-producer/single-consumer queue of fixed capacity
// (boost::lockfree::spsc_queue, as the DDS bridge uses) and a logging thread formats the rows
// (CsvFormat: the columns of the --sim-time log) and appends them to a RotatingLogFile: whole
// rows only, rotated by size. When the queue is full the loop drops the record and counts it;
// it never waits.
//
// A failed write faults the logging: the file is cut back to its last whole row, later rows
// are counted as lost, on_fault (when set) is told once, from the logging thread; the loop
// runs on. dropped_records() counts both kinds of rows that never reached the file (the loop
// statistics carry it); queue_dropped() and write_lost() tell them apart.
//
// Threads: on_tick() and dropped_records() from the loop thread only (real-time safe: a copy
// into the queue and atomic counters, no allocation, no lock, no I/O); start(), set_on_fault()
// and the destructor from the owning thread. The writer sleeps kPollInterval when the queue is
// empty: at 1 kHz that is ~5 rows a wake-up, written as one block.
#pragma once

#include <boost/lockfree/spsc_queue.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "loop/tick_observer.hpp"
#include "script/csv_log.hpp"
#include "script/rotating_log_file.hpp"

namespace helix::runtime {

class AsyncCsvLog final : public TickObserver {
 public:
  static constexpr size_t kCapacity = 4096;  // ~4 s of ticks at 1 kHz while the disk stalls
  static constexpr std::chrono::milliseconds kPollInterval{5};
  static constexpr uint64_t kDefaultMaxFileBytes = 100ull << 20;  // helixd --log-max-mb 100

  // Opens the file and writes the header (throws InputError when it cannot); rows queue up
  // until start(). max_file_bytes: rotate beyond this size (0: never).
  AsyncCsvLog(const std::string& file, int joint_count, uint64_t max_file_bytes = kDefaultMaxFileBytes);
  ~AsyncCsvLog() override;  // stop(), then closes
  AsyncCsvLog(const AsyncCsvLog&) = delete;
  AsyncCsvLog& operator=(const AsyncCsvLog&) = delete;

  // Called once, on the logging thread, with a one-line description of a write failure.
  void set_on_fault(std::function<void(const std::string&)> on_fault) { on_fault_ = std::move(on_fault); }
  void start();  // starts the logging thread (once)
  // Ends the logging thread and writes what is still queued; on_tick() must not be called after.
  void stop();

  void on_tick(const TickRecord& record) override;
  uint64_t dropped_records() const override {
    return dropped_.load(std::memory_order_relaxed) + lost_.load(std::memory_order_relaxed);
  }
  uint64_t queue_dropped() const { return dropped_.load(std::memory_order_relaxed); }
  uint64_t write_lost() const { return lost_.load(std::memory_order_relaxed); }
  uint64_t written_records() const { return written_.load(std::memory_order_relaxed); }

  bool faulted() const { return faulted_.load(std::memory_order_acquire); }  // any thread
  // After stop(), from the owning thread: what went wrong ("" when nothing did), rotations.
  std::string fault_description() const;
  uint64_t rotations() const { return file_.rotations(); }

 private:
  void run();
  void drain();
  void flush_block();

  CsvFormat format_;
  RotatingLogFile file_;
  boost::lockfree::spsc_queue<TickRecord, boost::lockfree::capacity<kCapacity>> queue_;
  std::atomic<uint64_t> dropped_{0};  // written by the loop thread only
  std::atomic<uint64_t> written_{0};  // written by the logging thread only
  std::atomic<uint64_t> lost_{0};     // written by the logging thread only
  std::atomic<bool> faulted_{false};
  std::atomic<bool> stop_{false};
  std::function<void(const std::string&)> on_fault_;
  // The logging thread's block of whole rows (the destructor's too, after the join).
  char block_[1 << 16];
  size_t used_ = 0;
  uint64_t rows_in_block_ = 0;
  std::thread thread_;
};

}  // namespace helix::runtime
