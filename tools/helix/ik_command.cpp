// `helix ik --batch`: inverse kinematics for one target pose per stdin line (16 numbers, T
// row-major), one answer line per target: ok|fail STATUS ITERATIONS POS_ERR ROT_ERR q1 ... qN.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "commands.hpp"
#include "helix/planners/ik_best.hpp"
#include "helix/planners/ik_dls.hpp"
#include "helix/planners/ik_newton.hpp"
#include "helix/planners/ik_redundancy.hpp"
#include "helix/planners/ik_transpose.hpp"

namespace helix::cli {
namespace {

struct IkCommandOptions {
  ModelOptions model;
  std::string method = "best";
  std::vector<double> seed;
  bool batch = false;
};

template <int N>
void print_result(const IkResult<N>& r) {
  std::printf("%s %s %d %s %s %s\n", r.status == IkStatus::kConverged ? "ok" : "fail", to_string(r.status),
              r.iterations, format_number(r.position_error_m).c_str(),
              format_number(r.orientation_error_rad).c_str(), join_numbers(r.q.data(), N).c_str());
}

template <int N, typename Solver>
void solve_lines(Solver& solver, const JointVector<N>& q_seed) {
  for_each_batch_line(std::cin, 16, "T", [&](int, const std::vector<double>& values) {
    Mat4 T_sd;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) T_sd(r, c) = values[static_cast<size_t>(4 * r + c)];
    }
    print_result<N>(solver.solve(T_sd, q_seed));
    std::fflush(stdout);  // a failing later line must not hide the answers before it
  });
}

void run(const IkCommandOptions& o) {
  if (!o.batch) throw InputError("<command line>", 0, "--batch", "helix ik reads targets from stdin: give --batch");
  const RobotDescription robot = load_model(o.model);
  with_arm_model(robot, o.model.tool, [&](const auto& model) {
    constexpr int N = std::decay_t<decltype(model)>::kJoints;
    JointVector<N> q_seed = 0.5 * (model.q_min_rad + model.q_max_rad);  // default: mid-range
    if (!o.seed.empty()) {
      const std::vector<double> q = joint_values(o.seed, N, false, "--seed");
      for (int i = 0; i < N; ++i) q_seed(i) = q[static_cast<size_t>(i)];
    }
    if (o.method == "newton") {
      IkNewton<N> solver(model);
      solve_lines<N>(solver, q_seed);
    } else if (o.method == "transpose") {
      IkTranspose<N> solver(model);
      solve_lines<N>(solver, q_seed);
    } else if (o.method == "redundancy") {
      IkRedundancy<N> solver(model);
      solve_lines<N>(solver, q_seed);
    } else if (o.method == "dls") {
      IkDls<N> solver(model);
      solve_lines<N>(solver, q_seed);
    } else {
      IkBest<N> solver(model);
      solve_lines<N>(solver, q_seed);
    }
  });
}

}  // namespace

void register_ik_command(CLI::App& app) {
  auto options = std::make_shared<IkCommandOptions>();
  CLI::App* ik = app.add_subcommand(
      "ik", "inverse kinematics, one target per stdin line (16 numbers, T row-major); prints "
            "'ok|fail STATUS ITERATIONS POS_ERR ROT_ERR q1 ... qN' per target");
  add_model_options(*ik, options->model);
  ik->add_option("--method", options->method, "solver: best (limits, restarts) or the seed's newton, transpose, redundancy, dls")
      ->check(CLI::IsMember({"newton", "transpose", "redundancy", "dls", "best"}))
      ->capture_default_str();
  ik->add_option("--seed", options->seed, "start configuration q1 ... qN in radians (default: middle of the joint ranges)")
      ->expected(1, 64);
  ik->add_flag("--batch", options->batch, "read targets from stdin ('#' starts a comment)");
  ik->callback([options] { run(*options); });
}

}  // namespace helix::cli
