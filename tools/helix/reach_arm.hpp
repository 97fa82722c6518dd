// `helix reach`'s work on a fixed-size arm, instantiated once per joint count
// (see with_arm_model in cli_common.hpp).
#pragma once

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <numbers>
#include <vector>

#include "cli_common.hpp"
#include "helix/planners/tool_tip_controller.hpp"

namespace helix::cli::reach {

inline constexpr int kMaxWalls = 16;

struct ReachOptions {
  ModelOptions model;
  std::vector<double> goal;
  bool keep_axis = false;
  std::vector<std::vector<double>> walls;  // nx ny nz px py pz
  std::vector<double> start;
  int max_iterations = 100;
  std::string trace;
};

// The trace CSV (the plots read it; keep the columns stable):
//   iteration,q1..qN,tip_x,tip_y,tip_z,axis_x,axis_y,axis_z,distance_to_goal,axis_change,
//   wall1_distance,...   (iteration 0 = the start)
// Written to a temporary file in the same directory, then renamed: no half-written file.
template <typename Row>
void write_trace(const std::string& file, const std::vector<Row>& rows, int count, int joints, int walls) {
  const std::string tmp = file + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    if (!out) throw InputError(file, 0, "--trace", "cannot write " + tmp);
    out << "iteration";
    for (int i = 1; i <= joints; ++i) out << ",q" << i;
    out << ",tip_x,tip_y,tip_z,axis_x,axis_y,axis_z,distance_to_goal,axis_change";
    for (int k = 1; k <= walls; ++k) out << ",wall" << k << "_distance";
    out << "\n";
    for (int r = 0; r < count; ++r) {
      const Row& row = rows[static_cast<size_t>(r)];
      out << row.iteration;
      for (int i = 0; i < joints; ++i) out << "," << format_number(row.q(i));
      for (int i = 0; i < 3; ++i) out << "," << format_number(row.tip(i));
      for (int i = 0; i < 3; ++i) out << "," << format_number(row.axis(i));
      out << "," << format_number(row.distance_to_goal) << "," << format_number(row.axis_change);
      for (int k = 0; k < walls; ++k) out << "," << format_number(row.wall_distance[static_cast<size_t>(k)]);
      out << "\n";
    }
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError(file, 0, "--trace", "write failed");
    }
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(file, 0, "--trace", "cannot rename " + tmp + " to " + file);
  }
}

template <int N>
bool run_reach(const ReachOptions& o, const ArmModel<N>& model) {
  if (o.goal.size() != 3) throw InputError("<command line>", 0, "--goal", "expected x y z");
  const Vec3 goal(o.goal[0], o.goal[1], o.goal[2]);
  std::vector<VirtualWall> walls;
  for (const auto& w : o.walls) {
    if (w.size() != 6) throw InputError("<command line>", 0, "--wall", "expected nx ny nz px py pz");
    walls.push_back({Vec3(w[0], w[1], w[2]), Vec3(w[3], w[4], w[5])});
  }
  if (static_cast<int>(walls.size()) > kMaxWalls) {
    throw InputError("<command line>", 0, "--wall", "at most " + std::to_string(kMaxWalls) + " walls");
  }
  JointVector<N> q0;
  if (o.start.empty()) {
    if (N != 7) throw InputError("<command line>", 0, "--start", "the default start is the Panda's q0; give --start");
    q0.setZero();
    q0(3) = -std::numbers::pi / 2.0;  // q0 = [0, 0, 0, -pi/2, 0, pi/2, 0] (seed 3.2)
    q0(5) = std::numbers::pi / 2.0;
  } else {
    const std::vector<double> v = joint_values(o.start, N, false, "--start");
    for (int i = 0; i < N; ++i) q0(i) = v[static_cast<size_t>(i)];
  }
  ToolTipSettings settings;
  settings.keep_axis = o.keep_axis;
  settings.max_iterations = o.max_iterations;
  auto controller = std::make_unique<ToolTipController<N, kMaxWalls>>(model, settings);
  using Row = typename ToolTipController<N, kMaxWalls>::TraceRow;
  std::vector<Row> rows(static_cast<size_t>(std::max(0, o.max_iterations)) + 1);
  controller->set_trace(rows);
  const ReachResult<N> r = controller->run(q0, goal, walls);
  const int wall_count = static_cast<int>(walls.size());
  for (int k = 0; k < controller->trace_size(); ++k) {
    const Row& row = rows[static_cast<size_t>(k)];
    std::printf("iteration %3d  distance_to_goal %.6f  axis_change %.6f", row.iteration, row.distance_to_goal,
                row.axis_change);
    for (int w = 0; w < wall_count; ++w) std::printf("  wall%d %.6f", w + 1, row.wall_distance[static_cast<size_t>(w)]);
    std::printf("\n");
  }
  const ReachState<N>& s = r.state;
  std::printf("status %s after %d iterations (%s%s)\n", to_string(r.status), r.iterations,
              o.keep_axis ? "keep axis" : "position", wall_count ? ", walls" : "");
  std::printf("tip  %.6f %.6f %.6f\n", s.tip.x(), s.tip.y(), s.tip.z());
  std::printf("axis %.6f %.6f %.6f\n", s.axis.x(), s.axis.y(), s.axis.z());
  std::printf("q   ");
  for (int i = 0; i < N; ++i) std::printf(" %.6f", s.q(i));
  std::printf("\n");
  if (!o.trace.empty()) write_trace(o.trace, rows, controller->trace_size(), N, wall_count);
  return r.status == ReachStatus::kConverged;
}

}  // namespace helix::cli::reach

// PREFIX `template`: the definition for N (a translation unit of its own per count, generated by
// tools/CMakeLists.txt); `extern template`: everywhere else.
#define HELIX_REACH_ARM(PREFIX, N) PREFIX bool helix::cli::reach::run_reach<N>(const helix::cli::reach::ReachOptions&, const helix::ArmModel<N>&);
HELIX_FOR_EACH_JOINT_COUNT(HELIX_REACH_ARM, extern template)
