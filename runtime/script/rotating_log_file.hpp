// The file behind helixd's steady-clock --log: blocks of whole rows appended with write(2),
// so the file always ends at a row boundary (after a SIGKILL too, unless inside the write call
// itself); rotated by size; faulted, not silently short, by a failed write.
//
// - A block that cannot be written in full (a full disk, a file size limit) is cut back off
//   the file (ftruncate to the last whole row), the writer is faulted and takes no more rows;
//   error(), rows_written() and rows_lost() say what happened.
// - Rotation: when a block would take the file beyond max_bytes, the file is renamed to
//   PATH.1 (replacing an older PATH.1) and a new PATH starts with the header: at most about
//   2 x max_bytes on disk. max_bytes 0: never rotate.
//
// One thread at a time (AsyncCsvLog's logging thread); it does I/O, never on the loop thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace helix::runtime {

class RotatingLogFile {
 public:
  // Creates (or truncates) path and writes the header; InputError(path) when it cannot, and when
  // path is a symbolic link (dangling or not: the link is never followed).
  RotatingLogFile(std::string path, std::string header, uint64_t max_bytes);
  ~RotatingLogFile();
  RotatingLogFile(const RotatingLogFile&) = delete;
  RotatingLogFile& operator=(const RotatingLogFile&) = delete;

  // Appends `size` bytes holding `rows` whole rows. False when faulted (now or before): the
  // rows are counted as lost.
  bool write_rows(const char* data, size_t size, uint64_t rows);

  bool faulted() const { return error_ != 0; }
  int error() const { return error_; }                  // errno of the failure; 0: none
  const std::string& failed_step() const { return failed_step_; }  // "write", "rotate", ...
  uint64_t rows_written() const { return rows_written_; }  // in all files, since the start
  uint64_t rows_lost() const { return rows_lost_; }
  uint64_t rotations() const { return rotations_; }
  const std::string& path() const { return path_; }
  std::string rotated_path() const { return path_ + ".1"; }

 private:
  bool open_new();  // creates or truncates path_ and writes the header
  bool write_all(const char* data, size_t size);
  void fault(const char* step, int error);

  std::string path_;
  std::string header_;
  uint64_t max_bytes_;
  int fd_ = -1;
  uint64_t file_bytes_ = 0;  // bytes in the current file (all whole rows)
  uint64_t rows_written_ = 0;
  uint64_t rows_lost_ = 0;
  uint64_t rotations_ = 0;
  int error_ = 0;
  std::string failed_step_;
};

}  // namespace helix::runtime
