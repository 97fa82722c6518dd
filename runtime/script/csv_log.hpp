// The per-tick CSV log: a header, then one row per tick with
//   tick,time_s,state,request,q1..qN,qcmd1..qcmdN,wakeup_us,compute_us
// (measured, then commanded joint positions in rad; the tick's wake-up latency and compute
// time, both 0 on the simulated clock). Fixed formatting (%.9f) and no wall-clock time, so the
// same script gives the same bytes on every run.
//
// CsvFormat turns a record into its row; CsvLog is the --sim-time log, written on the calling
// thread and atomically: rows go to a temporary file beside the destination, and commit()
// renames it into place, so a run that fails to write (a full disk) leaves no partial file,
// nor replaces an earlier one. Steady-clock runs hand rows to AsyncCsvLog's thread instead.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "loop/tick_observer.hpp"

namespace helix::io {
class AtomicFile;
}

namespace helix::runtime {

class CsvFormat {
 public:
  // The longest row: 16 joint values of up to 320 characters each ("%.9f" of 1.8e308) and the
  // rest; rows are never cut.
  static constexpr size_t kMaxRowBytes = 8192;

  explicit CsvFormat(int joint_count) : joint_count_(joint_count) {}

  std::string header() const;  // with its newline
  // Writes the row, newline included, to out (kMaxRowBytes of room); returns its length.
  // Allocation-free.
  size_t row(const TickRecord& record, char* out) const;

 private:
  int joint_count_;
};

class CsvLog final : public TickObserver {
 public:
  // Creates the temporary file and writes the header; InputError(file) when it cannot (file is
  // a directory, a symbolic link, in a missing folder, ...).
  CsvLog(const std::string& file, int joint_count);
  ~CsvLog() override;  // without commit(): the temporary is removed
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  void on_tick(const TickRecord& record) override;

  // Writes what is buffered, flushes to disk and renames the file into place. Throws
  // InputError(file) when any write failed (the message says why and how many rows), and the
  // file is then not written at all.
  void commit();

  uint64_t rows() const { return rows_; }

 private:
  void write_block();

  CsvFormat format_;
  std::string path_;
  std::unique_ptr<io::AtomicFile> file_;  // null once committed or failed
  uint64_t rows_ = 0;
  size_t used_ = 0;
  char block_[1 << 16];  // whole rows, written when the next might not fit
};

}  // namespace helix::runtime
