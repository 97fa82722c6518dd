#include "helix/calibration/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "helix/input_error.hpp"

namespace helix::calibration {

void write_file_atomically(const std::string& path, const std::string& content, FileAccess access) {
  std::string pattern = path + ".tmp-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw InputError(path, 0, "", std::string("cannot create a temporary file: ") + std::strerror(errno));
  const std::string temp(name.data());
  auto fail = [&](const char* what) {
    const int saved = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw InputError(path, 0, "", std::string(what) + ": " + std::strerror(saved));
  };
  size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot flush");
  // mkstemp creates the file 0600; a shared output file gets the usual permissions.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  const mode_t mode = access == FileAccess::kOwnerOnly ? 0600 : (0666 & ~mask);
  if (::fchmod(fd, mode) != 0) fail("cannot set permissions");
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    throw InputError(path, 0, "", std::string("cannot close: ") + std::strerror(saved));
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    throw InputError(path, 0, "",
                     std::string("cannot rename the temporary file into place: ") + std::strerror(saved));
  }
}

}  // namespace helix::calibration
