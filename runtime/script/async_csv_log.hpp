// The per-tick CSV log of steady-clock runs (helixd --log): the loop thread copies each tick's
// record into a lock-free single-producer/single-consumer queue of fixed capacity
// (boost::lockfree::spsc_queue, as the DDS bridge uses) and a logging thread writes the rows
// with CsvLog (same columns as the --sim-time log). When the queue is full the loop drops the
// record and counts it (dropped_records(); the loop statistics carry it), it never waits.
//
// Threads: on_tick() from the loop thread only (real-time safe: a copy into the queue, no
// allocation, no lock, no I/O); start() and the destructor from the owning thread. The
// writer sleeps kPollInterval when the queue is empty: at 1 kHz that is ~5 rows a wake-up.
#pragma once

#include <boost/lockfree/spsc_queue.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "daemon/daemon.hpp"
#include "script/csv_log.hpp"

namespace helix::runtime {

class AsyncCsvLog final : public TickObserver {
 public:
  static constexpr size_t kCapacity = 4096;  // ~4 s of ticks at 1 kHz while the disk stalls
  static constexpr std::chrono::milliseconds kPollInterval{5};

  // Opens the file and writes the header (throws InputError when it cannot); rows queue up
  // until start().
  AsyncCsvLog(const std::string& file, int joint_count);
  ~AsyncCsvLog() override;  // writes what is queued, then closes
  AsyncCsvLog(const AsyncCsvLog&) = delete;
  AsyncCsvLog& operator=(const AsyncCsvLog&) = delete;

  void start();  // starts the logging thread (once)

  void on_tick(const TickRecord& record) override;
  uint64_t dropped_records() const override { return dropped_.load(std::memory_order_relaxed); }
  uint64_t written_records() const { return written_.load(std::memory_order_relaxed); }

 private:
  void run();
  void drain();

  CsvLog csv_;
  boost::lockfree::spsc_queue<TickRecord, boost::lockfree::capacity<kCapacity>> queue_;
  std::atomic<uint64_t> dropped_{0};  // written by the loop thread only
  std::atomic<uint64_t> written_{0};  // written by the logging thread only
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace helix::runtime
