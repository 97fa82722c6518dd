// The seed's chapter 3 reach cases (3.2.1-3.2.3): goal point and virtual wall, for plots.
#pragma once

#include <string>

#include "helix/input_error.hpp"
#include "helix/kinematics/lie_group.hpp"

namespace helix::cli {

// The chapter 3 tool: the cylinder whose tip the controllers move.
inline constexpr const char* kReachTool = "cylinder";

// The plane normal . p = offset (unit normal); the allowed side is normal . p >= offset.
struct Wall {
  Vec3 normal;
  double offset = 0.0;
};

struct ReachCase {
  std::string title;
  Vec3 p_goal;
  Wall wall;
};

// Wall normals point to the goal's side of each seed wall: z = 0.29, x - z = -0.5 and
// x/2 + sqrt(3)/2 y = -0.1.
inline ReachCase reach_case(const std::string& name) {
  if (name == "forward") return {"Forward reach", Vec3(0.75, 0.0, 0.3), {Vec3(0, 0, 1), 0.29}};
  if (name == "side") {
    return {"Side reach", Vec3(0.0, 0.5, 0.3), {Vec3(1, 0, -1).normalized(), -0.5 / std::sqrt(2.0)}};
  }
  if (name == "backward") {
    return {"Backward reach", Vec3(-0.4, 0.3, 0.6), {Vec3(0.5, std::sqrt(3.0) / 2.0, 0), -0.1}};
  }
  throw InputError("<command line>", 0, "--case", "expected forward, side or backward, got '" + name + "'");
}

}  // namespace helix::cli
