// Waypoint trajectories and the straight line on the Panda's FCI limits (config/panda-fci.yaml,
// after libfranka's margins): what a tick pays to sample them (JointTrajectory::at, including
// the ticks where a generator segment begins and its profile is computed; LinearPath::s_at +
// pose_at + deviation), and the set-up work before a motion (an untimed 256-waypoint plan, a
// check at 1 kHz). Each call is timed with steady_clock into a preallocated buffer; p50, p99
// (nearest rank) and max are counters. No KDL peer: KDL has neither.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "helix/model/model_source.hpp"
#include "helix/planners/generator_limits.hpp"
#include "helix/planners/joint_trajectory.hpp"
#include "helix/planners/linear_path.hpp"

namespace {

using helix::JointVector;
using helix::JointWaypoint;
using Trajectory = helix::JointTrajectory<7>;

struct Setup {
  helix::OtgLimits<7> limits;
  JointVector<7> q_min, q_max;
  helix::OtgState<7> start;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    const helix::ArmModel<7> model = helix::make_arm_model<7>(
        helix::config::load_model({.file = HELIX_SOURCE_DIR "/config/panda-fci.yaml"}));
    s.limits = helix::generator_limits(model, "panda-fci.yaml");
    s.q_min = model.q_min_rad;
    s.q_max = model.q_max_rad;
    s.start.q = 0.5 * (s.q_min + s.q_max);
    return s;
  }();
  return s;
}

// 256 waypoints on a seeded drifting walk inside the ranges: timed (quintic, 0.1-0.3 s apart,
// slow enough to pass the checks) or untimed.
std::unique_ptr<Trajectory> make_walk(bool timed) {
  const Setup& s = setup();
  auto tr = std::make_unique<Trajectory>();
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  JointVector<7> q = s.start.q;
  double t = 0.0;
  for (int k = 0; k < Trajectory::kMaxPoints; ++k) {
    for (int i = 0; i < 7; ++i) q(i) = std::clamp(q(i) + 0.05 * u(rng), s.q_min(i) + 0.1, s.q_max(i) - 0.1);
    JointWaypoint<7> w;
    w.q = q;
    if (timed) {
      t += 0.2 + 0.1 * u(rng);
      w.time_from_start_s = t;
      w.dq = JointVector<7>::Zero();
      w.ddq = JointVector<7>::Zero();
    }
    tr->push_back(w);
  }
  if (!tr->plan(s.start, s.limits, s.q_min, s.q_max).ok()) return nullptr;
  return tr;
}

void report(benchmark::State& state, std::vector<double>& samples_us) {
  if (samples_us.empty()) return;
  std::sort(samples_us.begin(), samples_us.end());
  const size_t rank = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(samples_us.size()))) - 1;
  state.counters["p50_us"] = samples_us[samples_us.size() / 2];
  state.counters["p99_us"] = samples_us[rank];
  state.counters["max_us"] = samples_us.back();
}

// One at() per 1 kHz tick, over the whole trajectory again and again.
void sample_every_tick(benchmark::State& state, const Trajectory& tr) {
  std::vector<double> samples_us;
  samples_us.reserve(1 << 22);
  double t = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tr.at(t));
    const auto t1 = std::chrono::steady_clock::now();
    if (samples_us.size() < samples_us.capacity()) {
      samples_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    t = t + 1e-3 > tr.duration() ? 0.0 : t + 1e-3;
  }
  report(state, samples_us);
}

void BM_TrajectorySampleUntimed256(benchmark::State& state) {
  const auto tr = make_walk(false);
  if (!tr) return state.SkipWithError("plan failed");
  sample_every_tick(state, *tr);
}
BENCHMARK(BM_TrajectorySampleUntimed256);

void BM_TrajectorySampleQuintic256(benchmark::State& state) {
  const auto tr = make_walk(true);
  if (!tr) return state.SkipWithError("plan failed");
  sample_every_tick(state, *tr);
}
BENCHMARK(BM_TrajectorySampleQuintic256);

// The dearest tick: each call samples a segment other than the last call's, so every one
// computes that segment's profile (what the first tick of each untimed segment pays).
void BM_TrajectorySegmentChangeUntimed256(benchmark::State& state) {
  const auto tr = make_walk(false);
  if (!tr) return state.SkipWithError("plan failed");
  std::vector<double> samples_us;
  samples_us.reserve(1 << 22);
  int k = 0;
  for (auto _ : state) {
    const double t = 0.5 * ((k == 0 ? 0.0 : tr->waypoint_time(k - 1)) + tr->waypoint_time(k));
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tr->at(t));
    const auto t1 = std::chrono::steady_clock::now();
    if (samples_us.size() < samples_us.capacity()) {
      samples_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    k = (k + 1) % tr->size();
  }
  report(state, samples_us);
}
BENCHMARK(BM_TrajectorySegmentChangeUntimed256);

// Set-up: timing 256 untimed waypoints (one generator plan per segment), then checking every
// 1 kHz tick of the result.
void BM_TrajectoryPlanUntimed256(benchmark::State& state) {
  const Setup& s = setup();
  auto tr = make_walk(false);
  if (!tr) return state.SkipWithError("plan failed");
  for (auto _ : state) benchmark::DoNotOptimize(tr->plan(s.start, s.limits, s.q_min, s.q_max));
  state.counters["trajectory_s"] = tr->duration();
}
BENCHMARK(BM_TrajectoryPlanUntimed256)->Unit(benchmark::kMillisecond);

void BM_TrajectoryCheckUntimed256(benchmark::State& state) {
  const Setup& s = setup();
  const auto tr = make_walk(false);
  if (!tr) return state.SkipWithError("plan failed");
  for (auto _ : state) benchmark::DoNotOptimize(tr->check(s.limits, s.q_min, s.q_max, 1e-3));
  state.counters["ticks"] = std::ceil(tr->duration() / 1e-3);
}
BENCHMARK(BM_TrajectoryCheckUntimed256)->Unit(benchmark::kMillisecond);

// The straight line's share of a tick: s(t), the pose there, the deviation of a pose from it.
void BM_LinearPathTick(benchmark::State& state) {
  helix::LinearPath path;
  const helix::Mat4 T0 = helix::make_transform(helix::exp3(helix::Vec3(0.3, -0.2, 0.1)), helix::Vec3(0.4, 0.1, 0.5));
  const helix::Mat4 T1 = helix::make_transform(helix::exp3(helix::Vec3(-0.5, 0.4, 1.2)), helix::Vec3(0.5, -0.3, 0.3));
  if (path.plan(T0, T1, helix::CartesianLimits::franka(), 0.5) != helix::LinearPathStatus::kOk) {
    return state.SkipWithError("plan failed");
  }
  std::vector<double> samples_us;
  samples_us.reserve(1 << 22);
  double t = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double s = path.s_at(t).s;
    const helix::Mat4 T = path.pose_at(s);
    benchmark::DoNotOptimize(path.deviation(T, s));
    const auto t1 = std::chrono::steady_clock::now();
    if (samples_us.size() < samples_us.capacity()) {
      samples_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    t = t + 1e-3 > path.duration() ? 0.0 : t + 1e-3;
  }
  report(state, samples_us);
}
BENCHMARK(BM_LinearPathTick);

}  // namespace

BENCHMARK_MAIN();
