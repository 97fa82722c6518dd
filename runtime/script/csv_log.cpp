#include "script/csv_log.hpp"

#include "controller/request_validation.hpp"
#include "helix/input_error.hpp"

namespace helix::runtime {

CsvLog::CsvLog(const std::string& file, int joint_count) : joint_count_(joint_count) {
  out_ = std::fopen(file.c_str(), "w");
  if (out_ == nullptr) throw InputError(file, 0, "", "cannot open the log file for writing");
  std::setvbuf(out_, buffer_, _IOFBF, sizeof buffer_);
  std::fputs("tick,time_s,state,request", out_);
  for (int i = 1; i <= joint_count_; ++i) std::fprintf(out_, ",q%d", i);
  for (int i = 1; i <= joint_count_; ++i) std::fprintf(out_, ",qcmd%d", i);
  std::fputs(",wakeup_us,compute_us\n", out_);
}

CsvLog::~CsvLog() { std::fclose(out_); }

void CsvLog::on_tick(const TickRecord& r) {
  std::fprintf(out_, "%llu,%.6f,%s,%u", static_cast<unsigned long long>(r.tick), r.time_s, to_string(r.state),
               static_cast<unsigned>(r.active_request_id));
  // "+ 0.0" turns -0.0 into 0.0, so a sign bit never makes two equal runs differ.
  for (int i = 0; i < joint_count_; ++i) std::fprintf(out_, ",%.9f", r.q[static_cast<size_t>(i)] + 0.0);
  for (int i = 0; i < joint_count_; ++i) std::fprintf(out_, ",%.9f", r.q_cmd[static_cast<size_t>(i)] + 0.0);
  std::fprintf(out_, ",%.3f,%.3f\n", static_cast<double>(r.wakeup_latency_ns) * 1e-3,
               static_cast<double>(r.compute_ns) * 1e-3);
}

}  // namespace helix::runtime
