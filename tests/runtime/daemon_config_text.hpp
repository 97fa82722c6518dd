// helixd.yaml variants for the configuration tests: the shipped file (every setting given, as
// the strict reader requires) with single lines replaced, and where a key sits.
#pragma once

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "child_process.hpp"

namespace helix::testing {

// The shipped config/helixd.yaml, its robot model path made absolute.
inline std::string shipped_daemon_config_text() {
  const std::string source = HELIX_SOURCE_DIR;
  std::string text = read_text_file(source + "/config/helixd.yaml");
  const std::string model = "robot_model: panda.yaml";
  text.replace(text.find(model), model.size(), "robot_model: " + source + "/config/panda.yaml");
  return text;
}

// `text` with the first line that starts (after its indentation) with `key:` replaced by
// `replacement` (same indentation), or removed when replacement is empty.
inline std::string with_line(const std::string& key, const std::string& replacement,
                             std::string text = shipped_daemon_config_text()) {
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos, end - pos);
    const size_t indent = line.find_first_not_of(' ');
    if (indent != std::string::npos && line.compare(indent, key.size() + 1, key + ":") == 0) {
      const std::string updated = replacement.empty() ? "" : line.substr(0, indent) + replacement + "\n";
      text.replace(pos, end - pos + 1, updated);
      return text;
    }
    pos = end + 1;
  }
  ADD_FAILURE() << "no line '" << key << ":' in the shipped helixd.yaml";
  return text;
}

// 1-based line of the first line starting (after indentation) with `key:` (0: none).
inline int line_of(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t indent = line.find_first_not_of(' ');
    if (indent != std::string::npos && line.compare(indent, key.size() + 1, key + ":") == 0) return n;
  }
  return 0;
}

}  // namespace helix::testing
