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
  int joint_count = 0;
  bool timed = false;
  bool has_velocities = false;
  bool has_accelerations = false;
  std::vector<TrajectoryCsvRow> rows;
};

// expected_joints > 0: the header must have exactly that many joints (the arm's).
TrajectoryCsv read_trajectory_csv(const std::string& file, int expected_joints = 0);

}  // namespace helix::config
