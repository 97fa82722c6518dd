#include "loop/fixed_rate_loop.hpp"

namespace helix::runtime {

namespace {
double to_us(int64_t ns) { return static_cast<double>(ns) * 1e-3; }
}  // namespace

void LoopCounters::clear() {
  ticks = 0;
  overruns = 0;
  compute_overruns = 0;
  late_wake_overruns = 0;
  missed_deadlines = 0;
  log_records_dropped = 0;
  consecutive_overruns = 0;
  consecutive_missed_periods = 0;
  wakeup_latency.clear();
  compute.clear();
  for (auto& h : compute_by_category) h.clear();
}

LoopStatistics LoopCounters::statistics() const {
  LoopStatistics s;
  s.ticks = ticks;
  s.overruns = overruns;
  s.log_records_dropped = log_records_dropped;
  s.wakeup_latency_p50_us = to_us(wakeup_latency.percentile_ns(0.50));
  s.wakeup_latency_p99_us = to_us(wakeup_latency.percentile_ns(0.99));
  s.wakeup_latency_max_us = to_us(wakeup_latency.max_ns());
  s.compute_p50_us = to_us(compute.percentile_ns(0.50));
  s.compute_p99_us = to_us(compute.percentile_ns(0.99));
  s.compute_max_us = to_us(compute.max_ns());
  return s;
}

uint64_t FixedRateLoop::run(LoopTask& task, const StopFlag& stop, uint64_t max_ticks) {
  const int64_t start_ns = clock_.now_ns();
  int64_t deadline_ns = start_ns;  // tick 0 at time 0
  uint64_t run_ticks = 0;
  TickContext context;
  context.period_s = static_cast<double>(period_ns_) * 1e-9;
  context.counters = &counters_;
  while (!stop.requested() && (max_ticks == 0 || run_ticks < max_ticks)) {
    clock_.sleep_until_ns(deadline_ns);
    const int64_t wake_ns = clock_.now_ns();
    context.tick = counters_.ticks;
    context.deadline_ns = deadline_ns;
    context.time_s = static_cast<double>(deadline_ns - start_ns) * 1e-9;
    int category = task.update(context);
    const int64_t end_ns = clock_.now_ns();

    if (category < 0 || category >= kTickCategories) category = 0;
    counters_.wakeup_latency.record(wake_ns - deadline_ns);
    counters_.compute.record(end_ns - wake_ns);
    counters_.compute_by_category[static_cast<size_t>(category)].record(end_ns - wake_ns);
    ++counters_.ticks;
    ++run_ticks;
    task.after_tick(context, TickTiming{wake_ns - deadline_ns, end_ns - wake_ns}, counters_);
    const int64_t done_ns = clock_.now_ns();

    deadline_ns += period_ns_;
    if (done_ns > deadline_ns) {
      const int64_t missed = (done_ns - deadline_ns) / period_ns_ + 1;
      deadline_ns += missed * period_ns_;
      counters_.missed_deadlines += static_cast<uint64_t>(missed);
      ++counters_.overruns;
      ++(end_ns - wake_ns > period_ns_ ? counters_.compute_overruns : counters_.late_wake_overruns);
      ++counters_.consecutive_overruns;
      counters_.consecutive_missed_periods += missed;
    } else {
      counters_.consecutive_overruns = 0;
      counters_.consecutive_missed_periods = 0;
    }
  }
  return run_ticks;
}

}  // namespace helix::runtime
