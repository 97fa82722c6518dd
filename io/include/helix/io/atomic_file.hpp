// Whole-file writes that either complete or leave nothing behind (calibration outputs, the
// --sim-time log, traces): written under a temporary name beside the destination, flushed to
// disk, then renamed over it, so a reader sees the old file or the complete new one.
//
// The destination is never a symbolic link (renaming would replace the link, not write where it
// points: refused), never a directory, and a file it replaces keeps its permission bits.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace helix::io {

class AtomicFile {
 public:
  // Checks the destination and creates "path.tmp-XXXXXX" beside it; InputError(path) when the
  // destination is a symbolic link or a directory, or the temporary cannot be created.
  explicit AtomicFile(std::string path);
  ~AtomicFile();  // without commit(): the temporary is removed, the destination untouched
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Writes all of data (short writes and EINTR retried). False on failure, errno kept; the
  // first failure is remembered and makes commit() throw.
  bool write(const char* data, size_t size);
  int error() const { return error_; }  // errno of the first failed write; 0: none

  // fsync, permissions (the replaced file's, else 0666 minus the umask), rename into place.
  // InputError(path) naming the step that failed (a failed write() included); the temporary
  // is removed then.
  void commit();

  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const std::string& what, int error);

  std::string path_;
  std::string temp_;
  int fd_ = -1;
  int error_ = 0;
  bool replaces_ = false;  // a regular file exists at path_: its mode is kept
  mode_t mode_ = 0;
};

// write the whole of content to path through an AtomicFile.
void write_file_atomically(const std::string& path, const std::string& content);

// InputError(out, 0, field) when `out` names the same file as one of `inputs` (the same inode:
// also through another path, a hard link or a symbolic link), so an output never replaces what
// it was computed from.
void refuse_to_replace_inputs(const std::string& out, const std::vector<std::string>& inputs,
                              const std::string& field);

}  // namespace helix::io
