// Pieces every `helix` subcommand shares: the robot model options, joint-count dispatch,
// number formatting and the --batch line reader.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "helix/kinematics/robot_description.hpp"

namespace helix::cli {

struct ModelOptions {
  std::string file;       // helix's YAML model or a URDF; defaults to the source tree's config/panda.yaml
  std::string base_link;  // URDF: the chain's base link (empty: the root link)
  std::string tip_link;   // URDF: the chain's tip link, the flange
  std::string tool;       // empty: the file's default tool (URDF: the tip link)
};

void add_model_options(CLI::App& app, ModelOptions& options);
RobotDescription load_model(const ModelOptions& options);

// Calls fn(ArmModel<N>) with N the model's joint count, 1 to kMaxModelJoints.
template <typename Fn>
void with_arm_model(const RobotDescription& robot, const std::string& tool, Fn&& fn) {
  static_assert(kMaxModelJoints == 8, "one case per joint count");
  switch (robot.joints.size()) {
    case 1: fn(make_arm_model<1>(robot, tool)); break;
    case 2: fn(make_arm_model<2>(robot, tool)); break;
    case 3: fn(make_arm_model<3>(robot, tool)); break;
    case 4: fn(make_arm_model<4>(robot, tool)); break;
    case 5: fn(make_arm_model<5>(robot, tool)); break;
    case 6: fn(make_arm_model<6>(robot, tool)); break;
    case 7: fn(make_arm_model<7>(robot, tool)); break;
    case 8: fn(make_arm_model<8>(robot, tool)); break;
    default:
      throw InputError(robot.source, 0, "joints",
                       "helix handles 1 to " + std::to_string(kMaxModelJoints) + " joints, the model has " +
                           std::to_string(robot.joints.size()));
  }
}

// Reads --batch input: one record per line, numbers separated by whitespace, '#' starts a
// comment, blank lines skipped. fn(line_number, values) handles one record. A line with a
// non-number or with a count other than expected_count throws InputError naming the line.
void for_each_batch_line(std::istream& in, size_t expected_count, const std::string& what,
                         const std::function<void(int, const std::vector<double>&)>& fn);

// Full precision (17 significant digits: a double round-trips through the text).
std::string format_number(double value);
// Numbers joined by single spaces.
std::string join_numbers(const double* values, size_t count);

// Joint values from the command line, converted from degrees when asked; checks the count.
std::vector<double> joint_values(const std::vector<double>& given, size_t joint_count, bool degrees,
                                 const std::string& what);

}  // namespace helix::cli
