// libFuzzer target: the --sim-time script reader (config/demo-script.yaml's format), then each
// loaded request through the controller's request validation for the Panda.
#include <cstdint>

#include "controller/request_validation.hpp"
#include "fuzz_input_file.hpp"
#include "helix/input_error.hpp"
#include "helix/kinematics/reach.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "script/script.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace helix;
  static const ArmModel<7> model = make_arm_model<7>(config::load_robot_model(HELIX_SOURCE_DIR "/config/panda.yaml"), "cylinder");
  const std::string path = fuzz::write_input("script.yaml", data, size);
  try {
    const std::vector<runtime::ScriptEntry> entries = runtime::load_script(path);
    runtime::Reason reason{};
    const double reach = reach_radius_m(model);
    for (const runtime::ScriptEntry& e : entries) {
      (void)runtime::validate_request<7>(e.request, model.q_min_rad, model.q_max_rad, Vec3(0.3, 0.0, 0.5), reach, reason);
    }
  } catch (const InputError&) {
  }
  return 0;
}
