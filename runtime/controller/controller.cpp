#include "controller/controller.hpp"

namespace helix::runtime {

const char* category_name(int category) {
  switch (category) {
    case kCategoryIdle: return "idle";
    case kCategoryMoveJoints: return "move_joints";
    case kCategoryMovePose: return "move_pose";
    case kCategoryMovePoint: return "move_point";
    case kCategoryStop: return "stop";
    case kCategoryHold: return "hold";
    case kCategoryRecover: return "recover";
    case kCategoryFault: return "fault";
    case kCategoryExecuteTrajectory: return "execute_trajectory";
    case kCategoryMoveLinear: return "move_linear";
  }
  return "unknown";
}

}  // namespace helix::runtime
