#include "helix/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "helix/input_error.hpp"

namespace helix::io {

AtomicFile::AtomicFile(std::string path, FileAccess access) : path_(std::move(path)), access_(access) {
  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode)) {
      throw InputError(path_, 0, "", "is a symbolic link; not replaced (give the path of the file itself)");
    }
    if (S_ISDIR(st.st_mode)) throw InputError(path_, 0, "", "is a directory, not a file");
    replaces_ = S_ISREG(st.st_mode);
    mode_ = st.st_mode & 07777;
  }
  std::string pattern = path_ + ".tmp-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  fd_ = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd_ < 0) {
    throw InputError(path_, 0, "", std::string("cannot create a temporary file beside it: ") + std::strerror(errno));
  }
  temp_.assign(name.data());
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(temp_.c_str());
  }
}

bool AtomicFile::write(const char* data, size_t size) {
  if (fd_ < 0 || error_ != 0) {
    errno = error_ != 0 ? error_ : EBADF;
    return false;
  }
  size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd_, data + written, size - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      error_ = errno;
      return false;
    }
    written += static_cast<size_t>(n);
  }
  return true;
}

void AtomicFile::fail(const std::string& what, int error) {
  ::close(fd_);
  ::unlink(temp_.c_str());
  fd_ = -1;
  throw InputError(path_, 0, "", what + ": " + std::strerror(error));
}

void AtomicFile::commit() {
  if (fd_ < 0) throw InputError(path_, 0, "", "already written");
  if (error_ != 0) fail("cannot write", error_);
  if (::fsync(fd_) != 0) fail("cannot flush to disk", errno);
  // mkstemp creates the file 0600: an owner-only file stays so; a new shared file gets the usual
  // 0666 minus the umask, a replaced one keeps its own bits (a private 0600 file stays private).
  mode_t mode = access_ == FileAccess::kOwnerOnly ? mode_t{0600} : mode_;
  if (access_ == FileAccess::kShared && !replaces_) {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  if (::fchmod(fd_, mode) != 0) fail("cannot set permissions", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(temp_.c_str());
    throw InputError(path_, 0, "", std::string("cannot close: ") + std::strerror(saved));
  }
  // The destination may have become a link since the check; rename would replace the link.
  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    ::unlink(temp_.c_str());
    throw InputError(path_, 0, "", "is a symbolic link; not replaced (give the path of the file itself)");
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temp_.c_str());
    throw InputError(path_, 0, "", std::string("cannot rename the temporary file into place: ") + std::strerror(saved));
  }
}

void write_file_atomically(const std::string& path, const std::string& content, FileAccess access) {
  AtomicFile file(path, access);
  file.write(content.data(), content.size());
  file.commit();
}

void refuse_to_replace_inputs(const std::string& out, const std::vector<std::string>& inputs,
                              const std::string& field) {
  struct stat o {};
  if (::stat(out.c_str(), &o) != 0) return;  // a new file replaces nothing
  for (const std::string& in : inputs) {
    struct stat i {};
    if (::stat(in.c_str(), &i) == 0 && i.st_dev == o.st_dev && i.st_ino == o.st_ino) {
      throw InputError(out, 0, field, "is the input file " + in + "; refusing to overwrite it");
    }
  }
}

}  // namespace helix::io
