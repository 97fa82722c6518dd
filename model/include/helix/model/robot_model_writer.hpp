// Writes a RobotDescription as helix's YAML model (the format config/panda.yaml is in), with
// every number to 17 significant digits, so that loading the file gives the same model to the
// last bit (`helix model import` turns a URDF into such a file).
#pragma once

#include <string>

#include "helix/kinematics/robot_description.hpp"

namespace helix::config {

// `origin_note` becomes the file's first comment line (where the model came from).
std::string robot_model_yaml(const RobotDescription& robot, const std::string& origin_note);

}  // namespace helix::config
