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
  std::string config;  // robot model YAML; defaults to config/panda.yaml (config::data_file)
  std::string tool;    // empty: the file's default tool
};

void add_model_options(CLI::App& app, ModelOptions& options);
RobotDescription load_model(const ModelOptions& options);

// Calls fn(ArmModel<N>) with N the model's joint count (6 or 7 in this build).
template <typename Fn>
void with_arm_model(const RobotDescription& robot, const std::string& tool, Fn&& fn) {
  switch (robot.joints.size()) {
    case 6: fn(make_arm_model<6>(robot, tool)); break;
    case 7: fn(make_arm_model<7>(robot, tool)); break;
    default:
      throw InputError(robot.source, 0, "joints",
                       "this build handles 6 or 7 joints, the model has " +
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
