// `helix model show|import`: what helix reads from a model file (joints, limits, S, M, tools),
// and a URDF chain turned into helix's YAML model.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "cli_common.hpp"
#include "commands.hpp"
#include "helix/io/atomic_file.hpp"
#include "helix/model/model_source.hpp"
#include "helix/model/robot_model_writer.hpp"
#include "helix/planners/arm_family.hpp"

namespace helix::cli {
namespace {

struct ImportOptions {
  std::string file;
  std::string base_link;
  std::string tip_link;
  std::string out;  // empty: standard output
};

std::string limits_text(const JointDescription& j) {
  char buffer[96];
  if (j.continuous) return "none (continuous)";
  const char* unit = j.revolute ? "rad" : "m";
  std::snprintf(buffer, sizeof buffer, "[%.6g, %.6g] %s", j.q_min_rad, j.q_max_rad, unit);
  return buffer;
}

void print_tool(const ToolDescription& t, bool is_default) {
  const Mat3 R = t.T_flange_tool.topLeftCorner<3, 3>();
  // Fixed-axis roll-pitch-yaw of the offset (R = Rz(y) Ry(p) Rx(r)), for reading only.
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double k = 180.0 / std::numbers::pi;
  const Vec3 p = t.T_flange_tool.topRightCorner<3, 1>();
  const Vec3 home = t.M_home.topRightCorner<3, 1>();
  std::printf("  %-20s offset xyz %.6g %.6g %.6g m, rpy %.6g %.6g %.6g deg; at home %.6g %.6g %.6g m%s\n",
              t.name.c_str(), p.x(), p.y(), p.z(), roll * k, pitch * k, yaw * k, home.x(), home.y(), home.z(),
              is_default ? " (default)" : "");
}

void show(const ModelOptions& o) {
  const RobotDescription robot = load_model(o);
  const size_t n = robot.joints.size();
  std::printf("model %s from %s: %zu joints\n", robot.name.c_str(), robot.source.c_str(), n);
  // The family decides which closed-form IK (helix ik --method analytic, best's start) applies.
  with_arm_model(robot, o.tool, [](const auto& model) {
    const ArmFamilyReport family = detect_arm_family(model);
    std::printf("arm family: %s (%s)\n", to_string(family.family), family.detail.c_str());
  });
  std::printf("  %-3s %-24s %-10s %-28s %-14s%s%s\n", "#", "joint", "type", "position limits", "velocity",
              robot.has_acceleration_limits ? " acceleration      " : "", robot.has_jerk_limits ? " jerk" : "");
  for (size_t i = 0; i < n; ++i) {
    const JointDescription& j = robot.joints[i];
    char velocity[32];
    std::snprintf(velocity, sizeof velocity, "%.6g %s", j.v_max_rad_s, j.revolute ? "rad/s" : "m/s");
    std::printf("  %-3zu %-24s %-10s %-28s %-14s", i + 1, j.name.c_str(),
                j.continuous ? "continuous"
                : j.revolute ? "revolute"
                             : "prismatic",
                limits_text(j).c_str(), velocity);
    if (robot.has_acceleration_limits) {
      char acceleration[32];
      std::snprintf(acceleration, sizeof acceleration, "%.6g %s", j.a_max_rad_s2, j.revolute ? "rad/s^2" : "m/s^2");
      std::printf(" %-18s", acceleration);
    }
    if (robot.has_jerk_limits) std::printf(" %.6g %s", j.j_max_rad_s3, j.revolute ? "rad/s^3" : "m/s^3");
    std::printf("\n");
  }
  std::printf(
      "S (space screw axes at home, one column a joint, rows omega_x omega_y omega_z v_x v_y v_z):\n");
  for (int r = 0; r < 6; ++r) {
    std::printf(" ");
    for (size_t i = 0; i < n; ++i) {
      const double v = robot.joints[i].screw_space(r);
      std::printf(" %10.6f", v == 0.0 ? 0.0 : v);
    }
    std::printf("\n");
  }
  std::printf("M (flange pose at home):\n");
  for (int r = 0; r < 4; ++r) {
    std::printf(" ");
    for (int c = 0; c < 4; ++c)
      std::printf(" %10.6f", robot.M_flange(r, c) == 0.0 ? 0.0 : robot.M_flange(r, c));
    std::printf("\n");
  }
  std::printf("tools (offsets from the flange):\n");
  for (const ToolDescription& t : robot.tools) print_tool(t, t.name == robot.default_tool);
}

void import(const ImportOptions& o) {
  const RobotDescription robot = config::load_model({o.file, o.base_link, o.tip_link});
  const std::string note = "Imported by `helix model import " + o.file + " --base " +
                           (o.base_link.empty() ? std::string("(root)") : o.base_link) + " --tip " +
                           o.tip_link + "`: the chain's moving joints, fixed joints folded in.";
  const std::string yaml = config::robot_model_yaml(robot, note);
  if (o.out.empty()) {
    std::fputs(yaml.c_str(), stdout);
    return;
  }
  io::refuse_to_replace_inputs(o.out, {o.file}, "--out");
  io::write_file_atomically(o.out, yaml);
  std::printf("wrote %s: %zu joints, %zu tools\n", o.out.c_str(), robot.joints.size(), robot.tools.size());
}

}  // namespace

void register_model_command(CLI::App& app) {
  CLI::App* model = app.add_subcommand("model", "robot models: show what helix reads, import a URDF chain");
  model->require_subcommand(1);

  auto s = std::make_shared<ModelOptions>();
  CLI::App* show_cmd = model->add_subcommand("show", "joints, limits, screw axes S, home pose M and tools");
  add_model_options(*show_cmd, *s);
  show_cmd->callback([s] { show(*s); });

  auto i = std::make_shared<ImportOptions>();
  CLI::App* import_cmd = model->add_subcommand(
      "import", "write a URDF chain as helix's YAML model (loading it gives the same model, bit for bit)");
  import_cmd->add_option("file", i->file, "the URDF file")->required();
  import_cmd->add_option("--base", i->base_link, "the chain's base link (default: the URDF's root link)");
  import_cmd->add_option("--tip", i->tip_link, "the chain's tip link (its frame is the flange)")->required();
  import_cmd->add_option("--out", i->out, "the YAML file to write (default: standard output)");
  import_cmd->callback([i] { import(*i); });
}

}  // namespace helix::cli
