// io::read_text_file and io::require_readable_file: what a file that cannot be read is told,
// and that a named pipe is refused at once instead of being opened: a check that opens and
// closes a pipe pairs with its writer and loses what it writes, and a later open waits for a
// writer forever.
#include "helix/io/input_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>

#include "helix/input_error.hpp"
#include "temp_file.hpp"

namespace helix::io {
namespace {

std::string refusal(const std::string& path) {
  try {
    read_text_file(path, 1000, "a test file");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(InputFile, APipeIsRefusedWithoutBeingOpened) {
  const testing::TempDir dir("helix-input-file");
  const std::string fifo = dir.file("trajectory.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(refusal(fifo), fifo + ": is a pipe, not a regular file (write it to a file first)");
  EXPECT_EQ(unreadable_reason(fifo), "is a pipe, not a regular file (write it to a file first)");
  // Never opened: a writer that opens without blocking still finds no reader (ENXIO).
  const int writer = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
  EXPECT_EQ(writer, -1);
  EXPECT_EQ(errno, ENXIO);
  if (writer >= 0) ::close(writer);
}

TEST(InputFile, EachProblemNamedInWords) {
  const testing::TempDir dir("helix-input-file");
  EXPECT_EQ(refusal(dir.file("missing.csv")), dir.file("missing.csv") + ": no such file");
  EXPECT_EQ(refusal(dir.path().string()), dir.path().string() + ": is a directory, not a file");
  EXPECT_EQ(refusal("/dev/null"), "/dev/null: is not a regular file (a device or a socket)");
  EXPECT_EQ(refusal(""), "<input>: no file name given");
  const std::string big = dir.write("big.csv", std::string(1001, 'x'));
  EXPECT_EQ(refusal(big), big + ": is 1001 bytes; a test file may have at most 1000");
  const std::string fits = dir.write("fits.csv", std::string(1000, 'x'));
  EXPECT_EQ(read_text_file(fits, 1000, "a test file"), std::string(1000, 'x'));
}

}  // namespace
}  // namespace helix::io
