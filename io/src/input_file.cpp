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

// Why a file of this type is not read: a directory, or anything but a regular file. A pipe is
// refused rather than read: opening it to check it (and closing it) would pair with its writer
// and throw the writer's data away, and a second open would wait for a writer forever.
std::string type_reason(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "is a directory, not a file";
  if (S_ISFIFO(st.st_mode)) return "is a pipe, not a regular file (write it to a file first)";
  if (!S_ISREG(st.st_mode)) return "is not a regular file (a device or a socket)";
  return "";
}

}  // namespace

std::string unreadable_reason(const std::string& path) {
  if (path.empty()) return "no file name given";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return "no such file";
    return std::string("cannot open: ") + std::strerror(errno);
  }
  if (std::string reason = type_reason(st); !reason.empty()) return reason;
  const Descriptor d{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK)};
  if (d.fd < 0) return std::string("cannot open: ") + std::strerror(errno);
  return "";
}

void require_readable_file(const std::string& path, const std::string& field) {
  if (std::string reason = unreadable_reason(path); !reason.empty()) throw InputError(path, 0, field, reason);
}

std::string read_text_file(const std::string& path, size_t max_bytes, const std::string& what) {
  if (path.empty()) throw InputError(path, 0, "", "no file name given");
  struct stat named {};
  if (::stat(path.c_str(), &named) == 0) {
    // Refused before any open: opening a pipe would pair with its writer.
    if (std::string reason = type_reason(named); !reason.empty()) throw InputError(path, 0, "", reason);
  }
  // One descriptor checked and read, so the file read is the file checked. O_NONBLOCK: a pipe
  // named here must not block the open (it is refused below).
  const Descriptor d{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK)};
  if (d.fd < 0) {
    throw InputError(path, 0, "", errno == ENOENT ? std::string("no such file") : std::string("cannot open: ") + std::strerror(errno));
  }
  const auto too_large = [&](const std::string& size) {
    throw InputError(path, 0, "",
                     "is " + size + " bytes; " + what + " may have at most " + std::to_string(max_bytes));
  };
  struct stat st {};
  if (::fstat(d.fd, &st) != 0) throw InputError(path, 0, "", std::string("cannot stat: ") + std::strerror(errno));
  if (std::string reason = type_reason(st); !reason.empty()) throw InputError(path, 0, "", reason);
  if (static_cast<size_t>(st.st_size) > max_bytes) too_large(std::to_string(st.st_size));
  // Read with the cap applied to what arrives, too: a file growing meanwhile has no trustworthy
  // size.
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
