// Fixture for the robot model loader's refusals: config/panda.yaml with one piece of text
// replaced, written to a TempFile, and the error loading it gives. Header-only because it needs
// the loader (helix::config), which the test-support library does not link.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "helix/input_error.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "temp_file.hpp"

namespace helix::testing {

class PandaVariantTest : public ::testing::Test {
 protected:
  // Writes the Panda file with the first `from` replaced by `to`; returns the 1-based line of the
  // change.
  int write_variant(const std::string& from, const std::string& to) {
    std::ifstream in(HELIX_SOURCE_DIR "/config/panda.yaml");
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    file_.write(text);
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  }

  // The error the written file gives (a test failure when it loads).
  InputError load_error() const {
    try {
      config::load_robot_model(path());
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "the bad file was accepted";
    return InputError("", 0, "", "");
  }

  const std::string& path() const { return file_.path(); }

 private:
  TempFile file_{"panda-variant.yaml"};
};

}  // namespace helix::testing
