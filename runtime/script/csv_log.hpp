// The per-tick CSV log of --sim-time runs: a header, then one row per tick with
//   tick,time_s,state,request,q1..qN,qcmd1..qcmdN
// (measured, then commanded joint positions in rad). Fixed formatting (%.9f) and no wall-clock
// time, so the same script gives the same bytes on every run. Written on the loop thread: fine
// on simulated time only (a real-time run would hand rows to another thread).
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
