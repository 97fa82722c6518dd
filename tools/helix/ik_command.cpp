// `helix ik --batch`: inverse kinematics for one target pose per stdin line (16 numbers, T
// row-major), one answer line per target: ok|fail STATUS ITERATIONS POS_ERR ROT_ERR q1 ... qN.
// --method analytic (panda-like and ur-like arms): the closed form, the solution nearest the
// seed (over q7's range, or at --q7); with --all, every branch instead: branch K ok|fail STATUS
// q1 ... qN, eight lines a target.
#include <cstdio>
#include <iostream>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "cli_common.hpp"
#include "commands.hpp"
#include "helix/planners/ik_analytic.hpp"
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
  std::optional<double> q7;
  bool all = false;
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

Mat4 target_from(const std::vector<double>& values) {
  Mat4 T_sd;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T_sd(r, c) = values[static_cast<size_t>(4 * r + c)];
  }
  return T_sd;
}

template <int N>
void solve_lines_analytic(const IkAnalytic<N>& ik, const ArmModel<N>& model, const IkCommandOptions& o,
                          const JointVector<N>& q_seed) {
  const double q7 = o.q7 ? *o.q7 : (ik.free_joint() >= 0 ? q_seed(ik.free_joint()) : 0.0);
  for_each_batch_line(std::cin, 16, "T", [&](int, const std::vector<double>& values) {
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
  (void)model;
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
    if (o.method != "analytic" && (o.all || o.q7)) {
      throw InputError("<command line>", 0, o.all ? "--all" : "--q7", "only with --method analytic");
    }
    if (o.method == "analytic") {
      const IkAnalytic<N> ik(model);
      if (!ik.available()) {
        throw InputError(robot.source, 0, "joints",
                         "no closed-form IK for this arm (" + detect_arm_family(model).detail + "); use --method best");
      }
      if (o.q7 && ik.free_joint() < 0) {
        throw InputError("<command line>", 0, "--q7", "this arm has no free joint (six joints)");
      }
      if (o.q7 && !std::isfinite(*o.q7)) throw InputError("<command line>", 0, "--q7", "not a finite number");
      solve_lines_analytic<N>(ik, model, o, q_seed);
    } else if (o.method == "newton") {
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
  ik->add_option("--method", options->method,
                 "solver: best (limits, restarts; closed-form start on panda-like and ur-like arms), analytic "
                 "(closed form only), or the seed's newton, transpose, redundancy, dls")
      ->check(CLI::IsMember({"newton", "transpose", "redundancy", "dls", "best", "analytic"}))
      ->capture_default_str();
  ik->add_option("--q7", options->q7, "analytic: solve at this q7 (rad) instead of searching q7's range");
  ik->add_flag("--all", options->all,
               "analytic: print every branch at --q7 (default: the seed's q7), 'branch K ok|fail STATUS q1 ... qN'");
  ik->add_option("--seed", options->seed, "start configuration q1 ... qN in radians (default: middle of the joint ranges)")
      ->expected(1, 64);
  ik->add_flag("--batch", options->batch, "read targets from stdin ('#' starts a comment)");
  ik->callback([options] { run(*options); });
}

}  // namespace helix::cli
