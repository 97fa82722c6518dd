// Reads a joint trajectory file for `helixctl run-trajectory FILE.csv`:
//
//   # comments and blank lines anywhere
//   t,q1,q2,...,qN[,dq1..dqN][,ddq1..ddqN]      header; t optional (without it: untimed)
//   0.5,0.1,0.2,...                               one waypoint a line
//
// Times in s from the start, positions in rad, velocities rad/s, accelerations rad/s^2.
// Either the whole file is valid or an InputError names the file, the line and the column of
// the first problem (a bad cell, a wrong count of cells, a non-finite value, a time not after
// the previous one, too many rows, a header not of this form).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "helix/input_error.hpp"
#include "helix/planners/joint_trajectory.hpp"
#include "types/trajectory_payload.hpp"

namespace helix::config {

inline constexpr int kMaxTrajectoryRows = 256;  // JointTrajectory's capacity
inline constexpr size_t kMaxTrajectoryFileBytes = 4 * 1024 * 1024;

struct TrajectoryCsvRow {
  int line = 0;             // in the file, 1-based
  double t_s = 0.0;         // 0 when untimed
  std::vector<double> q;    // N
  std::vector<double> dq;   // N, or empty without velocity columns
  std::vector<double> ddq;  // N, or empty without acceleration columns
};

struct TrajectoryCsv {
  std::string file;
  int joint_count = 0;
  bool timed = false;
  bool has_velocities = false;
  bool has_accelerations = false;
  std::vector<TrajectoryCsvRow> rows;
};

// expected_joints > 0: the header must have exactly that many joints (the arm's).
TrajectoryCsv read_trajectory_csv(const std::string& file, int expected_joints = 0);

// The rows as an execute_trajectory request's waypoints (row k is waypoint k + 1 in a refusal).
void to_payload(const TrajectoryCsv& csv, runtime::TrajectoryPayload& out);

// The rows as the waypoints of `out` (cleared first); row k is waypoint k, so a refusal's
// segment k names the file's line rows[k].line. Throws InputError when the file's joint count
// is not N.
template <int N, int MaxPoints>
void to_waypoints(const TrajectoryCsv& csv, JointTrajectory<N, MaxPoints>& out) {
  if (csv.joint_count != N) {
    throw InputError(csv.file, 1, "q" + std::to_string(csv.joint_count),
                     "the file has " + std::to_string(csv.joint_count) + " joints; the arm has " + std::to_string(N));
  }
  out.clear();
  for (const TrajectoryCsvRow& row : csv.rows) {
    JointWaypoint<N> w;
    w.q = Eigen::Map<const Eigen::Matrix<double, N, 1>>(row.q.data());
    if (csv.has_velocities) w.dq = Eigen::Map<const Eigen::Matrix<double, N, 1>>(row.dq.data());
    if (csv.has_accelerations) w.ddq = Eigen::Map<const Eigen::Matrix<double, N, 1>>(row.ddq.data());
    if (csv.timed) w.time_from_start_s = row.t_s;
    if (out.push_back(w) != TrajectoryStatus::kOk) {
      throw InputError(csv.file, row.line, "row", "more than " + std::to_string(MaxPoints) + " waypoints");
    }
  }
}

}  // namespace helix::config
