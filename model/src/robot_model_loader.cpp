#include "helix/model/robot_model_loader.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "helix/io/yaml_reader.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix::config {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

Vec3 read_vec3(const YamlField& f) {
  const auto v = f.as_doubles(3);
  return Vec3(v[0], v[1], v[2]);
}

// A quantity given in degrees ("<base>_deg<per_time>") or radians ("<base>_rad<per_time>"),
// exactly one of them; per_time is "", "_s" or "_s2". Returns the key used, or "" when the
// quantity is optional and absent.
std::string read_angle_quantity(const YamlField& joint, const std::string& base,
                                const std::string& per_time, size_t count,
                                std::vector<double>& out_rad, bool required) {
  const std::string deg_key = base + "_deg" + per_time;
  const std::string rad_key = base + "_rad" + per_time;
  const bool has_deg = joint.has(deg_key);
  const bool has_rad = joint.has(rad_key);
  if (has_deg && has_rad) joint[rad_key].fail("give either " + deg_key + " or " + rad_key + ", not both");
  if (!has_deg && !has_rad) {
    if (required) {
      throw InputError(joint.file(), joint.line(), joint.path() + "." + deg_key,
                       "missing key (or " + rad_key + ")");
    }
    return "";
  }
  const std::string key = has_deg ? deg_key : rad_key;
  const YamlField f = joint[key];
  const double scale = has_deg ? kDegToRad : 1.0;
  out_rad.clear();
  if (count == 1) {
    out_rad.push_back(f.as_double() * scale);
  } else {
    for (double v : f.as_doubles(count)) out_rad.push_back(v * scale);
  }
  return key;
}

Mat4 read_matrix4(const YamlField& f) {
  if (f.size() != 4) f.fail("expected 4 rows of 4 numbers");
  Mat4 M;
  for (size_t r = 0; r < 4; ++r) {
    const auto row = f.at(r).as_doubles(4);
    for (size_t c = 0; c < 4; ++c) M(static_cast<int>(r), static_cast<int>(c)) = row[c];
  }
  if (!is_rigid_transform(M, 1e-6)) {
    f.fail("not a rigid transform (R must be orthonormal with det +1, last row 0 0 0 1)");
  }
  return M;
}

Mat3 read_rotation(const YamlField& f) {
  if (f.size() != 3) f.fail("expected 3 rows of 3 numbers");
  Mat3 R;
  for (size_t r = 0; r < 3; ++r) {
    const auto row = f.at(r).as_doubles(3);
    for (size_t c = 0; c < 3; ++c) R(static_cast<int>(r), static_cast<int>(c)) = row[c];
  }
  if (!is_rigid_transform(make_transform(R, Vec3::Zero()), 1e-6)) f.fail("not a rotation (orthonormal, det +1)");
  return R;
}

// URDF convention: fixed-axis roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rotation_from_rpy(const Vec3& rpy) {
  return exp3(Vec3::UnitZ() * rpy.z()) * exp3(Vec3::UnitY() * rpy.y()) *
         exp3(Vec3::UnitX() * rpy.x());
}

// Limits every joint takes unless it gives its own (joint_defaults in the file).
struct JointDefaults {
  double a_max_rad_s2 = 0.0;  // 0: none
  double j_max_rad_s3 = 0.0;
};

// An optional positive limit of a joint (or of the defaults); 0 when absent.
double read_optional_limit(const YamlField& f, const std::string& base, const std::string& per_time) {
  std::vector<double> values;
  const std::string key = read_angle_quantity(f, base, per_time, 1, values, false);
  if (key.empty()) return 0.0;
  if (!(values[0] > 0.0) || !std::isfinite(values[0])) f[key].fail("must be positive");
  return values[0];
}

JointDefaults read_joint_defaults(const YamlField& root) {
  JointDefaults d;
  if (!root.has("joint_defaults")) return d;
  const YamlField f = root["joint_defaults"];
  f.expect_only_keys({"acceleration_limit_deg_s2", "acceleration_limit_rad_s2", "jerk_limit_deg_s3", "jerk_limit_rad_s3"});
  d.a_max_rad_s2 = read_optional_limit(f, "acceleration_limit", "_s2");
  d.j_max_rad_s3 = read_optional_limit(f, "jerk_limit", "_s3");
  return d;
}

LimitMargins read_limit_margins(const YamlField& root) {
  LimitMargins m;
  if (!root.has("limit_margins")) return m;
  const YamlField f = root["limit_margins"];
  f.expect_only_keys({"limit_eps", "lost_packets"});
  if (f.has("limit_eps")) {
    m.limit_eps = f["limit_eps"].as_double();
    if (!(m.limit_eps >= 0.0) || !std::isfinite(m.limit_eps)) f["limit_eps"].fail("must be zero or positive");
  }
  if (f.has("lost_packets")) {
    m.lost_packets = f["lost_packets"].as_double();
    if (!(m.lost_packets >= 0.0) || !std::isfinite(m.lost_packets)) f["lost_packets"].fail("must be zero or positive");
  }
  return m;
}

JointDescription read_joint(const YamlField& j, const JointDefaults& defaults) {
  j.expect_only_keys({"name", "type", "omega", "v", "position_limits_deg", "position_limits_rad",
                      "velocity_limit_deg_s", "velocity_limit_rad_s", "acceleration_limit_deg_s2",
                      "acceleration_limit_rad_s2", "jerk_limit_deg_s3", "jerk_limit_rad_s3", "origin"});
  JointDescription out;
  out.name = j["name"].as_string();
  const std::string type = j.has("type") ? j["type"].as_string() : "revolute";
  if (type != "revolute" && type != "continuous" && type != "prismatic") {
    j["type"].fail("expected revolute, continuous or prismatic, got '" + type + "'");
  }
  out.revolute = type != "prismatic";
  out.continuous = type == "continuous";
  const Vec3 omega = read_vec3(j["omega"]);
  const Vec3 v = read_vec3(j["v"]);
  if (out.revolute) {
    if (std::abs(omega.norm() - 1.0) > kUnitTolerance) {
      j["omega"].fail("omega of a revolute joint must be a unit vector (norm is " +
                      std::to_string(omega.norm()) + ")");
    }
    if (std::abs(omega.dot(v)) > kOrthogonalTolerance) {
      j["v"].fail("v must be orthogonal to omega for a revolute joint (omega . v = " +
                  std::to_string(omega.dot(v)) + ")");
    }
  } else {
    if (omega.norm() != 0.0) j["omega"].fail("omega of a prismatic joint must be zero");
    if (std::abs(v.norm() - 1.0) > kUnitTolerance) j["v"].fail("v of a prismatic joint must be a unit vector");
  }
  out.screw_space << omega, v;
  if (j.has("origin")) {
    const Vec3 origin = read_vec3(j["origin"]);
    // The drawing point must lie on the axis the screw describes: v = -omega x origin.
    const double off_axis = out.revolute ? (v + omega.cross(origin)).norm() : 0.0;
    if (off_axis > kOriginTolerance) {
      j["origin"].fail("not on the joint axis: |v + omega x origin| = " + std::to_string(off_axis) +
                       " m (must be below 1e-6)");
    }
    out.origin_home = origin;
  }

  std::vector<double> values;
  const std::string position_key = read_angle_quantity(j, "position_limits", "", 2, values, !out.continuous);
  if (out.continuous) {
    if (!position_key.empty()) j[position_key].fail("a continuous joint has no position limits");
    out.q_min_rad = -std::numeric_limits<double>::infinity();
    out.q_max_rad = std::numeric_limits<double>::infinity();
  } else {
    out.q_min_rad = values[0];
    out.q_max_rad = values[1];
    if (!(out.q_min_rad < out.q_max_rad)) j[position_key].fail("min must be below max");
  }
  const std::string velocity_key = read_angle_quantity(j, "velocity_limit", "_s", 1, values, true);
  out.v_max_rad_s = values[0];
  if (!(out.v_max_rad_s > 0.0)) j[velocity_key].fail("must be positive");
  out.a_max_rad_s2 = read_optional_limit(j, "acceleration_limit", "_s2");
  if (out.a_max_rad_s2 == 0.0) out.a_max_rad_s2 = defaults.a_max_rad_s2;
  out.j_max_rad_s3 = read_optional_limit(j, "jerk_limit", "_s3");
  if (out.j_max_rad_s3 == 0.0) out.j_max_rad_s3 = defaults.j_max_rad_s3;
  return out;
}

// The margins must leave every limit positive, and the lost-packet margin needs the command
// rate and the acceleration limits it is made of.
void check_limits_after_margins(const YamlField& root, const RobotDescription& robot) {
  const LimitMargins& m = robot.margins;
  if (m.lost_packets > 0.0) {
    if (robot.command_rate_hz <= 0.0) root["limit_margins"]["lost_packets"].fail("needs command_rate_hz (the period a lost command lasts)");
    if (!robot.has_acceleration_limits) root["limit_margins"]["lost_packets"].fail("needs acceleration limits (the margin is lost_packets periods at a_max)");
  }
  const double period_s = robot.command_rate_hz > 0.0 ? 1.0 / robot.command_rate_hz : 0.0;
  for (size_t i = 0; i < robot.joints.size(); ++i) {
    const JointDescription& j = robot.joints[i];
    const double a = j.a_max_rad_s2 - m.limit_eps;
    const double v = j.v_max_rad_s - m.limit_eps - m.lost_packets * period_s * a;
    const bool bad = !(v > 0.0) || (robot.has_acceleration_limits && !(a > 0.0)) ||
                     (robot.has_jerk_limits && !(j.j_max_rad_s3 - m.limit_eps > 0.0));
    if (bad) {
      const YamlField f = root["joints"].at(i);
      throw InputError(f.file(), f.line(), f.path(), "a limit of this joint is not above the file's limit_margins");
    }
  }
}

bool is_ros_name(const std::string& name) {
  // ROS 2 names: letters, digits and '_', not starting with a digit.
  if (name.empty() || (name.front() >= '0' && name.front() <= '9')) return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

void read_ros_names(const YamlField& root, RobotDescription& robot) {
  for (const JointDescription& j : robot.joints) robot.ros_joint_names.push_back(j.name);
  if (!root.has("ros")) return;
  const YamlField ros = root["ros"];
  ros.expect_only_keys({"joint_names", "base_link"});
  if (ros.has("joint_names")) {
    const YamlField names = ros["joint_names"];
    if (names.size() != robot.joints.size()) {
      names.fail("needs one name a joint (" + std::to_string(robot.joints.size()) + "), got " +
                 std::to_string(names.size()));
    }
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string name = names.at(i).as_string();
      if (!is_ros_name(name)) names.at(i).fail("'" + name + "' is not a ROS name ([A-Za-z_][A-Za-z0-9_]*)");
      for (size_t k = 0; k < i; ++k) {
        if (robot.ros_joint_names[k] == name) names.at(i).fail("'" + name + "' is given twice");
      }
      robot.ros_joint_names[i] = name;
    }
  }
  if (ros.has("base_link")) {
    const YamlField f = ros["base_link"];
    robot.ros_base_link = f.as_string();
    if (!is_ros_name(robot.ros_base_link)) f.fail("'" + robot.ros_base_link + "' is not a ROS frame name");
  }
}

}  // namespace

RobotDescription load_robot_model(const std::string& file) {
  const YamlField root = YamlField::load_file(file, kMaxModelFileBytes, "a robot model");
  root.expect_only_keys({"name", "home", "joints", "tools", "default_tool", "joint_defaults", "limit_margins",
                         "command_rate_hz", "ros"});
  RobotDescription robot;
  robot.source = file;
  robot.name = root["name"].as_string();
  const Mat4 M_flange = read_matrix4(root["home"]);

  if (root.has("command_rate_hz")) robot.command_rate_hz = root["command_rate_hz"].as_positive_double();
  robot.margins = read_limit_margins(root);
  const JointDefaults defaults = read_joint_defaults(root);

  const YamlField joints = root["joints"];
  if (joints.size() == 0) joints.fail("needs at least one joint");
  if (joints.size() > kMaxModelJoints) {
    joints.fail("has " + std::to_string(joints.size()) + " joints; a model may have at most " +
                std::to_string(kMaxModelJoints));
  }
  int with_acceleration = 0;
  int with_jerk = 0;
  int with_origin = 0;
  for (size_t i = 0; i < joints.size(); ++i) {
    const YamlField j = joints.at(i);
    JointDescription joint = read_joint(j, defaults);
    if (joint.a_max_rad_s2 > 0.0) ++with_acceleration;  // optional, but all-or-nothing
    if (joint.j_max_rad_s3 > 0.0) ++with_jerk;
    if (joint.origin_home) ++with_origin;
    for (size_t k = 0; k < robot.joints.size(); ++k) {
      if (robot.joints[k].name == joint.name) {
        j["name"].fail("duplicate joint name '" + joint.name + "' (also joints[" + std::to_string(k) + "] at line " +
                       std::to_string(joints.at(k)["name"].line()) + ")");
      }
    }
    robot.joints.push_back(joint);
  }
  if (with_acceleration != 0 && with_acceleration != static_cast<int>(joints.size())) {
    joints.fail("acceleration limits must be given for every joint or for none");
  }
  if (with_jerk != 0 && with_jerk != static_cast<int>(joints.size())) {
    joints.fail("jerk limits must be given for every joint or for none");
  }
  robot.has_acceleration_limits = with_acceleration != 0;
  robot.has_jerk_limits = with_jerk != 0;
  check_limits_after_margins(root, robot);
  if (with_origin != 0 && with_origin != static_cast<int>(joints.size())) {
    joints.fail("joint origins must be given for every joint or for none");
  }

  read_ros_names(root, robot);

  // Tools are offsets from the flange: T_flange_tool from xyz (m) and either rpy_deg or a
  // rotation matrix (what `helix model import` writes: it carries a URDF's frames to the bit).
  robot.M_flange = M_flange;
  const YamlField tools = root["tools"];
  for (const std::string& name : tools.keys()) {
    const YamlField t = tools[name];
    t.expect_only_keys({"xyz", "rpy_deg", "rotation"});
    const Vec3 xyz = t.has("xyz") ? read_vec3(t["xyz"]) : Vec3::Zero();
    if (t.has("rpy_deg") && t.has("rotation")) t["rotation"].fail("give either rpy_deg or rotation, not both");
    const Vec3 rpy = t.has("rpy_deg") ? Vec3(read_vec3(t["rpy_deg"]) * kDegToRad) : Vec3::Zero();
    const Mat4 T_flange_tool = make_transform(t.has("rotation") ? read_rotation(t["rotation"]) : rotation_from_rpy(rpy), xyz);
    robot.tools.push_back({name, compose(M_flange, T_flange_tool), T_flange_tool});
  }
  if (robot.tools.empty()) tools.fail("needs at least one tool");
  robot.default_tool = root.has("default_tool") ? root["default_tool"].as_string() : robot.tools.front().name;
  if (robot.find_tool(robot.default_tool) == nullptr) {
    root["default_tool"].fail("no tool named '" + robot.default_tool + "'");
  }
  return robot;
}

}  // namespace helix::config
