// libFuzzer target: the trajectory file of helixctl run-trajectory (runtime/config/
// trajectory_csv), and what the daemon does with a file that reads: its waypoints planned on
// the Panda's FCI limits from the ready pose and, when that succeeds, checked at 1 kHz; an
// untimed file of positions is also planned with a blend tolerance (run-trajectory --blend)
// taken from the input's last byte, 0.001 to 0.5 rad. Every
// input is either an InputError or a status; anything else (another exception, a crash, a
// sanitizer report, a hang, unbounded memory) is a finding.
#include <array>
#include <cstdint>
#include <memory>

#include "config/trajectory_csv.hpp"
#include "fuzz_input_file.hpp"
#include "helix/input_error.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "helix/planners/generator_limits.hpp"
#include "helix/planners/joint_trajectory.hpp"
#include "helix/planners/trajectory_blend.hpp"

namespace {

struct Arm {
  helix::OtgLimits<7> limits;
  helix::JointVector<7> q_min, q_max;
  helix::OtgState<7> start;
};

const Arm& arm() {
  static const Arm a = [] {
    const helix::ArmModel<7> model =
        helix::make_arm_model<7>(helix::config::load_robot_model(HELIX_SOURCE_DIR "/config/panda-fci.yaml"));
    Arm a;
    a.limits = helix::generator_limits(model, "panda-fci.yaml");
    a.q_min = model.q_min_rad;
    a.q_max = model.q_max_rad;
    a.start.q << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
    return a;
  }();
  return a;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto trajectory = std::make_unique<helix::JointTrajectory<7>>();
  const std::string path = helix::fuzz::write_input("trajectory.csv", data, size);
  try {
    const helix::config::TrajectoryCsv csv = helix::config::read_trajectory_csv(path);
    if (csv.joint_count != 7) return 0;
    helix::config::to_waypoints(csv, *trajectory);
    const Arm& a = arm();
    if (!trajectory->plan(a.start, a.limits, a.q_min, a.q_max).ok()) return 0;
    // Long trajectories are checked too, but at a coarser period: 10 s an input is a hang.
    const double dt = trajectory->duration() > 60.0 ? trajectory->duration() / 60000.0 : 0.001;
    (void)trajectory->check(a.limits, a.q_min, a.q_max, dt);
    (void)trajectory->at(0.5 * trajectory->duration());
    if (!csv.timed && !csv.has_velocities && size > 0) {
      static const auto waypoints = std::make_unique<std::array<helix::JointWaypoint<7>, 256>>();
      const int count = trajectory->size();
      for (int k = 0; k < count; ++k) (*waypoints)[static_cast<size_t>(k)] = trajectory->waypoint(k);
      static const auto blended = std::make_unique<helix::JointTrajectory<7>>();
      const double tolerance = 0.001 + (0.5 - 0.001) * data[size - 1] / 255.0;
      helix::BlendReport report;
      if (helix::plan_blended(waypoints->data(), count, tolerance, a.start, a.limits, a.q_min, a.q_max, dt, *blended,
                              report).ok()) {
        (void)blended->check(a.limits, a.q_min, a.q_max, dt);
      }
    }
  } catch (const helix::InputError&) {
  }
  return 0;
}
