// What every motion kind (joint move, pose move, point move, stop; one file each) shares:
// the tick it is given and the status it returns. A motion is begun from a request, then
// stepped once a tick from the commanded state (controller/commanded_state.hpp; its first step
// plans from it): it proposes the next commanded q within the bounds of the context (the limit
// enforcer still checks it) and says how it stands. The controller
// holds the active one in a std::variant (controller/motion_variant.hpp): a new kind is a new
// file and one entry there. Real-time safe: no allocation, no I/O.
#pragma once

#include <cstdint>

#include "controller/limit_enforcer.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"
#include "types/motion_types.hpp"

namespace helix::runtime {

enum class MotionStatus : uint8_t {
  kRunning,    // more ticks to come
  kArrived,    // q_next is the goal: the controller holds it until the arm settles there (a
               // reason filled on arrival is a note for the completion reply)
  kCompleted,  // done now (a stop at rest)
  kFailed,     // cannot go on: the reason is filled; the controller brakes to rest
};

// One tick, as the motion sees it.
template <int N>
struct MotionTick {
  const JointVector<N>& q;         // the last command
  const JointVector<N>& dq;        // its velocity (backward difference)
  const OtgState<N>& state;        // the commanded state a motion begins from (commanded_state.hpp)
  const OtgLimits<N>& otg;         // velocity, acceleration and jerk limits the generators plan with
  const JointVector<N>& q_meas;    // the arm's measured q this tick
  const JointLimits<N>& limits;    // the enforcer's
  double dt;
};

}  // namespace helix::runtime
