// The jerk-limited trajectory generator on the Panda's FCI limits (config/panda-fci.yaml, after
// libfranka's margins): a new 7-joint calculation (plan), a per-tick evaluation (at), and a
// plan from the current state every tick (what a controller replanning each tick pays).
// Problems are seeded random: starts inside the range, half at rest, half moving inside the
// limits; targets anywhere in the range. Each calculation is timed with steady_clock into a
// preallocated buffer; mean and p99 (nearest rank over all samples of the run) are counters.
// There is no KDL peer: KDL has no jerk-limited online generator.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "helix/model/model_source.hpp"
#include "helix/planners/generator_limits.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"

namespace {

using helix::JointVector;
using helix::JerkLimitedTrajectory;
using helix::OtgLimits;
using helix::OtgState;
using helix::OtgStatus;

struct Problem {
  OtgState<7> start;
  JointVector<7> target;
};

struct Setup {
  OtgLimits<7> limits;
  JointVector<7> q_min, q_max;
  std::vector<Problem> problems;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    const helix::ArmModel<7> model = helix::make_arm_model<7>(
        helix::config::load_model({.file = HELIX_SOURCE_DIR "/config/panda-fci.yaml"}));
    s.limits = helix::generator_limits(model, "panda-fci.yaml");
    s.q_min = model.q_min_rad;
    s.q_max = model.q_max_rad;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int n = 0; n < 4096; ++n) {
      Problem p;
      for (int i = 0; i < 7; ++i) {
        const double lo = s.q_min(i) + 0.3, hi = s.q_max(i) - 0.3;
        p.start.q(i) = lo + (hi - lo) * unit(rng);
        p.target(i) = lo + (hi - lo) * unit(rng);
        if (n % 2) {
          const double V = s.limits.v_max(i), A = s.limits.a_max(i), J = s.limits.j_max(i);
          do {
            p.start.dq(i) = 0.5 * V * (2.0 * unit(rng) - 1.0);
            p.start.ddq(i) = A * (2.0 * unit(rng) - 1.0);
          } while (std::abs(p.start.dq(i) + p.start.ddq(i) * std::abs(p.start.ddq(i)) / (2.0 * J)) > V);
        }
      }
      s.problems.push_back(p);
    }
    return s;
  }();
  return s;
}

void report(benchmark::State& state, std::vector<double>& samples_us) {
  if (samples_us.empty()) return;
  double sum = 0.0;
  for (double x : samples_us) sum += x;
  std::sort(samples_us.begin(), samples_us.end());
  const size_t rank = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(samples_us.size()))) - 1;
  state.counters["mean_us"] = sum / static_cast<double>(samples_us.size());
  state.counters["p50_us"] = samples_us[samples_us.size() / 2];
  state.counters["p99_us"] = samples_us[rank];
  state.counters["max_us"] = samples_us.back();
}

// One new plan of 7 joints (with the position range check), a different problem each time.
void BM_OtgCalculation7(benchmark::State& state) {
  const Setup& s = setup();
  JerkLimitedTrajectory<7> tr;
  std::vector<double> samples_us;
  samples_us.reserve(1 << 22);
  size_t n = 0;
  for (auto _ : state) {
    const Problem& p = s.problems[n++ % s.problems.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const OtgStatus status = tr.plan(p.start, p.target, s.limits, s.q_min, s.q_max);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(status);
    if (status != OtgStatus::kOk && status != OtgStatus::kPositionLimitExceeded) {
      state.SkipWithError("a plan failed");
      break;
    }
    if (samples_us.size() < samples_us.capacity()) {
      samples_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  }
  report(state, samples_us);
}
BENCHMARK(BM_OtgCalculation7);

// One sample (q, dq, ddq, jerk of 7 joints) of a planned motion, stepping a 1 kHz tick.
void BM_OtgEvaluation7(benchmark::State& state) {
  const Setup& s = setup();
  JerkLimitedTrajectory<7> tr;
  size_t n = 0;
  double t = 0.0;
  tr.plan(s.problems[0].start, s.problems[0].target, s.limits);
  for (auto _ : state) {
    if (t > tr.duration()) {
      state.PauseTiming();
      const Problem& p = s.problems[++n % s.problems.size()];
      tr.plan(p.start, p.target, s.limits);
      t = 0.0;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(tr.at(t));
    t += 1e-3;
  }
}
BENCHMARK(BM_OtgEvaluation7);

// A plan from the current command every tick along one motion (replanning; timed per plan).
void BM_OtgReplanEveryTick7(benchmark::State& state) {
  const Setup& s = setup();
  JerkLimitedTrajectory<7> tr;
  std::vector<double> samples_us;
  samples_us.reserve(1 << 22);
  size_t n = 0;
  const Problem* p = &s.problems[0];
  OtgState<7> x = p->start;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const OtgStatus status = tr.plan(x, p->target, s.limits);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(status);
    if (samples_us.size() < samples_us.capacity()) {
      samples_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    const helix::OtgSample<7> next = tr.at(1e-3);
    x.q = next.q;
    x.dq = next.dq;
    x.ddq = next.ddq;
    if (tr.duration() <= 1e-3) {
      p = &s.problems[++n % s.problems.size()];
      x = p->start;
    }
  }
  report(state, samples_us);
}
BENCHMARK(BM_OtgReplanEveryTick7);

}  // namespace

BENCHMARK_MAIN();
