// Where a robot model comes from: helix's YAML model file, or a URDF file and the two links
// that bound the chain in it. The tools take either with the same options.
#pragma once

#include <string>

#include "helix/kinematics/robot_description.hpp"

namespace helix::config {

struct ModelSource {
  std::string file;       // YAML or URDF, told apart by the content (a URDF starts with '<')
  std::string base_link;  // URDF only; empty: the URDF's root link
  std::string tip_link;   // URDF only; required there
};

// Either the whole model is valid or an InputError names the file, line and element.
RobotDescription load_model(const ModelSource& source);

}  // namespace helix::config
