// The Panda model of config/panda.yaml and the seed's joint configurations, shared by the
// kinematics tests.
#pragma once

#include <numbers>
#include <random>

#include "config/robot_model_loader.hpp"
#include "helix/kinematics/arm_model.hpp"

namespace helix::test {

using Q7 = JointVector<7>;

inline const RobotDescription& panda_description() {
  static const RobotDescription robot = config::load_robot_model(HELIX_SOURCE_DIR "/config/panda.yaml");
  return robot;
}

inline const ArmModel<7>& panda(const std::string& tool = "flange") {
  static const ArmModel<7> flange = make_arm_model<7>(panda_description(), "flange");
  static const ArmModel<7> cylinder = make_arm_model<7>(panda_description(), "cylinder");
  return tool == "cylinder" ? cylinder : flange;
}

inline Q7 degrees(double a, double b, double c, double d, double e, double f, double g) {
  Q7 q;
  q << a, b, c, d, e, f, g;
  return q * (std::numbers::pi / 180.0);
}

// Uniform inside the joint limits.
inline Q7 random_configuration(std::mt19937_64& rng, const ArmModel<7>& model) {
  Q7 q;
  for (int i = 0; i < 7; ++i) {
    std::uniform_real_distribution<double> u(model.q_min_rad(i), model.q_max_rad(i));
    q(i) = u(rng);
  }
  return q;
}

inline constexpr int kRandomConfigurations = 10000;

}  // namespace helix::test
