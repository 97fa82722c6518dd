// `helix reach`: the chapter 3 tool-tip controllers on the command line, with an optional
// per-iteration trace CSV for the plots.
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>
#include <vector>

#include "cli_common.hpp"
#include "common/cli_exit.hpp"
#include "helix/io/atomic_file.hpp"
#include "commands.hpp"
#include "helix/planners/tool_tip_controller.hpp"

namespace helix::cli {
namespace {

constexpr int kMaxWalls = 16;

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
// Written atomically (helix/io/atomic_file.hpp): no half-written file, never over a symbolic
// link, a replaced file keeps its permissions.
template <typename Row>
void write_trace(const std::string& file, const std::vector<Row>& rows, int count, int joints, int walls) {
  std::ostringstream out;
  {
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
  }
  io::write_file_atomically(file, out.str());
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

}  // namespace

void register_reach_command(CLI::App& app) {
  auto o = std::make_shared<ReachOptions>();
  CLI::App* sub = app.add_subcommand(
      "reach", "chapter 3 tool-tip controller: move the tool tip to a goal (QP steps, joint limits, walls)");
  o->model.tool = "cylinder";
  add_model_options(*sub, o->model);
  sub->add_option("--goal", o->goal, "goal point x y z (m)")->expected(3)->required();
  sub->add_flag("--keep-axis", o->keep_axis, "also keep the tool axis (seed 3.7, eta = 0.1, line search)");
  sub->add_option("--wall", o->walls,
                  "virtual wall nx ny nz px py pz: allowed side n . (p - p_wall) >= 0 (repeatable)")
      ->expected(6);
  sub->add_option("--start", o->start, "start configuration q1 ... qN in radians (default seed q0)");
  sub->add_option("--max-iterations", o->max_iterations, "iteration budget")->capture_default_str()->check(CLI::Range(1, 100000));
  sub->add_option("--trace", o->trace, "write the per-iteration trace CSV here");
  sub->callback([o] {
    const RobotDescription robot = load_model(o->model);
    bool converged = false;
    with_arm_model(robot, o->model.tool, [&](const auto& model) {
      constexpr int N = std::decay_t<decltype(model)>::kJoints;
      converged = run_reach<N>(*o, model);
    });
    if (!converged) throw CLI::RuntimeError(kExitFailed);  // ran, but did not reach the goal
  });
}

}  // namespace helix::cli
