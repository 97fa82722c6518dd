// Loads a robot model file (config/panda.yaml is the reference) into a RobotDescription.
// Either the whole file is valid and a description is returned, or an InputError names the
// file, line and key of the first problem: nothing half-loaded is ever returned.
#pragma once

#include <string>

#include "helix/kinematics/robot_description.hpp"

namespace helix::config {

RobotDescription load_robot_model(const std::string& file);

// Refused before parsing: a 7-joint model is 3 KB, the cap leaves room for about 1000 joints
// (a 100k-joint file had taken 1.2 GB of parse tree before its joint count was refused).
inline constexpr size_t kMaxModelFileBytes = 256 * 1024;
inline constexpr size_t kMaxModelJoints = 64;  // the tools run 6 or 7, helixd up to 8

// Tolerances for the physical checks on screw axes.
inline constexpr double kUnitTolerance = 1e-6;        // | |omega| - 1 |
inline constexpr double kOrthogonalTolerance = 1e-6;  // | omega . v | for revolute joints
inline constexpr double kOriginTolerance = 1e-6;      // | v + omega x origin | (m)

}  // namespace helix::config
