// libFuzzer target: the robot model loader (config/panda.yaml's format). Every input is either
// a model or an InputError; anything else (another exception, a crash, a sanitizer report, a
// hang, unbounded memory) is a finding.
#include <cstdint>

#include "fuzz_input_file.hpp"
#include "helix/input_error.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/model/robot_model_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = helix::fuzz::write_input("model.yaml", data, size);
  try {
    const helix::RobotDescription robot = helix::config::load_robot_model(path);
    // A model that loads must also build (its tools, its factored chain) or refuse cleanly.
    if (robot.joints.size() == 7) (void)helix::make_arm_model<7>(robot, robot.default_tool);
    if (robot.joints.size() == 6) (void)helix::make_arm_model<6>(robot, robot.default_tool);
  } catch (const helix::InputError&) {
  }
  return 0;
}
