#include "loop/fixed_rate_loop.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace helix::runtime {
namespace {

constexpr int64_t kPeriod = 1'000'000;  // 1 kHz

// A task that records what the loop told it and can pretend to compute for a while.
class RecordingTask : public LoopTask {
 public:
  explicit RecordingTask(SimulatedClock& clock) : clock_(clock) {}
  int update(const TickContext& c) override {
    ticks.push_back(c.tick);
    times.push_back(c.time_s);
    streaks.push_back(c.counters->consecutive_overruns);
    const size_t k = ticks.size() - 1;
    if (k < compute_ns.size()) clock_.advance_ns(compute_ns[k]);
    return static_cast<int>(k % 3);
  }
  std::vector<int64_t> compute_ns;
  std::vector<uint64_t> ticks;
  std::vector<double> times;
  std::vector<int> streaks;

 private:
  SimulatedClock& clock_;
};

TEST(FixedRateLoop, RunsOnAbsoluteDeadlinesOfTheSimulatedClock) {
  SimulatedClock clock(5'000);
  FixedRateLoop loop(clock, kPeriod);
  RecordingTask task(clock);
  StopFlag stop;
  EXPECT_EQ(loop.run(task, stop, 100), 100u);
  ASSERT_EQ(task.ticks.size(), 100u);
  for (size_t k = 0; k < 100; ++k) {
    EXPECT_EQ(task.ticks[k], k);
    EXPECT_DOUBLE_EQ(task.times[k], static_cast<double>(k) * 1e-3);
  }
  EXPECT_EQ(loop.counters().ticks, 100u);
  EXPECT_EQ(loop.counters().overruns, 0u);
  EXPECT_EQ(loop.counters().wakeup_latency.max_ns(), 0);
  EXPECT_EQ(loop.counters().compute_by_category[0].total() + loop.counters().compute_by_category[1].total() +
                loop.counters().compute_by_category[2].total(),
            100u);
}

TEST(FixedRateLoop, CountsOverrunsAndSkipsMissedDeadlines) {
  SimulatedClock clock;
  FixedRateLoop loop(clock, kPeriod);
  RecordingTask task(clock);
  // Tick 2 computes for 2.5 periods: ends after two more deadlines, which are skipped.
  task.compute_ns = {100, 100, 2'500'000, 100, 1'200'000, 1'200'000, 100};
  StopFlag stop;
  loop.run(task, stop, 7);
  EXPECT_EQ(loop.counters().overruns, 3u);
  EXPECT_EQ(loop.counters().missed_deadlines, 2u + 1u + 1u);
  // Tick 3 starts at the first deadline after tick 2 ended (t = 5 ms, not 3 ms).
  EXPECT_DOUBLE_EQ(task.times[3], 5e-3);
  EXPECT_EQ(task.streaks[3], 1);
  EXPECT_EQ(task.streaks[4], 0);
  EXPECT_EQ(task.streaks[5], 1);
  EXPECT_EQ(task.streaks[6], 2);
  EXPECT_EQ(loop.counters().consecutive_overruns, 0);
  EXPECT_EQ(loop.counters().compute.max_ns(), 2'500'000);
}

TEST(FixedRateLoop, StopFlagEndsTheRun) {
  SimulatedClock clock;
  FixedRateLoop loop(clock, kPeriod);
  StopFlag stop;
  class StopAt : public LoopTask {
   public:
    explicit StopAt(StopFlag& s) : stop_(s) {}
    int update(const TickContext& c) override {
      if (c.tick == 9) stop_.request();
      return 0;
    }
    StopFlag& stop_;
  } task(stop);
  EXPECT_EQ(loop.run(task, stop, 0), 10u);
}

TEST(SteadyClock, SleepsToAnAbsoluteDeadline) {
  SteadyClock clock;
  const int64_t start = clock.now_ns();
  clock.sleep_until_ns(start + 2'000'000);
  EXPECT_GE(clock.now_ns(), start + 2'000'000);  // never early (how late is the benchmark's business)
  const int64_t before = clock.now_ns();
  clock.sleep_until_ns(before - 1'000'000);  // a past deadline returns at once
  EXPECT_GE(clock.now_ns(), before);
}

TEST(SteadyClock, WithASpinMarginItStillNeverWakesEarly) {
  SteadyClock clock(200'000);  // sleeps to 200 us before, then spins
  EXPECT_EQ(clock.spin_margin_ns(), 200'000);
  for (int i = 0; i < 5; ++i) {
    const int64_t deadline = clock.now_ns() + 1'000'000;
    clock.sleep_until_ns(deadline);
    EXPECT_GE(clock.now_ns(), deadline);
  }
  const int64_t before = clock.now_ns();
  clock.sleep_until_ns(before - 1'000'000);  // past: at once, no spin
  EXPECT_GE(clock.now_ns(), before);
}

// Overruns are told apart: a tick whose compute alone is longer than the period, and a tick
// that woke late (here: the simulated clock jumps while the loop sleeps) and ran past the next deadline.
TEST(FixedRateLoop, OverrunsAreSplitIntoComputeAndLateWakeUp) {
  class JumpyClock final : public Clock {
   public:
    int64_t now_ns() override { return now_; }
    void sleep_until_ns(int64_t deadline_ns) override {
      if (deadline_ns > now_) now_ = deadline_ns;
      if (++sleeps == 3) now_ += 1'500'000;  // the third wake-up is 1.5 periods late
    }
    int64_t now_ = 0;
    int sleeps = 0;
  } clock;
  class Task final : public LoopTask {
   public:
    explicit Task(JumpyClock& c) : clock_(c) {}
    int update(const TickContext& c) override {
      if (c.tick == 5) clock_.now_ += 1'200'000;  // computes 1.2 periods
      else clock_.now_ += 10'000;
      return 0;
    }
    JumpyClock& clock_;
  } task(clock);
  FixedRateLoop loop(clock, kPeriod);
  StopFlag stop;
  loop.run(task, stop, 10);
  EXPECT_EQ(loop.counters().overruns, 2u);
  EXPECT_EQ(loop.counters().late_wake_overruns, 1u);
  EXPECT_EQ(loop.counters().compute_overruns, 1u);
  EXPECT_EQ(loop.counters().wakeup_latency.max_ns(), 1'500'000);
}

}  // namespace
}  // namespace helix::runtime
