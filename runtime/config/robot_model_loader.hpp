// Loads a robot model file (config/panda.yaml is the reference) into a RobotDescription.
// Either the whole file is valid and a description is returned, or an InputError names the
// file, line and key of the first problem: nothing half-loaded is ever returned.
#pragma once

#include <string>

#include "helix/kinematics/robot_description.hpp"

namespace helix::config {

RobotDescription load_robot_model(const std::string& file);

// Tolerances for the physical checks on screw axes.
inline constexpr double kUnitTolerance = 1e-6;        // | |omega| - 1 |
inline constexpr double kOrthogonalTolerance = 1e-6;  // | omega . v | for revolute joints
inline constexpr double kOriginTolerance = 1e-6;      // | v + omega x origin | (m)

}  // namespace helix::config
