// Where a robot model comes from: helix's YAML model file, or a URDF file and the two links
// that bound the chain in it. load_model is the one way in: the tools take either file with
// the same options; helixd.yaml names the format by its key instead (robot_model: FILE for
// YAML, robot_model: {urdf: FILE, ...} for URDF).
#pragma once

#include <string>

#include "helix/kinematics/robot_description.hpp"

namespace helix::config {

struct ModelSource {
  // kByContent: a file named *.urdf or starting with '<' is a URDF, anything else helix's YAML.
  // kYaml, kUrdf: the file is read as that format whatever it holds (a file of the other one
  // fails as malformed).
  enum class Format { kByContent, kYaml, kUrdf };

  std::string file;         // YAML or URDF
  std::string base_link{};  // URDF only; empty: the URDF's root link
  std::string tip_link{};   // URDF only; required there
  Format format = Format::kByContent;
};

// Either the whole model is valid or an InputError names the file, line and element.
RobotDescription load_model(const ModelSource& source);

}  // namespace helix::config
