// Reads the trace CSV that `helix reach --trace FILE.csv` writes: a header
//   iteration,q1,...,qN,tip_x,tip_y,tip_z,axis_x,axis_y,axis_z,distance_to_goal,axis_change,
//   wall1_distance,...
// then one row per iteration (0 = the start). Columns are found by name, so extra columns are
// ignored; a missing column or a bad number is an InputError naming the line.
#pragma once

#include <string>
#include <vector>

#include "helix/kinematics/lie_group.hpp"

namespace helix::cli {

struct TraceRow {
  int iteration = 0;
  std::vector<double> q;
  Vec3 tip;
  Vec3 axis;
  double distance_to_goal = 0.0;
  double axis_change = 0.0;
  std::vector<double> wall_distance;  // one per wall column, in file order
};

struct Trace {
  int joint_count = 0;
  std::vector<TraceRow> rows;
};

Trace read_trace_csv(const std::string& file);

}  // namespace helix::cli
