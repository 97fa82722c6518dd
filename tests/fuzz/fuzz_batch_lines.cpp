// libFuzzer target: the --batch reader of `helix kin`, `helix ik` and `helix traj`
// (tools/helix/cli_common): configurations of 7 values for kin, row-major 4x4 targets of 16 for
// ik, "q0 dq0 ddq0 qT" (28 values) for traj; each record then goes where the tool sends it (FK;
// the IK target's rigidity check; the jerk-limited generator on panda-fci.yaml's limits, which
// must answer every start and target with a status, never a crash, a hang or a NaN duration).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "cli_common.hpp"
#include "helix/input_error.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "helix/planners/generator_limits.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"

namespace {

using namespace helix;

struct Traj {
  ArmModel<7> model;
  OtgLimits<7> limits;
};

const Traj& traj() {
  static const Traj t = [] {
    const ArmModel<7> model =
        make_arm_model<7>(config::load_robot_model(HELIX_SOURCE_DIR "/config/panda-fci.yaml"), "flange");
    return Traj{model, generator_limits(model, "panda-fci.yaml")};
  }();
  return t;
}

void plan(const std::vector<double>& v) {
  const Traj& t = traj();
  OtgState<7> s;
  JointVector<7> target;
  for (int i = 0; i < 7; ++i) {
    s.q(i) = v[static_cast<size_t>(i)];
    s.dq(i) = v[static_cast<size_t>(7 + i)];
    s.ddq(i) = v[static_cast<size_t>(14 + i)];
    target(i) = v[static_cast<size_t>(21 + i)];
  }
  JerkLimitedTrajectory<7> trajectory;
  if (trajectory.plan(s, target, t.limits, t.model.q_min_rad, t.model.q_max_rad) == OtgStatus::kOk &&
      !std::isfinite(trajectory.duration())) {
    std::abort();  // "ok" with a duration that is not a number
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const ArmModel<7> model = make_arm_model<7>(config::load_robot_model(HELIX_SOURCE_DIR "/config/panda.yaml"), "flange");
  if (size == 0) return 0;
  const int mode = data[0] % 3;  // 0 kin, 1 ik, 2 traj
  const size_t count = mode == 0 ? 7 : mode == 1 ? 16 : 28;
  const char* what = mode == 0 ? "q" : mode == 1 ? "T" : "q0 dq0 ddq0 qT";
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    cli::for_each_batch_line(in, count, what, [&](int, const std::vector<double>& values) {
      if (mode == 1) {
        Mat4 T;
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) T(r, c) = values[static_cast<size_t>(4 * r + c)];
        (void)is_rigid_transform(T);
      } else if (mode == 0) {
        JointVector<7> q;
        for (int i = 0; i < 7; ++i) q(i) = values[static_cast<size_t>(i)];
        (void)fk(model, q);
      } else {
        plan(values);
      }
    });
  } catch (const InputError&) {
  }
  return 0;
}
