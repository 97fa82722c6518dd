// Shared pieces of the controller tests: configs, recording observers, fault-injecting arms.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "backend/simulated_arm.hpp"
#include "config/daemon_config.hpp"
#include "clock/clock.hpp"
#include "daemon/daemon.hpp"
#include "helix/kinematics/arm_model.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "loop/stop_flag.hpp"
#include "script/script.hpp"

namespace helix::runtime::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

inline config::DaemonConfig shipped_config() {
  return config::load_daemon_config(std::string(HELIX_SOURCE_DIR) + "/config/helixd.yaml");
}

// The shipped config on the FCI model (acceleration limits on).
inline config::DaemonConfig fci_config() {
  config::DaemonConfig c = shipped_config();
  c.robot_model_file = std::string(HELIX_SOURCE_DIR) + "/config/panda-fci.yaml";
  c.robot = config::load_robot_model(c.robot_model_file);
  return c;
}

// Keeps every tick's record (reserved up front, so it allocates nothing while running).
class Recorder final : public TickObserver {
 public:
  explicit Recorder(size_t capacity) { records.reserve(capacity); }
  void on_tick(const TickRecord& r) override {
    if (records.size() < records.capacity()) records.push_back(r);
    if (hook) hook(r);
  }
  std::vector<TickRecord> records;
  std::function<void(const TickRecord&)> hook;  // tests only; may allocate
};

// A simulated arm the test can break: read/write errors, NaN readings, missing samples from a tick on.
class FaultyArm final : public ArmBackend {
 public:
  enum class Fault { kNone, kReadError, kWriteError, kNanReading, kNoData };
  FaultyArm(const config::DaemonConfig& c)
      : arm_(c.sim_initial_q_rad, c.sim_lag_time_constant_s), lag_s_(c.sim_lag_time_constant_s) {}
  int joint_count() const override { return arm_.joint_count(); }
  BackendStatus read_state(double time_s, JointStateSample& state) override {
    if (!restart_q_rad.empty() && reads_ == until_tick) arm_ = SimulatedArm(restart_q_rad, lag_s_);
    const BackendStatus s = arm_.read_state(time_s, state);
    ++reads_;
    if (!active()) return s;
    if (fault == Fault::kReadError) return BackendStatus::kError;
    if (fault == Fault::kNoData) return BackendStatus::kNoData;
    if (fault == Fault::kNanReading) state.q[2] = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  BackendStatus write_command(const JointCommandSample& command) override {
    if (active() && fault == Fault::kWriteError) return BackendStatus::kError;
    return arm_.write_command(command);
  }
  Fault fault = Fault::kNone;
  uint64_t from_tick = 0;
  uint64_t until_tick = std::numeric_limits<uint64_t>::max();
  // Non-empty: when the fault window ends the arm is a new one at rest here, as a driver
  // restarted at another pose would be. Set up before the run (it allocates).
  std::vector<double> restart_q_rad;

 private:
  bool active() const { return fault != Fault::kNone && reads_ - 1 >= from_tick && reads_ - 1 < until_tick; }
  SimulatedArm arm_;
  double lag_s_;
  uint64_t reads_ = 0;
};

// One scripted run on simulated time (run_daemon: the code path of helixd --sim-time) with
// every tick recorded; the arm is a FaultyArm the test may break.
struct ScriptedRun {
  ScriptedRun(config::DaemonConfig c, std::vector<ScriptEntry> script, size_t ticks)
      : config(std::move(c)), io(std::move(script)), arm(config), recorder(ticks) {
    options.max_ticks = ticks;
    options.observer = &recorder;
    options.counters_out = &counters;
  }
  int run() { return run_daemon(config, clock, io, arm, stop, options); }
  const TickRecord& at(size_t tick) const { return recorder.records.at(tick); }
  // The first N joints of tick t's command.
  template <int N = 7>
  JointVector<N> q_cmd(size_t tick) const {
    JointVector<N> v;
    for (int i = 0; i < N; ++i) v(i) = at(tick).q_cmd[static_cast<size_t>(i)];
    return v;
  }

  config::DaemonConfig config;
  ScriptIo io;
  FaultyArm arm;
  Recorder recorder;
  SimulatedClock clock;
  StopFlag stop;
  DaemonOptions options;
  LoopCounters counters;
};

inline MotionRequest move_joints(uint32_t id, const std::vector<double>& q_rad, double speed_scale = 1.0) {
  MotionRequest r;
  r.id = id;
  r.kind = RequestKind::kMoveJoints;
  r.joint_count = static_cast<uint8_t>(q_rad.size());
  for (size_t i = 0; i < q_rad.size(); ++i) r.q_target[i] = q_rad[i];
  r.speed_scale = speed_scale;
  return r;
}

inline MotionRequest simple(uint32_t id, RequestKind kind) {
  MotionRequest r;
  r.id = id;
  r.kind = kind;
  return r;
}

inline std::vector<double> deg(const std::vector<double>& d) {
  std::vector<double> out;
  for (double v : d) out.push_back(v * kDeg);
  return out;
}

// Kinds of the replies to one request, in order.
inline std::vector<ReplyKind> reply_kinds(const ScriptIo& io, uint32_t id) {
  std::vector<ReplyKind> out;
  for (const RecordedReply& r : io.replies()) {
    if (r.reply.request_id == id) out.push_back(r.reply.kind);
  }
  return out;
}

inline std::string last_reason(const ScriptIo& io, uint32_t id) {
  const RecordedReply* r = io.final_reply(id);
  return r == nullptr ? std::string() : std::string(r->reply.reason.data());
}

}  // namespace helix::runtime::testing
