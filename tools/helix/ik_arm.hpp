// `helix ik`'s work on a fixed-size arm, instantiated once per joint count (arm_instances.hpp).
#pragma once

#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "helix/planners/ik_best.hpp"
#include "helix/planners/ik_dls.hpp"
#include "helix/planners/ik_newton.hpp"
#include "helix/planners/ik_redundancy.hpp"
#include "helix/planners/ik_transpose.hpp"

namespace helix::cli::ik {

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

template <int N>
void run_ik(const IkCommandOptions& o, const ArmModel<N>& model) {
  JointVector<N> q_seed = mid_range(model);  // default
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
}

}  // namespace helix::cli::ik
