// What every motion kind (joint move, pose move, point move, stop, ...; one file each) shares:
// the set-up it is begun with, the tick it is given and the status it returns. Each motion
// type names the request kind it serves (`static constexpr RequestKind kKind`, a row of
// types/request_kinds.hpp) and is built from (request, MotionSetup). It is then stepped once a
// tick from the commanded state (controller/commanded_state.hpp; its first step plans from
// it): it proposes the next commanded q within the bounds of the tick (the limit enforcer
// still checks it) and says how it stands. The controller holds the active one in a
// std::variant (controller/motion_variant.hpp): a new kind is a new file and one entry there.
// Real-time safe: no allocation, no I/O.
#pragma once

#include <cstdint>

#include "controller/limit_enforcer.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"
#include "types/motion_types.hpp"

namespace helix {
struct CartesianLimits;  // helix/planners/linear_path.hpp
}
namespace helix::config {
struct DaemonConfig;
}

namespace helix::runtime {

enum class MotionStatus : uint8_t {
  kRunning,    // more ticks to come
  kArrived,    // q_next is the goal: the controller holds it until the arm settles there (a
               // reason filled on arrival is a note for the completion reply)
  kCompleted,  // done now (a stop at rest)
  kFailed,     // cannot go on: the reason is filled; the controller brakes to rest
};

// What a motion may be begun with, besides its request: the same for every kind, so the
// controller begins any kind the same way (motion_variant.hpp's begin_motion). The off-loop
// planning state lives in the controller, which outlives its motions.
template <int N>
class LinearPlanning;
template <int N>
class TrajectoryPlanning;
struct TrajectoryPayload;
class ControllerIo;

template <int N>
struct MotionSetup {
  const ArmModel<N>& model;  // the arm with the enforcer's position band: what IK and QP see
  const config::DaemonConfig& config;
  const JointVector<N>& q_now;  // the last command
  const CartesianLimits& cartesian_limits;
  LinearPlanning<N>& linear_planning;
  TrajectoryPlanning<N>& trajectory_planning;
  TrajectoryPayload& trajectory_points;  // the controller's copy of execute_trajectory's waypoints
  ControllerIo& io;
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
