// libFuzzer target: the --batch reader of `helix kin` and `helix ik` (tools/helix/cli_common):
// configurations of 7 values for kin, row-major 4x4 targets of 16 for ik; each record then goes
// where the tool sends it (FK; the IK target's rigidity check).
#include <cstdint>
#include <sstream>
#include <string>

#include "cli_common.hpp"
#include "config/robot_model_loader.hpp"
#include "helix/input_error.hpp"
#include "helix/kinematics/forward_kinematics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace helix;
  static const ArmModel<7> model = make_arm_model<7>(config::load_robot_model(HELIX_SOURCE_DIR "/config/panda.yaml"), "flange");
  if (size == 0) return 0;
  const bool ik = (data[0] & 1) != 0;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    cli::for_each_batch_line(in, ik ? 16 : 7, ik ? "T" : "q", [&](int, const std::vector<double>& values) {
      if (ik) {
        Mat4 T;
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) T(r, c) = values[static_cast<size_t>(4 * r + c)];
        (void)is_rigid_transform(T);
      } else {
        JointVector<7> q;
        for (int i = 0; i < 7; ++i) q(i) = values[static_cast<size_t>(i)];
        (void)fk(model, q);
      }
    });
  } catch (const InputError&) {
  }
  return 0;
}
