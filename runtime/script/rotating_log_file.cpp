#include "script/rotating_log_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "helix/input_error.hpp"

namespace helix::runtime {

RotatingLogFile::RotatingLogFile(std::string path, std::string header, uint64_t max_bytes)
    : path_(std::move(path)), header_(std::move(header)), max_bytes_(max_bytes) {
  if (!open_new()) {
    if (error_ == ELOOP) {
      // O_NOFOLLOW's refusal: writing through a link would truncate whatever it points at.
      throw InputError(path_, 0, "", "is a symbolic link; not replaced (give the path of the file itself)");
    }
    throw InputError(path_, 0, "", "cannot " + failed_step_ + " the log file: " + std::strerror(error_));
  }
}

RotatingLogFile::~RotatingLogFile() {
  if (fd_ >= 0) ::close(fd_);
}

void RotatingLogFile::fault(const char* step, int error) {
  if (error_ != 0) return;  // the first failure is the one to report
  error_ = error;
  failed_step_ = step;
}

bool RotatingLogFile::open_new() {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd_ < 0) {
    fault("open", errno);
    return false;
  }
  file_bytes_ = 0;
  if (!write_all(header_.data(), header_.size())) return false;
  file_bytes_ = header_.size();
  return true;
}

bool RotatingLogFile::write_all(const char* data, size_t size) {
  size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd_, data + written, size - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      // Take the partial block back off, so the file still ends with a whole row.
      if (written > 0 && ::ftruncate(fd_, static_cast<off_t>(file_bytes_)) == 0) {
        ::lseek(fd_, static_cast<off_t>(file_bytes_), SEEK_SET);
      }
      fault("write", saved);
      return false;
    }
    written += static_cast<size_t>(n);
  }
  return true;
}

bool RotatingLogFile::write_rows(const char* data, size_t size, uint64_t rows) {
  if (error_ == 0 && max_bytes_ > 0 && file_bytes_ > header_.size() && file_bytes_ + size > max_bytes_) {
    ::close(fd_);
    fd_ = -1;
    if (std::rename(path_.c_str(), rotated_path().c_str()) != 0) {
      fault("rotate", errno);
    } else if (open_new()) {
      ++rotations_;
    }
  }
  if (error_ != 0 || !write_all(data, size)) {
    rows_lost_ += rows;
    return false;
  }
  file_bytes_ += size;
  rows_written_ += rows;
  return true;
}

}  // namespace helix::runtime
