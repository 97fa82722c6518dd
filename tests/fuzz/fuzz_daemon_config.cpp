// libFuzzer target: helixd.yaml. The input is the config file; it sits beside a copy of the
// Panda model, so "robot_model: panda.yaml" resolves. Loads or throws InputError, nothing else.
#include <cstdint>
#include <filesystem>

#include "config/daemon_config.hpp"
#include "fuzz_input_file.hpp"
#include "helix/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool model_copied = [] {
    std::filesystem::copy_file(HELIX_SOURCE_DIR "/config/panda.yaml", helix::fuzz::scratch_folder() / "panda.yaml",
                               std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)model_copied;
  const std::string path = helix::fuzz::write_input("helixd.yaml", data, size);
  try {
    (void)helix::config::load_daemon_config(path);
  } catch (const helix::InputError&) {
  }
  return 0;
}
