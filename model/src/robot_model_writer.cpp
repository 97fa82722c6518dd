#include "helix/model/robot_model_writer.hpp"

#include <cstdio>

namespace helix::config {
namespace {

// 17 significant digits: the shortest form that always reads back as the same double.
std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string numbers(const double* v, int count) {
  std::string out = "[";
  for (int i = 0; i < count; ++i) out += (i ? ", " : "") + number(v[i]);
  return out + "]";
}

std::string vec3(const Vec3& v) { return numbers(v.data(), 3); }

// A double-quoted YAML scalar, so that names with ':' or '#' survive.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string row(const Mat4& M, int r, int columns) {
  const double v[4] = {M(r, 0), M(r, 1), M(r, 2), M(r, 3)};
  return numbers(v, columns);
}

}  // namespace

std::string robot_model_yaml(const RobotDescription& robot, const std::string& origin_note) {
  std::string out = "# " + origin_note + "\n";
  out +=
      "# Product-of-Exponentials form: space screw axes [omega; v] at q = 0, lengths in metres,\n"
      "# angles in radians; numbers to 17 digits so the file loads to the same model bit for bit.\n";
  out += "name: " + quoted(robot.name) + "\n\n";
  if (robot.command_rate_hz > 0.0) out += "command_rate_hz: " + number(robot.command_rate_hz) + "\n\n";
  if (robot.margins.limit_eps != 0.0 || robot.margins.lost_packets != 0.0) {
    out += "limit_margins: {limit_eps: " + number(robot.margins.limit_eps) +
           ", lost_packets: " + number(robot.margins.lost_packets) + "}\n\n";
  }
  out += "# Flange pose at q = 0.\nhome:\n";
  for (int r = 0; r < 4; ++r) out += "  - " + row(robot.M_flange, r, 4) + "\n";
  out += "\njoints:\n";
  for (const JointDescription& j : robot.joints) {
    out += "  - {name: " + quoted(j.name) + ", type: " +
           (j.continuous ? "continuous"
            : j.revolute ? "revolute"
                         : "prismatic");
    out += ", omega: " + vec3(j.screw_space.head<3>()) + ", v: " + vec3(j.screw_space.tail<3>());
    if (j.origin_home) out += ", origin: " + vec3(*j.origin_home);
    if (!j.continuous) {
      const double limits[2] = {j.q_min_rad, j.q_max_rad};
      out += ", position_limits_rad: " + numbers(limits, 2);
    }
    out += ", velocity_limit_rad_s: " + number(j.v_max_rad_s);
    if (robot.has_acceleration_limits) out += ", acceleration_limit_rad_s2: " + number(j.a_max_rad_s2);
    if (robot.has_jerk_limits) out += ", jerk_limit_rad_s3: " + number(j.j_max_rad_s3);
    out += "}\n";
  }
  out +=
      "\n# Tools: offsets from the flange (xyz in metres, rotation row by row, in the flange "
      "frame).\ntools:\n";
  for (const ToolDescription& t : robot.tools) {
    out += "  " + quoted(t.name) + ":";
    if (t.T_flange_tool.isIdentity(0.0)) {
      out += " {}\n";
      continue;
    }
    out += "\n    xyz: " + vec3(t.T_flange_tool.topRightCorner<3, 1>()) + "\n    rotation:\n";
    for (int r = 0; r < 3; ++r) out += "      - " + row(t.T_flange_tool, r, 3) + "\n";
  }
  out += "default_tool: " + quoted(robot.default_tool) + "\n";
  return out;
}

}  // namespace helix::config
