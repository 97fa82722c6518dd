// The per-tick CSV log: a header, then one row per tick with
//   tick,time_s,state,request,q1..qN,qcmd1..qcmdN,wakeup_us,compute_us
// (measured, then commanded joint positions in rad; the tick's wake-up latency and compute
// time, both 0 on the simulated clock). Fixed formatting (%.9f) and no wall-clock time, so the
// same script gives the same bytes on every run. on_tick() writes on the calling thread: used
// directly on simulated time only; steady-clock runs hand rows to AsyncCsvLog's thread.
#pragma once

#include <cstdio>
#include <string>

#include "daemon/daemon.hpp"

namespace helix::runtime {

class CsvLog final : public TickObserver {
 public:
  CsvLog(const std::string& file, int joint_count);  // throws InputError when it cannot open
  ~CsvLog() override;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  void on_tick(const TickRecord& record) override;

 private:
  std::FILE* out_;
  int joint_count_;
  char buffer_[1 << 16];  // stdio buffer of our own: writing a row never allocates
};

}  // namespace helix::runtime
