// `helix ik`'s work on a fixed-size arm, instantiated once per joint count
// (see with_arm_model in cli_common.hpp).
#pragma once

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "helix/planners/ik_analytic.hpp"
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
  std::vector<double> T;  // one target from the command line (without --batch)
  bool batch = false;
  std::optional<double> q7;
  bool all = false;
};

template <int N>
void print_result(const IkResult<N>& r) {
  std::printf("%s %s %d %s %s %s\n", r.status == IkStatus::kConverged ? "ok" : "fail", to_string(r.status),
              r.iterations, format_number(r.position_error_m).c_str(),
              format_number(r.orientation_error_rad).c_str(), join_numbers(r.q.data(), N).c_str());
}

inline Mat4 target_from(const std::vector<double>& values) {
  Mat4 T_sd;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T_sd(r, c) = values[static_cast<size_t>(4 * r + c)];
  }
  return T_sd;
}

template <int N, typename Solver>
void solve_lines(std::istream& in, Solver& solver, const JointVector<N>& q_seed) {
  for_each_batch_line(in, 16, "T", [&](int, const std::vector<double>& values) {
    print_result<N>(solver.solve(target_from(values), q_seed));
    std::fflush(stdout);  // a failing later line must not hide the answers before it
  });
}

template <int N>
void solve_lines_analytic(std::istream& in, const IkAnalytic<N>& ik, const IkCommandOptions& o,
                          const JointVector<N>& q_seed) {
  const double q7 = o.q7 ? *o.q7 : (ik.free_joint() >= 0 ? q_seed(ik.free_joint()) : 0.0);
  for_each_batch_line(in, 16, "T", [&](int, const std::vector<double>& values) {
    const Mat4 T_sd = target_from(values);
    AnalyticBranchSet<N> set;
    if (o.all || o.q7) ik.solve(T_sd, q7, q_seed, set);
    if (o.all) {
      for (int k = 0; k < AnalyticBranchSet<N>::kBranches; ++k) {
        const AnalyticBranch<N>& b = set.branch[static_cast<size_t>(k)];
        std::printf("branch %d %s %s %s\n", k, b.status == BranchStatus::kOk ? "ok" : "fail",
                    set.valid_input ? to_string(b.status) : "invalid_input", join_numbers(b.q.data(), N).c_str());
      }
      std::fflush(stdout);
      return;
    }
    IkResult<N> r;
    r.q = q_seed;
    r.position_error_m = r.orientation_error_rad = std::numeric_limits<double>::quiet_NaN();
    bool reachable = false;
    if (o.q7) {
      double best = std::numeric_limits<double>::infinity();
      for (const AnalyticBranch<N>& b : set.branch) {
        reachable = reachable || b.status == BranchStatus::kOk || b.status == BranchStatus::kOutsideLimits;
        if (b.status != BranchStatus::kOk || (b.q - q_seed).squaredNorm() >= best) continue;
        best = (b.q - q_seed).squaredNorm();
        r.q = b.q;
        r.position_error_m = b.position_error_m;
        r.orientation_error_rad = b.orientation_error_rad;
        r.status = IkStatus::kConverged;
      }
    } else {
      const AnalyticSolution<N> a = ik.nearest(T_sd, q_seed);
      reachable = a.reachable;
      if (a.found) {
        r.q = a.q;
        r.position_error_m = a.position_error_m;
        r.orientation_error_rad = a.orientation_error_rad;
        r.status = IkStatus::kConverged;
      }
    }
    if (r.status != IkStatus::kConverged) {
      const bool valid = is_rigid_transform(T_sd, 1e-6);
      r.status = !valid ? IkStatus::kInvalidInput : reachable ? IkStatus::kJointLimit : IkStatus::kUnreachable;
    }
    print_result<N>(r);
    std::fflush(stdout);
  });
}

template <int N>
void run_ik(const IkCommandOptions& o, const ArmModel<N>& model) {
  JointVector<N> q_seed = mid_range(model);  // default
  if (!o.seed.empty()) {
    const std::vector<double> q = joint_values(o.seed, N, false, "--seed");
    for (int i = 0; i < N; ++i) q_seed(i) = q[static_cast<size_t>(i)];
  }
  // One target from the command line is read as a batch of one line: the same answer line.
  std::istringstream given(join_numbers(o.T.data(), o.T.size()));
  std::istream& in = o.batch ? std::cin : given;
  if (o.method != "analytic" && (o.all || o.q7)) {
    throw InputError("<command line>", 0, o.all ? "--all" : "--q7", "only with --method analytic");
  }
  if (o.method == "analytic") {
    const IkAnalytic<N> ik(model);
    if (!ik.available()) {
      throw InputError(o.model.file, 0, "joints",
                       "no closed-form IK for this arm (" + detect_arm_family(model).detail + "); use --method best");
    }
    if (o.q7 && ik.free_joint() < 0) {
      throw InputError("<command line>", 0, "--q7", "this arm has no free joint (six joints)");
    }
    if (o.q7 && !std::isfinite(*o.q7)) throw InputError("<command line>", 0, "--q7", "not a finite number");
    solve_lines_analytic<N>(in, ik, o, q_seed);
  } else if (o.method == "newton") {
    IkNewton<N> solver(model);
    solve_lines<N>(in, solver, q_seed);
  } else if (o.method == "transpose") {
    IkTranspose<N> solver(model);
    solve_lines<N>(in, solver, q_seed);
  } else if (o.method == "redundancy") {
    IkRedundancy<N> solver(model);
    solve_lines<N>(in, solver, q_seed);
  } else if (o.method == "dls") {
    IkDls<N> solver(model);
    solve_lines<N>(in, solver, q_seed);
  } else {
    IkBest<N> solver(model);
    solve_lines<N>(in, solver, q_seed);
  }
}

}  // namespace helix::cli::ik

// PREFIX `template`: the definition for N (a translation unit of its own per count, generated by
// tools/CMakeLists.txt); `extern template`: everywhere else.
#define HELIX_IK_ARM(PREFIX, N) PREFIX void helix::cli::ik::run_ik<N>(const helix::cli::ik::IkCommandOptions&, const helix::ArmModel<N>&);
HELIX_FOR_EACH_JOINT_COUNT(HELIX_IK_ARM, extern template)
