#include "script/csv_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "controller/request_validation.hpp"
#include "helix/input_error.hpp"
#include "helix/io/atomic_file.hpp"

namespace helix::runtime {
namespace {

// snprintf into what is left of out; a field too long for the room is cut (never past it).
size_t append(char* out, size_t used, size_t capacity, const char* format, auto... values) {
  if (used >= capacity) return used;
  const int n = std::snprintf(out + used, capacity - used, format, values...);
  if (n < 0) return used;
  return std::min(capacity - 1, used + static_cast<size_t>(n));
}

}  // namespace

std::string CsvFormat::header() const {
  std::string out = "tick,time_s,state,request";
  for (int i = 1; i <= joint_count_; ++i) out += ",q" + std::to_string(i);
  for (int i = 1; i <= joint_count_; ++i) out += ",qcmd" + std::to_string(i);
  return out + ",wakeup_us,compute_us\n";
}

size_t CsvFormat::row(const TickRecord& r, char* out) const {
  constexpr size_t cap = kMaxRowBytes - 1;  // room kept for the newline
  size_t n = append(out, 0, cap, "%llu,%.6f,%s,%u", static_cast<unsigned long long>(r.tick), r.time_s,
                    to_string(r.state), static_cast<unsigned>(r.active_request_id));
  // "+ 0.0" turns -0.0 into 0.0, so a sign bit never makes two equal runs differ.
  for (int i = 0; i < joint_count_; ++i) n = append(out, n, cap, ",%.9f", r.q[static_cast<size_t>(i)] + 0.0);
  for (int i = 0; i < joint_count_; ++i) n = append(out, n, cap, ",%.9f", r.q_cmd[static_cast<size_t>(i)] + 0.0);
  n = append(out, n, cap, ",%.3f,%.3f", static_cast<double>(r.wakeup_latency_ns) * 1e-3,
             static_cast<double>(r.compute_ns) * 1e-3);
  out[n++] = '\n';
  return n;
}

CsvLog::CsvLog(const std::string& file, int joint_count)
    : format_(joint_count), path_(file), file_(std::make_unique<io::AtomicFile>(file)) {
  const std::string header = format_.header();
  std::memcpy(block_, header.data(), header.size());
  used_ = header.size();
}

CsvLog::~CsvLog() = default;

void CsvLog::write_block() {
  // A failed write is remembered by the file and reported by commit(); later rows are counted
  // and dropped.
  if (used_ > 0 && file_) file_->write(block_, used_);
  used_ = 0;
}

void CsvLog::on_tick(const TickRecord& record) {
  if (sizeof block_ - used_ < CsvFormat::kMaxRowBytes) write_block();
  used_ += format_.row(record, block_ + used_);
  ++rows_;
}

void CsvLog::commit() {
  if (!file_) throw InputError(path_, 0, "", "the log was already committed or has failed");
  write_block();
  if (const int error = file_->error(); error != 0) {
    file_.reset();  // removes the temporary now, not at destruction
    throw InputError(path_, 0, "",
                     std::string("cannot write the log: ") + std::strerror(error) + " (" + std::to_string(rows_) +
                         " rows; the file is not written)");
  }
  std::unique_ptr<io::AtomicFile> file = std::move(file_);
  file->commit();
}

}  // namespace helix::runtime
