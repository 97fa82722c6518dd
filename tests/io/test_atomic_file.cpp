// io::AtomicFile: what a written file's permissions are (a shared file keeps the bits of the
// file it replaces, an owner-only file is 0600 whatever it replaces), that a symbolic link or
// a directory is never replaced, and that an uncommitted write leaves the old file as it was.
#include "helix/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "helix/input_error.hpp"
#include "temp_file.hpp"

namespace helix::io {
namespace {

namespace fs = std::filesystem;

unsigned mode_of(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(::lstat(path.c_str(), &st), 0) << path;
  return st.st_mode & 07777;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, ASharedFileKeepsTheModeOfTheFileItReplaces) {
  const testing::TempDir dir("helix-atomic-file");
  const std::string path = dir.write("private.txt", "old\n");
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  write_file_atomically(path, "new\n");
  EXPECT_EQ(read_text(path), "new\n");
  EXPECT_EQ(mode_of(path), 0600u);
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  write_file_atomically(path, "newer\n");
  EXPECT_EQ(mode_of(path), 0640u);
}

TEST(AtomicFile, ANewSharedFileGetsTheUmasksMode) {
  const testing::TempDir dir("helix-atomic-file");
  const std::string path = dir.file("new.txt");
  const mode_t mask = ::umask(022);
  write_file_atomically(path, "x\n");
  ::umask(mask);
  EXPECT_EQ(mode_of(path), 0644u);
}

TEST(AtomicFile, AnOwnerOnlyFileIs0600WhateverItReplaces) {
  const testing::TempDir dir("helix-atomic-file");
  const std::string fresh = dir.file("key.pem");
  write_file_atomically(fresh, "secret\n", FileAccess::kOwnerOnly);
  EXPECT_EQ(mode_of(fresh), 0600u);
  const std::string wide = dir.write("old-key.pem", "old\n");
  ASSERT_EQ(::chmod(wide.c_str(), 0644), 0);
  write_file_atomically(wide, "secret\n", FileAccess::kOwnerOnly);
  EXPECT_EQ(read_text(wide), "secret\n");
  EXPECT_EQ(mode_of(wide), 0600u);
}

TEST(AtomicFile, NeverReplacesASymbolicLinkOrADirectory) {
  const testing::TempDir dir("helix-atomic-file");
  const std::string target = dir.write("target.txt", "kept\n");
  const std::string link = dir.file("link.txt");
  fs::create_symlink(target, link);
  for (const FileAccess access : {FileAccess::kShared, FileAccess::kOwnerOnly}) {
    try {
      write_file_atomically(link, "replaced\n", access);
      ADD_FAILURE() << "wrote over a symbolic link";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is a symbolic link"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_text(target), "kept\n");
  const std::string sub = dir.file("sub");
  fs::create_directory(sub);
  EXPECT_THROW(write_file_atomically(sub, "x\n"), InputError);
  EXPECT_TRUE(fs::is_directory(sub));
  // Nothing but what the test made is left in the folder (no temporaries).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 3);
}

TEST(AtomicFile, WithoutCommitTheOldFileStaysAndNoTemporaryIsLeft) {
  const testing::TempDir dir("helix-atomic-file");
  const std::string path = dir.write("out.txt", "old\n");
  {
    AtomicFile file(path);
    ASSERT_TRUE(file.write("new\n", 4));
  }
  EXPECT_EQ(read_text(path), "old\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace helix::io
