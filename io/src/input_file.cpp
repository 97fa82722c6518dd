#include "helix/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "helix/input_error.hpp"

namespace helix::io {
namespace {

// A descriptor closed on every path out.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string unreadable_reason(const std::string& path) {
  if (path.empty()) return "no file name given";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return "no such file";
    return std::string("cannot open: ") + std::strerror(errno);
  }
  if (S_ISDIR(st.st_mode)) return "is a directory, not a file";
  const Descriptor d{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK)};
  if (d.fd < 0) return std::string("cannot open: ") + std::strerror(errno);
  return "";
}

void require_readable_file(const std::string& path, const std::string& field) {
  if (std::string reason = unreadable_reason(path); !reason.empty()) throw InputError(path, 0, field, reason);
}

std::string read_text_file(const std::string& path, size_t max_bytes, const std::string& what) {
  require_readable_file(path);
  const Descriptor d{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (d.fd < 0) throw InputError(path, 0, "", std::string("cannot open: ") + std::strerror(errno));
  const auto too_large = [&](const std::string& size) {
    throw InputError(path, 0, "",
                     "is " + size + " bytes; " + what + " may have at most " + std::to_string(max_bytes));
  };
  struct stat st {};
  if (::fstat(d.fd, &st) == 0 && S_ISREG(st.st_mode) && static_cast<size_t>(st.st_size) > max_bytes) {
    too_large(std::to_string(st.st_size));
  }
  // Read with the cap applied to what arrives, too: a pipe or a file growing meanwhile has no
  // trustworthy size.
  std::string content;
  char buffer[1 << 14];
  while (true) {
    const ssize_t n = ::read(d.fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, 0, "", std::string("cannot read: ") + std::strerror(errno));
    }
    if (n == 0) break;
    if (content.size() + static_cast<size_t>(n) > max_bytes) too_large("more than " + std::to_string(max_bytes));
    content.append(buffer, static_cast<size_t>(n));
  }
  return content;
}

}  // namespace helix::io
