// Checked reading of YAML files: every failure is an InputError naming the file, the line and
// the full key path (e.g. "joints[3].omega"). Shared by the robot model and helixd.yaml
// loaders, the script reader and the keystore.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "helix/input_error.hpp"

namespace helix::config {

// A YAML node together with where it came from, so errors can say where.
class YamlField {
 public:
  YamlField(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  // The largest file load_file takes unless told otherwise: every helix YAML file is a few KB.
  static constexpr size_t kDefaultMaxBytes = 256 * 1024;

  // Parses a whole file; syntax errors become InputError with the parser's line. Refused before
  // parsing: a path that cannot be read (named: missing, a directory, ...), a file larger than
  // max_bytes (`what` names it in the message, "a robot model"), flow collections nested
  // deeper than kMaxFlowDepth. Refused after: a key given twice in one mapping (both lines
  // named: YAML's "first wins" would silently ignore the second), more than one document.
  static YamlField load_file(const std::string& file, size_t max_bytes = kDefaultMaxBytes,
                             const std::string& what = "a YAML file");
  static constexpr int kMaxFlowDepth = 64;

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  int line() const;  // 1-based line of this node (0 if unknown)

  bool has(const std::string& key) const;
  YamlField operator[](const std::string& key) const;  // required key: throws if missing
  YamlField at(size_t index) const;                    // sequence element
  size_t size() const;                                 // sequence length (throws if not a list)

  double as_double() const;
  double as_positive_double() const;
  int as_int() const;
  bool as_bool() const;
  std::string as_string() const;
  std::vector<double> as_doubles(size_t expected_count) const;  // exactly that many numbers
  std::vector<std::string> keys() const;                        // mapping keys, in file order

  // Throws unless this mapping has only keys from the allowed list: a misspelt key is an
  // error, not a silently ignored setting.
  void expect_only_keys(const std::vector<std::string>& allowed) const;

  [[noreturn]] void fail(const std::string& problem) const;

 private:
  std::string child_path(const std::string& key) const;
  std::string key_text(const YAML::Node& key) const;  // a scalar key, else InputError

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace helix::config
