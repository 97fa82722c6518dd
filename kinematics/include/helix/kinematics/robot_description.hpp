// A robot model as read from a file, with a joint count known only at run time, and its
// conversion into the fixed-size ArmModel<N> that the algorithms use.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "helix/input_error.hpp"
#include "helix/kinematics/arm_model.hpp"

namespace helix {

struct JointDescription {
  std::string name;
  bool revolute = true;
  Twist screw_space;  // [omega; v] at home
  double q_min_rad = 0.0;
  double q_max_rad = 0.0;
  double v_max_rad_s = 0.0;
  double a_max_rad_s2 = 0.0;  // 0 when the file gives none
  double j_max_rad_s3 = 0.0;  // 0 when the file gives none
  // A point on the axis at home (m), only for drawing the arm: the screw axis alone does not
  // say where along the axis the joint sits. Given for every joint or for none.
  std::optional<Vec3> origin_home;
};

struct ToolDescription {
  std::string name;
  Mat4 M_home;  // tool pose at q = 0 (home flange pose composed with the tool offset)
};

struct RobotDescription {
  std::string source;  // file it came from, for error messages
  std::string name;
  std::vector<JointDescription> joints;
  std::vector<ToolDescription> tools;
  std::string default_tool;
  bool has_acceleration_limits = false;
  bool has_jerk_limits = false;
  LimitMargins margins;
  double command_rate_hz = 0.0;  // the rate the arm's interface takes commands at; 0: not given
  // How ROS 2 names this arm (the file's ros: block, as the vendor's ROS packages name it): one
  // name a joint, in joint order, and the frame its joint states are given in. Without the
  // block: the joints' own names and "base_link".
  std::vector<std::string> ros_joint_names;
  std::string ros_base_link = "base_link";

  const ToolDescription* find_tool(const std::string& tool) const {
    for (const auto& t : tools) {
      if (t.name == tool) return &t;
    }
    return nullptr;
  }
};

// Builds the fixed-size model for one tool (empty name: the file's default tool).
template <int N>
ArmModel<N> make_arm_model(const RobotDescription& robot, const std::string& tool = "") {
  if (static_cast<int>(robot.joints.size()) != N) {
    throw InputError(robot.source, 0, "joints",
                     "this build handles " + std::to_string(N) + " joints, the model has " +
                         std::to_string(robot.joints.size()));
  }
  const std::string tool_name = tool.empty() ? robot.default_tool : tool;
  const ToolDescription* t = robot.find_tool(tool_name);
  if (t == nullptr) {
    std::string known;
    for (const auto& k : robot.tools) known += (known.empty() ? "" : ", ") + k.name;
    throw InputError(robot.source, 0, "tools",
                     "no tool named '" + tool_name + "' (known: " + known + ")");
  }
  ArmModel<N> model;
  model.name = robot.name;
  model.tool_name = t->name;
  model.M_home = t->M_home;
  JointVector<N> a_max, j_max;
  for (int i = 0; i < N; ++i) {
    const JointDescription& j = robot.joints[static_cast<size_t>(i)];
    model.S_space.col(i) = j.screw_space;
    model.q_min_rad(i) = j.q_min_rad;
    model.q_max_rad(i) = j.q_max_rad;
    model.v_max_rad_s(i) = j.v_max_rad_s;
    a_max(i) = j.a_max_rad_s2;
    j_max(i) = j.j_max_rad_s3;
  }
  if (robot.has_acceleration_limits) model.a_max_rad_s2 = a_max;
  if (robot.has_jerk_limits) model.j_max_rad_s3 = j_max;
  model.margins = robot.margins;
  model.command_rate_hz = robot.command_rate_hz;
  derive_model_constants(model);
  return model;
}

}  // namespace helix
