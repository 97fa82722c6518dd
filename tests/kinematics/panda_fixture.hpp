// The Panda model of config/panda.yaml, the seed's joint configurations and a 4-joint arm with
// what the Panda lacks, shared by the kinematics tests.
#pragma once

#include <numbers>
#include <random>

#include "helix/kinematics/arm_model.hpp"
#include "helix/kinematics/lie_group.hpp"
#include "helix/kinematics/robot_description.hpp"
#include "helix/model/robot_model_loader.hpp"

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

// An arm the Panda does not cover: a prismatic joint, an axis along x (the other branch of
// the frame construction), an axis not through the origin, and a tool turned off every axis.
inline RobotDescription mixed_arm() {
  RobotDescription robot;
  robot.source = "mixed_arm";
  robot.name = "mixed";
  auto joint = [](bool revolute, Twist S) {
    JointDescription j;
    j.revolute = revolute;
    j.screw_space = S;
    j.q_min_rad = -3.0;
    j.q_max_rad = 3.0;
    j.v_max_rad_s = 1.0;
    return j;
  };
  const Vec3 w_x = Vec3::UnitX();
  const Vec3 w_tilted = Vec3(0.3, -0.5, 0.8).normalized();
  const Vec3 point(0.2, -0.1, 0.4);
  Twist S1, S2, S3, S4;
  S1 << 0, 0, 1, 0, 0, 0;
  S2 << 0, 0, 0, Vec3(0.6, 0.0, 0.8);
  S3 << w_x, -w_x.cross(point);
  S4 << w_tilted, -w_tilted.cross(Vec3(-0.3, 0.5, 1.1));
  robot.joints = {joint(true, S1), joint(false, S2), joint(true, S3), joint(true, S4)};
  ToolDescription tool;
  tool.name = "tool";
  tool.M_home = make_transform(exp3(Vec3(0.4, -1.1, 0.7)), Vec3(0.5, 0.2, 1.3));
  robot.tools = {tool};
  robot.default_tool = "tool";
  return robot;
}

}  // namespace helix::test
