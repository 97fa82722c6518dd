// Scratch files for tests. Each TempDir is a folder of its own under the system temp folder
// (TMPDIR), named by a tag, the process id and a count within the process, and removed with
// everything in it when the object goes. CTest runs test binaries in parallel, and several build
// trees may run the same test at once: a fixed name would let them overwrite each other's files.
#pragma once

#include <filesystem>
#include <string>

namespace helix::testing {

class TempDir {
 public:
  // `tag` starts the folder's name, so that a folder left by a crashed test says whose it is.
  explicit TempDir(const std::string& tag);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // The path of `name` in the folder; the file is not created.
  std::string file(const std::string& name) const;

  // Writes `text` to `name` in the folder (replacing what was there); returns its path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

// One file in a TempDir of its own; write() replaces its contents.
class TempFile {
 public:
  explicit TempFile(const std::string& name) : dir_("helix-" + name), name_(name), path_(dir_.file(name)) {}

  const std::string& path() const { return path_; }
  void write(const std::string& text) const { dir_.write(name_, text); }

 private:
  TempDir dir_;
  std::string name_;
  std::string path_;
};

}  // namespace helix::testing
