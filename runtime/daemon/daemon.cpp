#include "daemon/daemon.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "backend/simulated_arm.hpp"
#include "controller/controller.hpp"

namespace helix::runtime {
namespace {

template <int N>
class ControllerTask final : public LoopTask {
 public:
  ControllerTask(const config::DaemonConfig& config, ArmBackend& backend, ControllerIo& io, TickObserver* observer)
      : controller_(config, backend, io), observer_(observer) {
    record_.joint_count = N;
  }

  // Real-time safe: the controller's tick.
  int update(const TickContext& context) override { return controller_.update(context); }

  // Real-time safe: the observer (the caller's promise) sees the tick with its timing.
  void after_tick(const TickContext& context, const TickTiming& timing, LoopCounters& counters) override {
    if (observer_ == nullptr) return;
    record_.tick = context.tick;
    record_.time_s = context.time_s;
    record_.state = controller_.state();
    record_.active_request_id = controller_.active_request_id();
    for (int i = 0; i < N; ++i) {
      record_.q[static_cast<size_t>(i)] = controller_.measured_q()(i);
      record_.q_cmd[static_cast<size_t>(i)] = controller_.commanded_q()(i);
    }
    record_.wakeup_latency_ns = timing.wakeup_latency_ns;
    record_.compute_ns = timing.compute_ns;
    observer_->on_tick(record_);
    counters.log_records_dropped = observer_->dropped_records();
  }

  const Controller<N>& controller() const { return controller_; }

 private:
  Controller<N> controller_;
  TickObserver* observer_;
  TickRecord record_;
};

template <int N>
int run_with(const config::DaemonConfig& config, Clock& clock, ControllerIo& io, ArmBackend& backend,
             StopFlag& stop, const DaemonOptions& options) {
  // Set-up: everything that allocates happens here, before the first tick.
  auto task = std::make_unique<ControllerTask<N>>(config, backend, io, options.observer);
  auto loop = std::make_unique<FixedRateLoop>(clock, config.period_ns());
  if (options.real_time) {
    const std::string warning = enter_real_time(options.sched_priority);
    if (!warning.empty()) std::fprintf(stderr, "%s\n", warning.c_str());
  }
  loop->run(*task, stop, options.max_ticks);
  if (options.counters_out != nullptr) *options.counters_out = loop->counters();
  return task->controller().state() == ControllerState::kFault ? 1 : 0;
}

// Touches the stack the loop will use, so its first deep call (a QP step, a status with
// snprintf) finds the pages mapped and locked instead of faulting them in mid-tick.
[[gnu::noinline]] void prefault_stack() {
  constexpr size_t kStackBytes = 256 * 1024;
  unsigned char stack[kStackBytes];
  for (size_t i = 0; i < kStackBytes; i += 4096) *static_cast<volatile unsigned char*>(&stack[i]) = 0;
  asm volatile("" : : "r"(stack) : "memory");  // the writes must happen
}

}  // namespace

int run_daemon(const config::DaemonConfig& config, Clock& clock, ControllerIo& io, ArmBackend& backend,
               StopFlag& stop, const DaemonOptions& options) {
  switch (config.joint_count()) {
    case 1: return run_with<1>(config, clock, io, backend, stop, options);
    case 2: return run_with<2>(config, clock, io, backend, stop, options);
    case 3: return run_with<3>(config, clock, io, backend, stop, options);
    case 4: return run_with<4>(config, clock, io, backend, stop, options);
    case 5: return run_with<5>(config, clock, io, backend, stop, options);
    case 6: return run_with<6>(config, clock, io, backend, stop, options);
    case 7: return run_with<7>(config, clock, io, backend, stop, options);
    case 8: return run_with<8>(config, clock, io, backend, stop, options);
    default:
      throw InputError(config.robot_model_file, 0, "joints",
                       "helixd handles arms with 1 to " + std::to_string(kMaxModelJoints) +
                           " joints, the model has " + std::to_string(config.joint_count()));
  }
}

std::unique_ptr<ArmBackend> make_simulated_arm(const config::DaemonConfig& config) {
  return std::make_unique<SimulatedArm>(config.sim_initial_q_rad, config.sim_lag_time_constant_s);
}

std::string enter_real_time(int sched_priority) {
  sched_param param{};
  param.sched_priority = sched_priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error != 0) {
    return std::string("helixd: no real-time scheduling (SCHED_FIFO not permitted: ") + std::strerror(error) +
           "): running best-effort";
  }
  // Lock memory only when the lock limit cannot make later allocations (DDS threads) fail.
  rlimit limit{};
  const bool may_lock = geteuid() == 0 || (getrlimit(RLIMIT_MEMLOCK, &limit) == 0 && limit.rlim_cur == RLIM_INFINITY);
  if (!may_lock || mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    return "helixd: SCHED_FIFO on, but memory not locked (mlockall not permitted): page faults may delay ticks";
  }
  prefault_stack();
  return "";
}

}  // namespace helix::runtime
