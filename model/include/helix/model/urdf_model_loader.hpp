// Reads the serial chain between two links of a URDF file (liburdfdom) into a RobotDescription:
// the space screw axes S_i and the home pose M of the tip link, per-joint limits from <limit>,
// and as tools every link fixed to the tip. Either the chain is valid and a description is
// returned, or an InputError names the file, the element (e.g. "joint[panda_joint3]/axis") and
// its line.
//
// What is read, and how (URDF spec, wiki.ros.org/urdf/XML/joint):
// - The chain is the path from the tip link up to the base link. Links and joints that are not
//   on it (fingers, sensors, other branches) are ignored; fixed joints on it are folded into
//   the links.
// - Joint frames: parent link frame * origin (xyz, then fixed-axis rpy: R = Rz(y) Ry(p) Rx(r)).
//   A revolute or continuous joint turns about its axis (normalised: the spec asks for a unit
//   vector, files often give e.g. "0 0 2" or rounded components) through the joint frame's
//   origin: S = [w; -w x p]; a prismatic joint slides along it: S = [0; w].
// - Limits: revolute and prismatic joints need <limit lower upper velocity> (lower below upper,
//   velocity positive); continuous joints have no position limit (q from -inf to +inf, and
//   JointDescription::continuous says so) but still need a velocity limit.
// - Refused on the chain: mimic joints (their motion is not a joint of their own), floating and
//   planar joints, more than kMaxModelJoints moving joints.
// - Tools: the tip link itself (the default tool) and every link reached from it through fixed
//   joints only (e.g. panda_hand, panda_hand_tcp, tool0), as offsets from the tip.
//
// Line numbers: liburdfdom reports problems by message only (through console_bridge), so the
// file is also read with tinyxml2, which keeps each element's line; problems liburdfdom finds
// are given the line of the joint or link its message names.
#pragma once

#include <string>

#include "helix/kinematics/robot_description.hpp"

namespace helix::config {

// base_link empty: the URDF's root link. tip_link must be given.
RobotDescription load_urdf_model(const std::string& file, const std::string& base_link,
                                 const std::string& tip_link);

// True when the file is named *.urdf or its first non-blank character is '<': a URDF (XML) file,
// not helix's YAML. By name first, so a .urdf that is not XML is told so rather than read as YAML.
bool is_urdf_file(const std::string& file);

}  // namespace helix::config
