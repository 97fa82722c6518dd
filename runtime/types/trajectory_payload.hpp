// The waypoints of an execute_trajectory request, as plain fixed-size data: what the DDS
// bridge and the script runner hand the controller beside the request (a MotionRequest points
// to it; far too large to travel inside every request slot).
#pragma once

#include <array>
#include <cstdint>

#include "types/motion_types.hpp"

namespace helix::runtime {

inline constexpr int kMaxTrajectoryPoints = 256;  // JointTrajectory's capacity
// A larger tolerance would let a trajectory skip whole parts of the path it was given.
inline constexpr double kMaxBlendTolerance_rad = 0.5;

struct TrajectoryPayload {
  using Row = std::array<double, kMaxJoints>;
  uint16_t point_count = 0;  // 0: an empty trajectory, which stops
  uint8_t joint_count = 0;
  bool has_times = false;          // time_from_start on every point (timed) or on none
  bool has_velocities = false;
  bool has_accelerations = false;  // only with velocities
  // Untimed, positions only: interior waypoints passed within this (rad, each joint) instead of
  // exactly (planners' trajectory_blend.hpp); 0: exactly.
  double blend_tolerance_rad = 0.0;
  std::array<double, kMaxTrajectoryPoints> time_from_start_s{};
  std::array<Row, kMaxTrajectoryPoints> q{};    // rad
  std::array<Row, kMaxTrajectoryPoints> dq{};   // rad/s
  std::array<Row, kMaxTrajectoryPoints> ddq{};  // rad/s^2
};

// Copies the points in use (not the whole capacity: the copy is on the loop's tick).
inline void copy_points(const TrajectoryPayload& from, TrajectoryPayload& to) {
  to.point_count = from.point_count;
  to.joint_count = from.joint_count;
  to.has_times = from.has_times;
  to.has_velocities = from.has_velocities;
  to.has_accelerations = from.has_accelerations;
  to.blend_tolerance_rad = from.blend_tolerance_rad;
  const size_t n = from.point_count <= kMaxTrajectoryPoints ? from.point_count : kMaxTrajectoryPoints;
  for (size_t k = 0; k < n; ++k) {
    to.time_from_start_s[k] = from.time_from_start_s[k];
    to.q[k] = from.q[k];
    to.dq[k] = from.dq[k];
    to.ddq[k] = from.ddq[k];
  }
}

}  // namespace helix::runtime
