// The motion CSV that `helix traj --csv FILE` writes and `helix plot traj` reads: a header
//   t,q1,...,qN,dq1,...,dqN,ddq1,...,ddqN
// or a helixd log (`helixd --log`: tick,time_s,state,request,q1..qN,qcmd1..qcmdN,...), whose
// commanded positions are read as the motion (it starts at rest).
// then one row per command period from t = 0 (the start) to the first period at or after the
// end (exactly the target). Reading finds columns by name; a missing column or a bad number is
// an InputError naming the line.
#pragma once

#include <string>
#include <vector>

namespace helix::cli {

struct TrajRow {
  double t = 0.0;
  std::vector<double> q, dq, ddq;
};

// Written atomically (helix/io/atomic_file.hpp): never a half-written file, never over a
// symbolic link, a replaced file keeps its permissions.
void write_traj_csv(const std::string& file, const std::vector<TrajRow>& rows);

// The rows and the joint count (columns q1, q2, ... up to the first missing one).
std::vector<TrajRow> read_traj_csv(const std::string& file, int& joint_count);

// A helixd log's ticks: time, measured and commanded positions.
struct LogRow {
  double t = 0.0;
  std::vector<double> q, qcmd;
};
std::vector<LogRow> read_helixd_log(const std::string& file, int& joint_count);

}  // namespace helix::cli
