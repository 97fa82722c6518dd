// One QP step of the chapter 3 controller (d): keep the tool axis, one virtual wall, the
// seed's backward reach from q0 with the cylinder tool. Each benchmark iteration is one step();
// the reach restarts from q0 when it converges (start() is not timed), so the samples cover
// every step of the reach. Each step is timed with steady_clock into a preallocated buffer;
// mean and p99 (nearest-rank over all samples of the run) are reported as counters.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "helix/model/model_source.hpp"
#include "helix/planners/tool_tip_controller.hpp"

namespace {

using helix::JointVector;
using helix::ReachStatus;
using helix::Vec3;

void BM_QpStepKeepAxisWall(benchmark::State& state) {
  const helix::RobotDescription robot = helix::config::load_model({.file = HELIX_DEFAULT_CONFIG});
  const helix::ArmModel<7> model = helix::make_arm_model<7>(robot, "cylinder");
  helix::ToolTipSettings settings;
  settings.keep_axis = true;
  helix::ToolTipController<7, 8> controller(model, settings);
  JointVector<7> q0;
  q0 << 0.0, 0.0, 0.0, -std::numbers::pi / 2.0, 0.0, std::numbers::pi / 2.0, 0.0;
  const Vec3 goal(-0.4, 0.3, 0.6);
  const helix::VirtualWall wall{Vec3(0.5, std::sqrt(3.0) / 2.0, 0.0), Vec3(-0.2, 0.0, 0.0)};
  const std::span<const helix::VirtualWall> walls(&wall, 1);

  std::vector<double> samples_us;
  samples_us.reserve(1 << 22);
  ReachStatus status = controller.start(q0, goal, walls);
  long steps_per_reach = 0;
  long reaches = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    status = controller.step();
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(status);
    if (samples_us.size() < samples_us.capacity()) {
      samples_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    ++steps_per_reach;
    if (status != ReachStatus::kRunning) {
      if (status != ReachStatus::kConverged) {
        state.SkipWithError("the backward reach did not converge");
        break;
      }
      ++reaches;
      state.PauseTiming();
      controller.start(q0, goal, walls);
      state.ResumeTiming();
    }
  }
  if (samples_us.empty()) return;
  double sum = 0.0;
  for (double s : samples_us) sum += s;
  std::vector<double> sorted = samples_us;
  std::sort(sorted.begin(), sorted.end());
  const size_t rank = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(sorted.size())));
  state.counters["mean_us"] = sum / static_cast<double>(samples_us.size());
  state.counters["median_us"] = sorted[sorted.size() / 2];
  state.counters["p99_us"] = sorted[std::max<size_t>(rank, 1) - 1];
  state.counters["max_us"] = sorted.back();
  state.counters["samples"] = static_cast<double>(samples_us.size());
  state.counters["steps_per_reach"] = reaches > 0 ? static_cast<double>(steps_per_reach) / static_cast<double>(reaches) : 0.0;
}
BENCHMARK(BM_QpStepKeepAxisWall)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
