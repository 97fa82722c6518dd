// Whole-file writes that either complete or leave nothing behind (calibration outputs, the
// --sim-time log, traces): written under a temporary name beside the destination, flushed to
// disk, then renamed over it, so a reader sees the old file or the complete new one.
//
// The destination is never a symbolic link (renaming would replace the link, not write where it
// points: refused), never a directory, and a shared file it replaces keeps its permission bits;
// an owner-only file (a private key) is 0600 whatever it replaces.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace helix::io {

// Who may read the file once written: kShared gives a replaced file's own bits, a new file 0666
// less the umask; kOwnerOnly gives 0600 (private keys), which the file also has while it is
// being written.
enum class FileAccess { kShared, kOwnerOnly };

class AtomicFile {
 public:
  // Checks the destination and creates "path.tmp-XXXXXX" beside it; InputError(path) when the
  // destination is a symbolic link or a directory, or the temporary cannot be created.
  explicit AtomicFile(std::string path, FileAccess access = FileAccess::kShared);
  ~AtomicFile();  // without commit(): the temporary is removed, the destination untouched
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Writes all of data (short writes and EINTR retried). False on failure, errno kept; the
  // first failure is remembered and makes commit() throw.
  bool write(const char* data, size_t size);
  int error() const { return error_; }  // errno of the first failed write; 0: none

  // fsync, permissions (FileAccess), rename into place.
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
  FileAccess access_;
  bool replaces_ = false;  // a regular file exists at path_: a shared file keeps its mode
  mode_t mode_ = 0;
};

// write the whole of content to path through an AtomicFile.
void write_file_atomically(const std::string& path, const std::string& content,
                           FileAccess access = FileAccess::kShared);

// InputError(out, 0, field) when `out` names the same file as one of `inputs` (the same inode:
// also through another path, a hard link or a symbolic link), so an output never replaces what
// it was computed from.
void refuse_to_replace_inputs(const std::string& out, const std::vector<std::string>& inputs,
                              const std::string& field);

}  // namespace helix::io
