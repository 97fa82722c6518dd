// The plain data the controller exchanges with the outside world (DDS bridge, script runner,
// tests). Fixed-size so they can cross the lock-free queues without allocating; the DDS bridge
// converts them to and from the generated IDL types, which never reach the controller.
#pragma once

#include <array>
#include <cstdint>

#include "types/request_kinds.hpp"

namespace helix::runtime {

inline constexpr int kMaxJoints = 8;   // joint count of the largest arm a sample can carry
inline constexpr int kMaxWalls = 8;    // virtual walls per move_point request
inline constexpr int kReasonLength = 160;

using Reason = std::array<char, kReasonLength>;  // NUL-terminated text

// Smallest speed_scale a move takes: below it a move would last over a thousand times its
// full-speed duration (a typo, not a wish: 1e-300 was once accepted and never finished).
inline constexpr double kMinSpeedScale = 1e-3;

enum class IkMethod : uint8_t { kNewton, kTranspose, kRedundancy, kDls, kBest };

struct TrajectoryPayload;  // types/trajectory_payload.hpp

struct Wall {
  std::array<double, 3> normal{};  // allowed side: normal . (p - point) >= 0
  std::array<double, 3> point{};
};

struct MotionRequest {
  uint32_t id = 0;
  RequestKind kind = RequestKind::kHold;
  uint8_t joint_count = 0;                    // move_joints: length of q_target
  std::array<double, kMaxJoints> q_target{};  // move_joints, rad
  double speed_scale = 1.0;                   // (0, 1], fraction of the velocity limits
  std::array<double, 16> T_target{};          // move_pose, move_linear: row-major 4x4
  IkMethod ik_method = IkMethod::kBest;       // move_pose
  std::array<double, 3> p_goal{};             // move_point, m
  bool keep_axis = false;                     // move_point
  uint8_t wall_count = 0;
  std::array<Wall, kMaxWalls> walls{};
  // execute_trajectory: the waypoints, owned by whoever delivered the request (ControllerIo)
  // and valid until its next poll_request; the controller copies them when it accepts.
  const TrajectoryPayload* trajectory = nullptr;
};

enum class ReplyKind : uint8_t { kAccepted, kRejected, kCompleted, kFailed };

struct MotionReply {
  uint32_t request_id = 0;
  ReplyKind kind = ReplyKind::kAccepted;
  Reason reason{};
  // kFailed because a later request took over (preempted, or stopped by stop): the request
  // was not refused. Not on the wire (the reason says so); the DDS side counts such ROS 2
  // trajectories apart from the refused ones.
  bool superseded = false;
};

enum class ControllerState : uint8_t { kIdle, kMoving, kHolding, kFault };

// One tick of a joint stream: q and dq of joint_count joints. The arm's measured state and the
// loop's command are the same shape, so they are one type under the two names the code reads.
struct JointSample {
  uint64_t sequence = 0;
  double time_s = 0.0;
  uint8_t joint_count = 0;
  std::array<double, kMaxJoints> q{};
  std::array<double, kMaxJoints> dq{};
};
using JointStateSample = JointSample;    // measured: the arm's q and dq
using JointCommandSample = JointSample;  // commanded: the loop's q and its backward-difference dq

struct LoopStatistics {
  uint64_t ticks = 0;
  uint64_t overruns = 0;
  uint64_t log_records_dropped = 0;  // per-tick log (helixd --log) rows dropped: queue full
  double wakeup_latency_p50_us = 0.0;
  double wakeup_latency_p99_us = 0.0;
  double wakeup_latency_max_us = 0.0;
  double compute_p50_us = 0.0;
  double compute_p99_us = 0.0;
  double compute_max_us = 0.0;
};

struct ControllerStatus {
  uint64_t sequence = 0;
  double time_s = 0.0;
  ControllerState state = ControllerState::kIdle;
  uint32_t active_request_id = 0;  // 0: none
  double distance_to_go = 0.0;     // rad (joint moves) or m (point moves)
  Reason fault_reason{};
  uint64_t enforcer_cuts = 0;      // commands the limit enforcer changed so far (0 in normal runs)
  LoopStatistics loop;
  // Ticks of the command stream sent to the arm that Franka's own checks would refuse
  // (backward-difference velocity, acceleration or jerk beyond the model's published limits,
  // or a motion begun while not at rest; helix FrankaSignalCheck). 0 in normal runs.
  uint64_t signal_violations = 0;
};

}  // namespace helix::runtime
