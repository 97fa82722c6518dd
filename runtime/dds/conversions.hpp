// Conversions between the controller's plain types (types/motion_types.hpp) and the
// types fastddsgen generates from idl/. The DDS thread and the clients use them; the loop
// never sees a generated type. Conversions from the wire refuse only what the plain type
// cannot hold (counts above kMaxJoints, kMaxWalls or kMaxTrajectoryPoints, enum values out of
// range) and say why; every number it can hold, non-finite ones too, is the controller's to
// judge, with the limits, the joint count and the reach (controller/request_validation.hpp).
#pragma once

#include <cstdint>
#include <string>

#include "helix/msg/ControllerStatus.h"
#include "helix/msg/JointCommand.h"
#include "helix/msg/JointState.h"
#include "helix/msg/MotionReply.h"
#include "helix/msg/MotionRequest.h"
#include "helix/msg/TrajectoryRequest.h"
#include "types/motion_names.hpp"
#include "types/motion_types.hpp"
#include "types/trajectory_payload.hpp"

namespace helix::dds {

using runtime::ControllerState;
using runtime::ControllerStatus;
using runtime::IkMethod;
using runtime::JointCommandSample;
using runtime::JointStateSample;
using runtime::MotionReply;
using runtime::MotionRequest;
using runtime::Reason;
using runtime::ReplyKind;
using runtime::RequestKind;

// Request ids from here on are helixd's own (the requests it makes of ROS 2 trajectories); a
// client picks its ids below, and helixd rejects a client's request with one of its own.
inline constexpr uint32_t kFirstDaemonRequestId = 0xF0000000u;

void to_idl(const JointStateSample& in, uint64_t stamp_monotonic_ns, msg::JointState& out);
bool from_idl(const msg::JointState& in, JointStateSample& out);  // false: count > kMaxJoints
void to_idl(const JointCommandSample& in, uint64_t stamp_monotonic_ns, msg::JointCommand& out);
bool from_idl(const msg::JointCommand& in, JointCommandSample& out);

struct BridgeCounters {
  uint64_t dropped_samples = 0;
  uint64_t rejected_requests = 0;
  uint64_t refused_requests = 0;  // by Fast DDS: the request reader's history was full
  uint64_t ros2_trajectories_refused = 0;
  uint64_t ros2_trajectories_superseded = 0;  // replaced by the next one, or stopped
};
void to_idl(const ControllerStatus& in, const BridgeCounters& counters,
            msg::ControllerStatus& out);
void from_idl(const msg::ControllerStatus& in, ControllerStatus& out, BridgeCounters& counters);

void to_idl(const MotionReply& in, msg::MotionReply& out);
void from_idl(const msg::MotionReply& in, MotionReply& out);

void to_idl(const MotionRequest& in, msg::MotionRequest& out);
// false, with why filled, when the request cannot be represented.
bool from_idl(const msg::MotionRequest& in, MotionRequest& out, Reason& why);

// execute_trajectory: the request's id and speed scale with its waypoints (in.trajectory).
void to_idl(const MotionRequest& in, msg::TrajectoryRequest& out);
// The request (kind execute_trajectory, trajectory pointing to `points`) and its waypoints;
// false, with why, for a count beyond the payload.
bool from_idl(const msg::TrajectoryRequest& in, runtime::TrajectoryPayload& points, MotionRequest& out, Reason& why);

// NUL-terminated copy, truncated to fit.
void set_reason(Reason& reason, const std::string& text);
std::string reason_text(const Reason& reason);

// The enum names live with the types (types/motion_names.hpp); re-exported here for the
// bridge's users.
using runtime::parse_ik_method;
using runtime::to_string;

// CLOCK_MONOTONIC in ns: the stamp the latency measurements compare (same host).
uint64_t monotonic_now_ns();

}  // namespace helix::dds
