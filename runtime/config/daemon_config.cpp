#include "config/daemon_config.hpp"

#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <utility>

#include "helix/io/yaml_reader.hpp"
#include "helix/model/model_source.hpp"

namespace helix::config {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Paths in the file are relative to the file's own folder, so the config works from any cwd.
std::string resolve(const std::string& config_file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(config_file).parent_path() / path).lexically_normal().string();
}

// helixd.yaml gives every setting (only dds.profile_file and dds.profile_name may be left out,
// and simulated_arm with an external backend): a missing key is a file cut short or a setting
// forgotten, never a silent default. Keys are checked in file order, so the first missing one
// is where a truncated file ends.
void require_keys(const YamlField& section, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    if (!section.has(key)) {
      // A missing top-level key has no line of its own (the file's first key would mislead);
      // in a section, the section's.
      const bool top = section.path().empty();
      throw InputError(section.file(), top ? 0 : section.line(), top ? key : section.path() + "." + key,
                       "missing key (helixd.yaml gives every setting; a file without it may have been cut short)");
    }
    const YamlField f = section[key];
    if (f.node().IsNull()) f.fail("has no value (helixd.yaml gives every setting; a file without it may have been cut short)");
  }
}

// The same for a setting given in one of two units.
void require_one_of(const YamlField& section, const char* key, const char* other) {
  if (!section.has(key) && !section.has(other)) {
    throw InputError(section.file(), section.line(), section.path() + "." + key,
                     std::string("missing key (or ") + other +
                         "; helixd.yaml gives every setting, a file without it may have been cut short)");
  }
}

double read_fraction(const YamlField& f) {
  const double v = f.as_double();
  if (!(v > 0.0 && v <= 1.0)) f.fail("must be in (0, 1], got " + f.node().Scalar());
  return v;
}

int read_positive_int(const YamlField& f) {
  const int v = f.as_int();
  if (v < 1) f.fail("must be a positive integer, got " + f.node().Scalar());
  return v;
}

// Per-joint values in the chain's order, all positive, in radians (or degrees when deg_key).
std::vector<double> read_per_joint(const YamlField& block, const std::string& rad_key, const std::string& deg_key,
                                   size_t joint_count) {
  if (block.has(rad_key) && block.has(deg_key)) block[deg_key].fail("give either " + rad_key + " or " + deg_key + ", not both");
  const bool degrees = block.has(deg_key);
  const YamlField f = block[degrees ? deg_key : rad_key];
  std::vector<double> values = f.as_doubles(joint_count);
  for (size_t i = 0; i < values.size(); ++i) {
    if (!(values[i] > 0.0)) f.at(i).fail("must be positive");
    if (degrees) values[i] *= kDegToRad;
  }
  return values;
}

// robot_model: {urdf: FILE, base_link: B, tip_link: T, limits: {...}}. URDF carries position
// and velocity limits; what it does not carry (acceleration, and jerk for the jerk-limited
// generator) comes from the limits block, per joint in the chain's order, under the keys a
// helix model file gives per joint (config/panda-fci.yaml).
void read_urdf_robot_model(const YamlField& m, DaemonConfig& c) {
  m.expect_only_keys({"urdf", "base_link", "tip_link", "limits"});
  const YamlField f = m["urdf"];
  c.robot_model_file = resolve(c.source, f.as_string());
  if (!std::filesystem::exists(c.robot_model_file)) f.fail("no such file: " + c.robot_model_file);
  const std::string base = m.has("base_link") ? m["base_link"].as_string() : "";
  c.robot = load_model({c.robot_model_file, base, m["tip_link"].as_string(), ModelSource::Format::kUrdf});
  if (!m.has("limits")) return;
  const YamlField l = m["limits"];
  l.expect_only_keys({"acceleration_limit_rad_s2", "acceleration_limit_deg_s2", "jerk_limit_rad_s3", "jerk_limit_deg_s3"});
  const size_t n = c.robot.joints.size();
  if (l.has("acceleration_limit_rad_s2") || l.has("acceleration_limit_deg_s2")) {
    const std::vector<double> a = read_per_joint(l, "acceleration_limit_rad_s2", "acceleration_limit_deg_s2", n);
    for (size_t i = 0; i < n; ++i) c.robot.joints[i].a_max_rad_s2 = a[i];
    c.robot.has_acceleration_limits = true;
  }
  if (l.has("jerk_limit_rad_s3") || l.has("jerk_limit_deg_s3")) {
    const std::vector<double> j = read_per_joint(l, "jerk_limit_rad_s3", "jerk_limit_deg_s3", n);
    for (size_t i = 0; i < n; ++i) c.robot.joints[i].j_max_rad_s3 = j[i];
    c.robot.has_jerk_limits = true;
  }
}

void read_simulated_arm(const YamlField& s, DaemonConfig& c) {
  s.expect_only_keys({"lag_time_constant_s", "initial_q_rad", "initial_q_deg"});
  require_keys(s, {"lag_time_constant_s"});
  require_one_of(s, "initial_q_deg", "initial_q_rad");
  if (s.has("lag_time_constant_s")) {
    const YamlField f = s["lag_time_constant_s"];
    c.sim_lag_time_constant_s = f.as_double();
    if (c.sim_lag_time_constant_s < 0.0) f.fail("must not be negative");
  }
  if (s.has("initial_q_rad") && s.has("initial_q_deg")) {
    s["initial_q_deg"].fail("give either initial_q_rad or initial_q_deg, not both");
  }
  for (const char* key : {"initial_q_rad", "initial_q_deg"}) {
    if (!s.has(key)) continue;
    const YamlField f = s[key];
    const double scale = std::string(key) == "initial_q_deg" ? kDegToRad : 1.0;
    c.sim_initial_q_rad = f.as_doubles(c.robot.joints.size());
    for (size_t i = 0; i < c.sim_initial_q_rad.size(); ++i) {
      c.sim_initial_q_rad[i] *= scale;
      const JointDescription& j = c.robot.joints[i];
      if (c.sim_initial_q_rad[i] < j.q_min_rad || c.sim_initial_q_rad[i] > j.q_max_rad) {
        f.at(i).fail("outside the position limits of joint " + j.name);
      }
    }
  }
}

void read_limits(const YamlField& l, DaemonConfig& c) {
  l.expect_only_keys({"position_margin_rad", "position_margin_deg", "velocity_fraction",
                      "use_acceleration_limits", "acceleration_fraction"});
  require_one_of(l, "position_margin_deg", "position_margin_rad");
  require_keys(l, {"velocity_fraction", "use_acceleration_limits", "acceleration_fraction"});
  if (l.has("position_margin_rad") && l.has("position_margin_deg")) {
    l["position_margin_deg"].fail("give either position_margin_rad or position_margin_deg, not both");
  }
  for (const char* key : {"position_margin_rad", "position_margin_deg"}) {
    if (!l.has(key)) continue;
    const YamlField f = l[key];
    const double v = f.as_double() * (std::string(key) == "position_margin_deg" ? kDegToRad : 1.0);
    if (v < 0.0) f.fail("must not be negative");
    for (const JointDescription& j : c.robot.joints) {
      if (2.0 * v >= j.q_max_rad - j.q_min_rad) f.fail("leaves no room inside the limits of joint " + j.name);
    }
    c.position_margin_rad = v;
  }
  if (l.has("velocity_fraction")) c.velocity_fraction = read_fraction(l["velocity_fraction"]);
  if (l.has("use_acceleration_limits")) c.use_acceleration_limits = l["use_acceleration_limits"].as_bool();
  if (l.has("acceleration_fraction")) c.acceleration_fraction = read_fraction(l["acceleration_fraction"]);
}

void read_motion(const YamlField& m, DaemonConfig& c) {
  m.expect_only_keys({"move_acceleration_rad_s2", "completion_tolerance_rad", "settle_timeout_s",
                      "ik_max_iterations", "point_max_iterations", "max_requests_per_tick"});
  require_keys(m, {"move_acceleration_rad_s2", "completion_tolerance_rad", "settle_timeout_s", "ik_max_iterations",
                   "point_max_iterations", "max_requests_per_tick"});
  if (m.has("move_acceleration_rad_s2")) c.move_acceleration_rad_s2 = m["move_acceleration_rad_s2"].as_positive_double();
  if (m.has("completion_tolerance_rad")) c.completion_tolerance_rad = m["completion_tolerance_rad"].as_positive_double();
  if (m.has("settle_timeout_s")) c.settle_timeout_s = m["settle_timeout_s"].as_positive_double();
  if (m.has("ik_max_iterations")) c.ik_max_iterations = read_positive_int(m["ik_max_iterations"]);
  if (m.has("point_max_iterations")) c.point_max_iterations = read_positive_int(m["point_max_iterations"]);
  if (m.has("max_requests_per_tick")) c.max_requests_per_tick = read_positive_int(m["max_requests_per_tick"]);
}

void read_watchdog(const YamlField& w, DaemonConfig& c) {
  w.expect_only_keys({"max_consecutive_overruns", "max_loop_gap_s", "stale_state_timeout_s", "tracking_error_limit_rad"});
  require_keys(w, {"max_consecutive_overruns", "stale_state_timeout_s", "tracking_error_limit_rad"});
  if (w.has("max_consecutive_overruns")) c.max_consecutive_overruns = read_positive_int(w["max_consecutive_overruns"]);
  // Optional (files written before it existed load with the default, 0.1 s).
  if (w.has("max_loop_gap_s")) c.max_loop_gap_s = w["max_loop_gap_s"].as_positive_double();
  if (w.has("stale_state_timeout_s")) c.stale_state_timeout_s = w["stale_state_timeout_s"].as_positive_double();
  if (w.has("tracking_error_limit_rad")) {
    c.tracking_error_limit_rad = w["tracking_error_limit_rad"].as_positive_double();
  }
}

void read_dds(const YamlField& d, DaemonConfig& c) {
  d.expect_only_keys({"domain_id", "profile_file", "profile_name", "topic_prefix"});
  require_keys(d, {"domain_id", "topic_prefix"});
  if (d.has("domain_id")) {
    const YamlField f = d["domain_id"];
    c.dds.domain_id = f.as_int();
    if (c.dds.domain_id < 0 || c.dds.domain_id > 232) f.fail("DDS domain id must be in 0..232");
  }
  if (d.has("profile_file")) {
    const YamlField f = d["profile_file"];
    c.dds.profile_file = resolve(c.source, f.as_string());
    if (!std::filesystem::exists(c.dds.profile_file)) f.fail("no such file: " + c.dds.profile_file);
  }
  if (d.has("profile_name")) c.dds.profile_name = d["profile_name"].as_string();
  if (d.has("topic_prefix")) c.dds.topic_prefix = d["topic_prefix"].as_string();
}

bool is_ros_name_part(const std::string& s) {
  for (char c : s) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

void read_ros2(const YamlField& r, DaemonConfig& c) {
  r.expect_only_keys({"enabled", "joint_prefix", "controller_name", "joint_states_rate_hz", "controller_state_rate_hz"});
  if (r.has("enabled")) c.ros2.enabled = r["enabled"].as_bool();
  if (r.has("joint_prefix")) {
    const YamlField f = r["joint_prefix"];
    c.ros2.joint_prefix = f.as_string();
    if (!is_ros_name_part(c.ros2.joint_prefix) || (!c.ros2.joint_prefix.empty() && c.ros2.joint_prefix[0] >= '0' &&
                                                    c.ros2.joint_prefix[0] <= '9')) {
      f.fail("may hold only letters, digits and '_', and not start with a digit, got '" + c.ros2.joint_prefix + "'");
    }
  }
  if (r.has("controller_name")) {
    const YamlField f = r["controller_name"];
    c.ros2.controller_name = f.as_string();
    const std::string& n = c.ros2.controller_name;
    if (n.empty() || !is_ros_name_part(n) || (n[0] >= '0' && n[0] <= '9')) {
      f.fail("must be a ROS name (letters, digits and '_', not starting with a digit), got '" + n + "'");
    }
  }
  for (const auto& [key, rate] : {std::pair{"joint_states_rate_hz", &c.ros2.joint_states_rate_hz},
                                  {"controller_state_rate_hz", &c.ros2.controller_state_rate_hz}}) {
    if (!r.has(key)) continue;
    const YamlField f = r[key];
    *rate = f.as_positive_double();
    if (*rate > c.rate_hz) f.fail("cannot exceed rate_hz (" + f.node().Scalar() + " Hz asked)");
  }
}

}  // namespace

DaemonConfig load_daemon_config(const std::string& file) {
  const YamlField root = YamlField::load_file(file, YamlField::kDefaultMaxBytes, "helixd.yaml");
  root.expect_only_keys({"rate_hz", "spin_margin_us", "robot_model", "tool", "backend", "simulated_arm",
                         "limits", "motion", "watchdog", "status_rate_hz", "dds", "ros2"});
  require_keys(root, {"rate_hz", "spin_margin_us", "robot_model", "tool", "backend"});
  if (root["backend"].as_string() == "simulated") require_keys(root, {"simulated_arm"});
  require_keys(root, {"limits", "motion", "watchdog", "status_rate_hz", "dds"});  // ros2: optional
  DaemonConfig c;
  c.source = file;
  if (root.has("rate_hz")) {
    const YamlField f = root["rate_hz"];
    c.rate_hz = f.as_positive_double();
    if (c.rate_hz < 1.0 || c.rate_hz > 10000.0) f.fail("must be in 1..10000 Hz");
  }
  if (root.has("spin_margin_us")) {
    const YamlField f = root["spin_margin_us"];
    c.spin_margin_us = f.as_double();
    const double half_period_us = 0.5e6 / c.rate_hz;
    if (!(c.spin_margin_us >= 0.0 && c.spin_margin_us <= half_period_us)) {
      f.fail("must be in 0.." + std::to_string(static_cast<int>(half_period_us)) + " us (half the period), got " +
             f.node().Scalar());
    }
  }
  {
    const YamlField f = root["robot_model"];
    if (f.node().IsMap()) {
      read_urdf_robot_model(f, c);
    } else {
      c.robot_model_file = resolve(file, f.as_string());
      if (!std::filesystem::exists(c.robot_model_file)) f.fail("no such file: " + c.robot_model_file);
      // Its own errors name its own file.
      c.robot = load_model({.file = c.robot_model_file, .format = ModelSource::Format::kYaml});
    }
    if (c.robot.joints.size() > static_cast<size_t>(kMaxModelJoints)) {
      f.fail("helixd handles 1 to " + std::to_string(kMaxModelJoints) + " joints, the model has " +
             std::to_string(c.robot.joints.size()));
    }
  }
  if (root.has("tool")) {
    const YamlField f = root["tool"];
    c.tool = f.as_string();
    if (c.robot.find_tool(c.tool) == nullptr) f.fail("the robot model has no tool named '" + c.tool + "'");
  }
  if (root.has("backend")) {
    const YamlField f = root["backend"];
    const std::string b = f.as_string();
    if (b == "simulated") {
      c.backend = BackendKind::kSimulated;
    } else if (b == "external") {
      c.backend = BackendKind::kExternal;
    } else {
      f.fail("expected simulated or external, got '" + b + "'");
    }
  }
  if (root.has("simulated_arm")) read_simulated_arm(root["simulated_arm"], c);
  if (root.has("limits")) read_limits(root["limits"], c);
  if (root.has("motion")) read_motion(root["motion"], c);
  if (root.has("watchdog")) read_watchdog(root["watchdog"], c);
  if (root.has("status_rate_hz")) {
    const YamlField f = root["status_rate_hz"];
    c.status_rate_hz = f.as_positive_double();
    if (c.status_rate_hz > c.rate_hz) f.fail("cannot exceed rate_hz");
  }
  if (root.has("dds")) read_dds(root["dds"], c);
  if (root.has("ros2")) read_ros2(root["ros2"], c);
  if (c.sim_initial_q_rad.empty()) {
    for (const JointDescription& j : c.robot.joints) {
      c.sim_initial_q_rad.push_back(j.continuous ? 0.0 : 0.5 * (j.q_min_rad + j.q_max_rad));
    }
  }
  return c;
}

}  // namespace helix::config
