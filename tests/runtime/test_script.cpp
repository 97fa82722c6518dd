// Scripted --sim-time sessions: the script loader, byte-identical CSV logs on repeat, helixd
// itself on config/demo-script.yaml, the logging thread of steady-clock runs, and zero
// allocations per tick after warm-up (with the logging thread's hand-off too).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "allocation_counter.hpp"
#include "child_process.hpp"
#include "controller/controller.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "runtime_test_support.hpp"
#include "script/async_csv_log.hpp"
#include "script/csv_log.hpp"
#include "temp_file.hpp"

namespace helix::runtime {
namespace {

using namespace helix::runtime::testing;

const std::string kSource = HELIX_SOURCE_DIR;
const std::string kDemo = kSource + "/config/demo-script.yaml";

std::string temp_path(const std::string& name) {
  static const helix::testing::TempDir dir("helix-script-test");
  return dir.file(name);
}

std::string read_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Script, LoadsEveryRequestKind) {
  const std::vector<ScriptEntry> e = load_script(kDemo);
  ASSERT_GE(e.size(), 4u);
  EXPECT_EQ(e[0].request.kind, RequestKind::kMoveJoints);
  EXPECT_EQ(e[0].request.joint_count, 7);
  EXPECT_EQ(e[1].request.kind, RequestKind::kMovePose);
  EXPECT_EQ(e[2].request.kind, RequestKind::kMovePoint);
  EXPECT_GE(e[2].request.wall_count, 1);
  EXPECT_EQ(e.back().request.kind, RequestKind::kStop);
  for (size_t i = 1; i < e.size(); ++i) EXPECT_GT(e[i].tick, e[i - 1].tick);
}

TEST(Script, BadScriptsNameLineAndKey) {
  const std::string file = temp_path("bad.yaml");
  std::ofstream(file) << "requests:\n  - {tick: 0, kind: move_joints, q_target: [0, 1]}\n  - {tick: 5, kind: jump}\n";
  try {
    load_script(file);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "requests[1].kind");
    EXPECT_NE(std::string(e.what()).find("unknown kind 'jump'"), std::string::npos);
  }
  std::ofstream(file) << "requests:\n  - {tick: 0, kind: move_pose, ik_method: fastest, T_target: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}\n";
  EXPECT_THROW(load_script(file), InputError);
  std::ofstream(file) << "requests:\n  - {tick: 0, kind: move_point}\n";
  EXPECT_THROW(load_script(file), InputError);
}

int run_helixd(const std::string& args) {
  const std::string command = std::string(HELIX_BIN_DIR) + "/helixd " + args + " > " + temp_path("helixd.out") + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Helixd, DemoScriptCompletesEveryRequestWithAByteIdenticalLog) {
  const std::string log1 = temp_path("demo1.csv");
  const std::string log2 = temp_path("demo2.csv");
  const std::string args = "--sim-time --script " + kDemo + " --ticks 20000 --log ";
  ASSERT_EQ(run_helixd(args + log1), 0) << read_file(temp_path("helixd.out"));
  const std::string out = read_file(temp_path("helixd.out"));
  const size_t requests = load_script(kDemo).size();
  size_t completed = 0;
  for (size_t p = out.find(": completed at tick"); p != std::string::npos; p = out.find(": completed at tick", p + 1)) ++completed;
  EXPECT_EQ(completed, requests) << out;
  ASSERT_EQ(run_helixd(args + log2), 0);
  const std::string a = read_file(log1);
  const std::string b = read_file(log2);
  EXPECT_EQ(a, b);
  // Header plus one row per tick.
  EXPECT_EQ(a.rfind("tick,time_s,state,request,q1,", 0), 0u);
  EXPECT_EQ(static_cast<size_t>(std::count(a.begin(), a.end(), '\n')), 20001u);
  EXPECT_NE(a.find("\n19999,19.999000,"), std::string::npos);
}

// helixd's summary on the FCI profiles: the stream it sent passed Franka's checks, uncut.
TEST(Helixd, DemoScriptOnTheFciProfilesSendsNothingFrankaWouldRefuse) {
  for (const std::string model : {"panda-fci.yaml", "fr3.yaml"}) {
    std::string config = read_file(kSource + "/config/helixd.yaml");
    const size_t at = config.find("robot_model: panda.yaml");
    ASSERT_NE(at, std::string::npos);
    config.replace(at, std::string("robot_model: panda.yaml").size(), "robot_model: " + kSource + "/config/" + model);
    const std::string file = temp_path("helixd-" + model);
    std::ofstream(file) << config;
    EXPECT_EQ(run_helixd("--config " + file + " --sim-time --script " + kDemo + " --ticks 20000"), 0) << model;
    const std::string out = read_file(temp_path("helixd.out"));
    EXPECT_NE(out.find("helixd: enforcer cuts 0, signal violations 0\n"), std::string::npos) << model << "\n" << out;
  }
}

TEST(Helixd, BadConfigIsRefusedWithFileLineAndKey) {
  const std::string file = temp_path("bad_helixd.yaml");
  std::string text = read_file(kSource + "/config/helixd.yaml");
  text.replace(text.find("robot_model: panda.yaml"), 23, "robot_model: " + kSource + "/config/panda.yaml");
  const size_t backend = text.find("backend: simulated");
  text.replace(backend, 18, "backend: robot");
  std::ofstream(file) << text;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(backend), '\n'));
  EXPECT_EQ(run_helixd("--config " + file + " --sim-time --script " + kDemo + " --ticks 10"), 2);
  const std::string out = read_file(temp_path("helixd.out"));
  EXPECT_NE(out.find(file + ":" + std::to_string(line) + ": 'backend': expected simulated or external"), std::string::npos)
      << out;
}

TEST(Helixd, ScriptWithAFailedRequestExitsNonZero) {
  const std::string file = temp_path("reject.yaml");
  std::ofstream(file) << "requests:\n  - {tick: 0, kind: move_joints, q_target_deg: [0, 0, 0, 0, 0, 90, 0]}\n";
  EXPECT_EQ(run_helixd("--sim-time --script " + file + " --ticks 10"), 1);  // failed, not "no daemon"
  EXPECT_NE(read_file(temp_path("helixd.out")).find("rejected at tick 0: q_target[3]"), std::string::npos);
}

TEST(CsvLog, SameSessionSameBytesInProcess) {
  std::string logs[2];
  for (int run = 0; run < 2; ++run) {
    const config::DaemonConfig config = shipped_config();
    ScriptIo io(load_script(kDemo));
    SimulatedArm arm(config.sim_initial_q_rad, config.sim_lag_time_constant_s);
    SimulatedClock clock;
    StopFlag stop;
    const std::string file = temp_path("inproc" + std::to_string(run) + ".csv");
    {
      CsvLog log(file, 7);
      DaemonOptions options;
      options.max_ticks = 6000;
      options.observer = &log;
      run_daemon(config, clock, io, arm, stop, options);
      log.commit();
    }
    logs[run] = read_file(file);
  }
  EXPECT_GT(logs[0].size(), 6000u * 100u);
  EXPECT_EQ(logs[0], logs[1]);
}

TickRecord record_for(uint64_t tick) {
  TickRecord r;
  r.tick = tick;
  r.time_s = static_cast<double>(tick) * 1e-3;
  r.state = tick % 2 == 0 ? ControllerState::kMoving : ControllerState::kIdle;
  r.active_request_id = static_cast<uint32_t>(tick / 10);
  r.joint_count = 7;
  for (size_t i = 0; i < 7; ++i) {
    r.q[i] = 0.001 * static_cast<double>(tick) + static_cast<double>(i);
    r.q_cmd[i] = -r.q[i];
  }
  r.wakeup_latency_ns = static_cast<int64_t>(tick * 37);
  r.compute_ns = static_cast<int64_t>(tick * 11);
  return r;
}

TEST(AsyncCsvLog, WritesTheSameRowsAsCsvLog) {
  const std::string sync_file = temp_path("sync.csv");
  const std::string async_file = temp_path("async.csv");
  {
    CsvLog sync(sync_file, 7);
    AsyncCsvLog async(async_file, 7);
    async.start();
    for (uint64_t t = 0; t < 1000; ++t) {
      sync.on_tick(record_for(t));
      async.on_tick(record_for(t));
    }
    sync.commit();
    async.stop();
    EXPECT_EQ(async.dropped_records(), 0u);
    EXPECT_EQ(async.written_records(), 1000u);
  }
  const std::string a = read_file(async_file);
  EXPECT_EQ(a, read_file(sync_file));
  EXPECT_EQ(static_cast<size_t>(std::count(a.begin(), a.end(), '\n')), 1001u);
  EXPECT_NE(a.find(",wakeup_us,compute_us\n"), std::string::npos);
  EXPECT_NE(a.find(",36.963,10.989\n"), std::string::npos);  // tick 999's timing in us
}

TEST(AsyncCsvLog, AFullQueueDropsAndCountsInsteadOfWaiting) {
  const std::string file = temp_path("full.csv");
  const size_t extra = 7;
  {
    AsyncCsvLog log(file, 7);  // not started: nothing drains the queue
    for (uint64_t t = 0; t < AsyncCsvLog::kCapacity + extra; ++t) log.on_tick(record_for(t));
    EXPECT_EQ(log.dropped_records(), extra);
  }
  const std::string a = read_file(file);
  EXPECT_EQ(static_cast<size_t>(std::count(a.begin(), a.end(), '\n')), AsyncCsvLog::kCapacity + 1);
  // The first kCapacity ticks are kept, the last ones dropped.
  EXPECT_NE(a.find("\n" + std::to_string(AsyncCsvLog::kCapacity - 1) + ","), std::string::npos);
  EXPECT_EQ(a.find("\n" + std::to_string(AsyncCsvLog::kCapacity) + ","), std::string::npos);
}

TEST(AsyncCsvLog, DropsReachTheControllerStatus) {
  const config::DaemonConfig config = shipped_config();
  ScriptIo io(load_script(kDemo));
  SimulatedArm arm(config.sim_initial_q_rad, config.sim_lag_time_constant_s);
  SimulatedClock clock;
  StopFlag stop;
  AsyncCsvLog log(temp_path("status.csv"), 7);  // not started: from tick kCapacity on, every record drops
  LoopCounters counters;
  DaemonOptions options;
  options.max_ticks = 6000;
  options.observer = &log;
  options.counters_out = &counters;
  run_daemon(config, clock, io, arm, stop, options);
  EXPECT_EQ(counters.log_records_dropped, 6000u - AsyncCsvLog::kCapacity);
  // The last status (tick 5980, 50 Hz) counts the drops up to the tick before it.
  EXPECT_EQ(io.last_status().loop.log_records_dropped, 5979u - AsyncCsvLog::kCapacity + 1);
}

TEST(Helixd, SteadyClockRunWritesItsLogFromTheLoggingThread) {
  // Its own DDS domain and topic prefix, so it meets no other test's daemon.
  const std::string config_file = temp_path("helixd_log.yaml");
  std::string text = read_file(kSource + "/config/helixd.yaml");
  text.replace(text.find("robot_model: panda.yaml"), 23, "robot_model: " + kSource + "/config/panda.yaml");
  text.replace(text.find("domain_id: 0"), 12, "domain_id: 171");
  text.replace(text.find("topic_prefix: helix"), 19, "topic_prefix: t171log");
  std::ofstream(config_file) << text;
  const std::string log = temp_path("steady.csv");
  helix::testing::ChildProcess helixd({std::string(HELIX_BIN_DIR) + "/helixd", "--config", config_file, "--log", log},
                               temp_path("helixd.out"));
  ASSERT_TRUE(helixd.wait_for_log("helixd: running", std::chrono::seconds(60))) << helixd.log();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  helixd.signal(SIGINT);
  const std::optional<int> status = helixd.wait_exit(std::chrono::seconds(20));
  const std::string out = helixd.log();
  ASSERT_TRUE(status.has_value()) << out;
  EXPECT_EQ(*status, 0) << out;
  EXPECT_NE(out.find("rows dropped (logging queue full)"), std::string::npos) << out;
  const std::string a = read_file(log);
  EXPECT_EQ(a.rfind("tick,time_s,state,request,q1,", 0), 0u);
  // About 1.5 s at 1 kHz after the loop started: rows 0, 1, 2, ...
  const size_t rows = static_cast<size_t>(std::count(a.begin(), a.end(), '\n')) - 1;
  EXPECT_GT(rows, 500u) << out;
  EXPECT_NE(a.find("\n0,0.000000,idle,0,"), std::string::npos);
  EXPECT_NE(a.find("\n" + std::to_string(rows / 2) + ","), std::string::npos);
}

// Zero heap allocations on the loop thread once warmed up, for every request kind; every
// tick's record also goes through the logging thread's queue when `log` is set.
class AllocationCount final : public TickObserver {
 public:
  void on_tick(const TickRecord& r) override {
    if (r.tick == start) helix::testing::begin_counting_this_thread();
    if (log != nullptr) log->on_tick(r);
    if (r.tick == end) allocations = helix::testing::end_counting_this_thread();
  }
  uint64_t dropped_records() const override { return log != nullptr ? log->dropped_records() : 0; }
  uint64_t start = 0, end = 0;
  long allocations = -1;
  AsyncCsvLog* log = nullptr;
};

uint64_t run_every_kind(AsyncCsvLog* log) {
  const config::DaemonConfig config = shipped_config();
  std::vector<ScriptEntry> script = load_script(kDemo);  // move_joints, move_pose, move_point, stop
  uint32_t id = 100;
  uint64_t t = script.back().tick + 500;
  // Every IK method, hold, a rejection, a preemption, and a fault + recover.
  for (IkMethod m : {IkMethod::kNewton, IkMethod::kTranspose, IkMethod::kRedundancy, IkMethod::kDls, IkMethod::kBest}) {
    for (const ScriptEntry& e : script) {
      if (e.request.kind == RequestKind::kMovePose) {
        ScriptEntry p = e;
        p.request.id = ++id;
        p.request.ik_method = m;
        p.tick = t;
        script.push_back(p);
        t += 1500;
        break;
      }
    }
  }
  // execute_trajectory: timed, untimed (timed by helix), replaced mid-way, empty (a stop).
  for (int variant = 0; variant < 3; ++variant) {
    auto points = std::make_shared<TrajectoryPayload>();
    points->joint_count = 7;
    points->point_count = variant == 2 ? 0 : 2;
    points->has_times = variant == 0;
    const std::vector<double> a = deg({10, -10, 10, -100, 10, 100, 10}), b = deg({0, 0, 0, -90, 0, 90, 0});
    for (size_t i = 0; i < 7; ++i) {
      points->q[0][i] = a[i];
      points->q[1][i] = b[i];
    }
    points->time_from_start_s[0] = 3.0;
    points->time_from_start_s[1] = 4.0;
    ScriptEntry e;
    e.tick = t;
    e.request = simple(++id, RequestKind::kExecuteTrajectory);
    e.trajectory = points;
    script.push_back(e);
    t += variant == 0 ? 5000 : 1000;
  }
  // move_linear: 5 cm along x from the start pose (where the trajectories end), then back.
  std::vector<uint32_t> lines;
  {
    const ArmModel<7> model = make_arm_model<7>(config.robot, config.tool);
    Mat4 T = fk(model, JointVector<7>(Eigen::Map<const JointVector<7>>(deg({0, 0, 0, -90, 0, 90, 0}).data())));
    for (int leg = 0; leg < 2; ++leg) {
      MotionRequest line = simple(++id, RequestKind::kMoveLinear);
      T(0, 3) += leg == 0 ? 0.05 : -0.05;
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) line.T_target[static_cast<size_t>(4 * r + c)] = T(r, c);
      }
      script.push_back({t, line});
      lines.push_back(id);
      t += 2500;
    }
  }
  script.push_back({t, move_joints(++id, deg({10, 10, 10, -100, 10, 100, 10}))});
  script.push_back({t + 50, move_joints(++id, deg({0, 0, 0, -90, 0, 90, 0}))});
  script.push_back({t + 100, simple(++id, RequestKind::kHold)});
  script.push_back({t + 150, move_joints(++id, deg({0, 0, 0, 0, 0, 90, 0}))});
  script.push_back({t + 200, simple(++id, RequestKind::kRecover)});
  const uint64_t ticks = t + 1000;
  ScriptIo io(script, 4096);
  FaultyArm arm(config);
  arm.fault = FaultyArm::Fault::kReadError;
  arm.from_tick = t + 180;
  arm.until_tick = t + 190;
  SimulatedClock clock;
  StopFlag stop;
  AllocationCount counter;
  counter.start = 1;  // tick 0 is the warm-up (the first state read)
  counter.end = ticks - 1;
  counter.log = log;
  DaemonOptions options;
  options.max_ticks = ticks;
  options.observer = &counter;
  run_daemon(config, clock, io, arm, stop, options);
  EXPECT_EQ(counter.allocations, 0);
  for (uint32_t line : lines) {  // planned in the tick here (ScriptIo), so counted too
    const RecordedReply* reply = io.final_reply(line);
    EXPECT_TRUE(reply != nullptr && reply->reply.kind == ReplyKind::kCompleted) << line << ": " << last_reason(io, line);
  }
  // It did run every kind: every request got its final reply, and recover found a fault.
  for (const ScriptEntry& e : script) EXPECT_NE(io.final_reply(e.request.id), nullptr) << e.request.id;
  EXPECT_EQ(io.final_reply(id)->reply.kind, ReplyKind::kCompleted);
  EXPECT_EQ(last_reason(io, id), "");  // not "not in fault: nothing to recover"
  return ticks;
}

TEST(Controller, NoAllocationInTheTickAfterWarmUp) { run_every_kind(nullptr); }

TEST(Controller, NoAllocationInTheTickWithTheLoggingThread) {
  const std::string file = temp_path("alloc.csv");
  uint64_t ticks = 0, dropped = 0;
  {
    AsyncCsvLog log(file, 7);
    log.start();
    ticks = run_every_kind(&log);
    dropped = log.dropped_records();
  }
  // Simulated time outruns the writer, so rows may drop; every tick is either written or counted.
  const std::string a = read_file(file);
  EXPECT_EQ(static_cast<uint64_t>(std::count(a.begin(), a.end(), '\n')), ticks - dropped + 1);
}

}  // namespace
}  // namespace helix::runtime
