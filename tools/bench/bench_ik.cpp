// The TRAC-IK protocol on the Panda (or any 6- or 7-joint arm: --model, a YAML model or a URDF
// with --base/--tip), helix's solvers and KDL's side by side in one run: `count` seeded random
// configurations uniform inside the joint limits (continuous joints: in [-pi, pi]), targets =
// their FK, every solver seeded at the middle of the joint ranges (continuous joints: 0), success = position
// error < 1e-5 m and rotation error < 1e-5 rad with the solution inside the limits, budget 5 ms per target.
// Prints a markdown table. A plain executable (not Google Benchmark): each solve is timed once,
// and the distribution (median, p99) is the result.
//
// Times are this thread's CPU time per solve (CLOCK_THREAD_CPUTIME_ID).
// How the 5 ms budget is applied:
//   best             its own time budget (thread CPU time inside solve()), plus iteration caps;
//                    on the Panda it starts from the closed form (ik_analytic.hpp);
//   best, iterative  the same with the closed form switched off (use_analytic = false);
//   analytic         the q7 search for the closed-form solution nearest the seed, alone;
//   one branch set   every branch at one q7 (the target's true q7), each verified by FK: the
//                    per-call cost of the closed form itself (success: some branch inside the
//                    limits);
//   newton, dls      "as they are": no restarts, no limits, 100 iterations, tolerance 1e-6;
//                    a solve over 5 ms would count as a failure (none come close);
//   KDL NR_JL, LMA   an iteration cap (NR_JL maxiter, LMA maxiter; KDL has no clock), AND any
//                    solve whose measured time exceeds 5 ms is counted as a failure (its time
//                    is still reported as measured, so the mean is not flattered either way).
//                    NR_JL: ChainFkSolverPos_recursive + ChainIkSolverVel_pinv, eps 1e-5.
//
// Two builds in one executable: this file (helix's solvers, the timing loop, the success check
// with helix's FK) is compiled with the project's flags (native by default); KDL is called only
// from kdl_ik_runner.cpp, compiled generic like Debian's libkdl, through plain doubles (row-major
// poses, joint values). Why: compiled native as one file, KDL's LMA solver aborted in CartToJnt
// with "double free or corruption". Under AVX, Eigen's heap alignment (EIGEN_DEFAULT_ALIGN_BYTES)
// stays 32 even with EIGEN_MAX_ALIGN_BYTES=16, so a native Eigen::internal::aligned_malloc
// offsets its pointers; the executable exported its copy of that weak function, libkdl's calls
// bound to it, and libkdl's inlined free (plain free, generic build) freed the offset pointer.
// Hence also hidden visibility for bench_ik (tools/bench/CMakeLists.txt): helix's solvers here
// still instantiate that function natively, and libkdl must keep its own.
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/model/model_source.hpp"
#include "helix/planners/ik_analytic.hpp"
#include "helix/planners/ik_best.hpp"
#include "helix/planners/ik_dls.hpp"
#include "helix/planners/ik_newton.hpp"
#include "kdl_ik_runner.hpp"
#include "z_chain_frames.hpp"

namespace {

using namespace helix;
constexpr double kSuccessTolerance = 1e-5;
constexpr double kBudgetUs = 5000.0;

struct Row {
  std::string name;
  std::vector<double> times_us;
  int successes = 0;
};

// Thread CPU time: the machine is shared (2 cores, parallel builds), and wall time would charge
// preemption to whichever solver was running.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// What reading thread_cpu_us() twice costs with nothing between (the median of many empty
// intervals): on a VM it is a system call of about a microsecond, as much as a closed-form
// solve, so it is subtracted from every timed call (each solver alike) and printed.
double timer_overhead_us() {
  std::vector<double> empty(2001);
  for (double& v : empty) {
    const double start = thread_cpu_us();
    v = thread_cpu_us() - start;
  }
  std::nth_element(empty.begin(), empty.begin() + 1000, empty.end());
  return empty[1000];
}

template <int kN>
bool success(const ArmModel<kN>& model, const Mat4& T_sd, const JointVector<kN>& q) {
  if (!q.allFinite() || !within_limits(model, q)) return false;
  double position_error = 0.0;
  double rotation_error = 0.0;
  pose_errors(fk(model, q), T_sd, position_error, rotation_error);
  return position_error < kSuccessTolerance && rotation_error < kSuccessTolerance;
}

bench::RowMajorPose to_row_major(const Mat4& T) {
  bench::RowMajorPose out{};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out[static_cast<size_t>(4 * r + c)] = T(r, c);
  }
  return out;
}

Mat4 from_row_major(const bench::RowMajorPose& T) {
  Mat4 out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out(r, c) = T[static_cast<size_t>(4 * r + c)];
  }
  return out;
}

template <int kN>
std::vector<double> to_std(const JointVector<kN>& q) {
  return {q.data(), q.data() + kN};
}

// solve(k) answers target k; every solver sees the same targets in the same order.
template <int kN, typename Solve>
Row run(const std::string& name, const ArmModel<kN>& model, const std::vector<Mat4>& targets, double overhead_us,
        Solve&& solve) {
  Row row;
  row.name = name;
  row.times_us.reserve(targets.size());
  for (size_t k = 0; k < targets.size(); ++k) {
    const double start = thread_cpu_us();
    const JointVector<kN> q = solve(k);
    const double us = std::max(0.0, thread_cpu_us() - start - overhead_us);
    row.times_us.push_back(us);
    if (us <= kBudgetUs && success(model, targets[k], q)) ++row.successes;
  }
  return row;
}

void print(const std::vector<Row>& rows, size_t count) {
  std::printf("| solver | success %% | mean us | median us | p99 us |\n");
  std::printf("|---|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    std::vector<double> t = r.times_us;
    std::sort(t.begin(), t.end());
    double mean = 0.0;
    for (double v : t) mean += v;
    mean /= static_cast<double>(t.size());
    const double median = t[t.size() / 2];
    const double p99 = t[std::min(t.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(t.size())))];
    std::printf("| %s | %.2f | %.1f | %.1f | %.1f |\n", r.name.c_str(),
                100.0 * r.successes / static_cast<double>(count), mean, median, p99);
  }
}

double mean_of(const Row& r) {
  double mean = 0.0;
  for (double v : r.times_us) mean += v;
  return mean / static_cast<double>(r.times_us.size());
}

}  // namespace

template <int kN>
int run_protocol(const ArmModel<kN>& model, size_t count, int kdl_nr_jl_iterations, int kdl_lma_iterations) {
  std::mt19937_64 rng(20261212);
  JointVector<kN> lower, upper;
  sampling_range(model, lower, upper);
  std::vector<Mat4> targets;
  std::vector<double> true_q7;
  targets.reserve(count);
  for (size_t k = 0; k < count; ++k) {
    JointVector<kN> q;
    for (int i = 0; i < kN; ++i) q(i) = std::uniform_real_distribution<double>(lower(i), upper(i))(rng);
    targets.push_back(fk(model, q));
    true_q7.push_back(q(kN - 1));
  }
  const JointVector<kN> q_mid = mid_range(model);

  const double overhead_us = timer_overhead_us();
  std::vector<Row> rows;
  {
    IkBestOptions options;
    options.time_budget_us = kBudgetUs;
    options.budget_in_thread_cpu_time = true;
    IkBest<kN> solver(model, options);
    rows.push_back(
        run("helix best", model, targets, overhead_us, [&](size_t k) { return solver.solve(targets[k], q_mid).q; }));
    options.use_analytic = false;
    IkBest<kN> iterative(model, options);
    rows.push_back(run("helix best, iterative only", model, targets, overhead_us,
                       [&](size_t k) { return iterative.solve(targets[k], q_mid).q; }));
  }
  const IkAnalytic<kN> analytic(model);
  if (analytic.available()) {
    const bool q7_free = analytic.free_joint() >= 0;  // panda-like; a ur-like arm has no free joint
    rows.push_back(run(q7_free ? "helix analytic (q7 search, nearest the seed)" : "helix analytic (nearest the seed)",
                       model, targets, overhead_us, [&](size_t k) {
      const AnalyticSolution<kN> a = analytic.nearest(targets[k], q_mid);
      return a.found ? a.q : q_mid;
    }));
    AnalyticBranchSet<kN> set;
    rows.push_back(run(q7_free ? "helix analytic, one branch set (true q7)" : "helix analytic, first branch inside the limits",
                       model, targets, overhead_us, [&](size_t k) {
      analytic.solve(targets[k], true_q7[k], q_mid, set);
      for (const auto& b : set.branch) {
        if (b.status == BranchStatus::kOk) return b.q;
      }
      return q_mid;
    }));
  }
  IkOptions as_they_are;
  as_they_are.tolerance = 1e-6;
  as_they_are.max_iterations = 100;
  {
    IkNewton<kN> solver(model, as_they_are);
    rows.push_back(run("helix newton (seed 1.6)", model, targets, overhead_us,
                       [&](size_t k) { return solver.solve(targets[k], q_mid).q; }));
  }
  {
    IkDls<kN> solver(model, as_they_are);
    rows.push_back(run("helix dls (seed 1.17)", model, targets, overhead_us,
                       [&](size_t k) { return solver.solve(targets[k], q_mid).q; }));
  }

  bench::KdlIkSettings kdl_settings;
  for (const Mat4& A : bench::z_chain_frames(model)) kdl_settings.z_chain_frames.push_back(to_row_major(A));
  kdl_settings.q_min_rad = to_std<kN>(model.q_min_rad);
  kdl_settings.q_max_rad = to_std<kN>(model.q_max_rad);
  kdl_settings.q_init_rad = to_std<kN>(q_mid);
  kdl_settings.nr_jl_max_iterations = static_cast<unsigned>(kdl_nr_jl_iterations);
  kdl_settings.lma_max_iterations = kdl_lma_iterations;
  bench::KdlIkRunner kdl(kdl_settings);
  // The chain must reproduce helix's pose, or the comparison means nothing.
  if (!(from_row_major(kdl.fk(std::span<const double>(q_mid.data(), kN))) - fk(model, q_mid)).isZero(1e-12)) {
    std::fprintf(stderr, "bench_ik: the KDL chain does not reproduce helix's FK\n");
    return 1;
  }
  // Converted once, outside the timed solves (helix's solvers take the Mat4 targets as they are).
  std::vector<bench::RowMajorPose> kdl_targets;
  kdl_targets.reserve(count);
  for (const Mat4& T : targets) kdl_targets.push_back(to_row_major(T));
  rows.push_back(run("KDL ChainIkSolverPos_NR_JL", model, targets, overhead_us, [&](size_t k) {
    JointVector<kN> q;
    kdl.solve_nr_jl(kdl_targets[k], std::span<double>(q.data(), kN));
    return q;
  }));
  rows.push_back(run("KDL ChainIkSolverPos_LMA", model, targets, overhead_us, [&](size_t k) {
    JointVector<kN> q;
    kdl.solve_lma(kdl_targets[k], std::span<double>(q.data(), kN));
    return q;
  }));

  std::printf(
      "TRAC-IK protocol, %s (%d joints), %zu targets, tool %s, budget %.0f us, KDL NR_JL maxiter %d, "
      "LMA maxiter %d\n",
      model.name.c_str(), kN, count, model.tool_name.c_str(), kBudgetUs, kdl_nr_jl_iterations,
      kdl_lma_iterations);
  std::printf("thread CPU clock: %.2f us a reading pair, subtracted from every call\n\n", overhead_us);
  print(rows, count);
  auto row_named = [&](const std::string& name) -> const Row* {
    for (const Row& r : rows) {
      if (r.name == name) return &r;
    }
    return nullptr;
  };
  const double nr_jl = mean_of(*row_named("KDL ChainIkSolverPos_NR_JL"));
  const double lma = mean_of(*row_named("KDL ChainIkSolverPos_LMA"));
  std::printf("\nmean time KDL NR_JL / solver (KDL LMA / solver):\n");
  for (const Row& r : rows) {
    if (r.name.rfind("KDL", 0) == 0) continue;
    std::printf("  %s: %.1fx (%.1fx)\n", r.name.c_str(), nr_jl / mean_of(r), lma / mean_of(r));
  }
  return 0;
}

int main(int argc, char** argv) {
  CLI::App app{"IK benchmark on the TRAC-IK protocol: helix best/newton/dls vs KDL NR_JL/LMA"};
  size_t count = 10000;
  config::ModelSource source{HELIX_DEFAULT_CONFIG, "", ""};
  std::string tool;
  int kdl_nr_jl_iterations = 300;
  int kdl_lma_iterations = 500;
  app.add_option("--count", count, "number of random targets")->capture_default_str();
  app.add_option("--model,--config", source.file, "robot model: helix's YAML model or a URDF")
      ->capture_default_str();
  app.add_option("--base", source.base_link, "URDF: the chain's base link (default: the root link)");
  app.add_option("--tip", source.tip_link, "URDF: the chain's tip link");
  app.add_option("--tool", tool, "tool (default: the model's default tool)");
  app.add_option("--kdl-nr-jl-maxiter", kdl_nr_jl_iterations, "KDL NR_JL iteration cap")
      ->capture_default_str();
  app.add_option("--kdl-lma-maxiter", kdl_lma_iterations, "KDL LMA iteration cap")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (count == 0) count = 1;

  try {
    const RobotDescription robot = config::load_model(source);
    switch (robot.joints.size()) {
      case 6:
        return run_protocol<6>(make_arm_model<6>(robot, tool), count, kdl_nr_jl_iterations,
                               kdl_lma_iterations);
      case 7:
        return run_protocol<7>(make_arm_model<7>(robot, tool), count, kdl_nr_jl_iterations,
                               kdl_lma_iterations);
      default:
        std::fprintf(stderr, "bench_ik: the protocol is for 6- and 7-joint arms; %s has %zu joints\n",
                     source.file.c_str(), robot.joints.size());
        return 2;
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "bench_ik: %s\n", e.what());
    return 2;
  }
}
