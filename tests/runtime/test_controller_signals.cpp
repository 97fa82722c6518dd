// The command stream through Franka's own checks (FrankaSignalCheck: backward-difference
// velocity, acceleration and jerk at the loop period) on the FCI profiles panda-fci.yaml and
// fr3.yaml: the demo script, preemption at the moment of peak acceleration by every request
// kind, and fault stops. Expected: 0 violations and 0 enforcer cuts everywhere.
#include <gtest/gtest.h>

#include "controller/controller.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/planners/franka_signal_check.hpp"
#include "runtime_test_support.hpp"
#include "script/script.hpp"

namespace helix::runtime {
namespace {

using namespace helix::runtime::testing;

config::DaemonConfig profile_config(const std::string& model_file) {
  config::DaemonConfig c = shipped_config();
  c.robot_model_file = std::string(HELIX_SOURCE_DIR) + "/config/" + model_file;
  c.robot = config::load_robot_model(c.robot_model_file);
  return c;
}

const std::vector<std::string> kProfiles = {"panda-fci.yaml", "fr3.yaml"};

const std::vector<double> kStart = deg({0, 0, 0, -90, 0, 90, 0});
const std::vector<double> kTargetA = deg({30, -20, 15, -120, 20, 110, 45});
const std::vector<double> kTargetB = deg({-60, 40, -30, -60, -45, 60, -90});

using SignalRun = ScriptedRun;

JointVector<7> to_vector(const std::array<double, kMaxJoints>& a) {
  JointVector<7> v;
  for (int i = 0; i < 7; ++i) v(i) = a[static_cast<size_t>(i)];
  return v;
}

JointVector<7> to_vector(const std::vector<double>& a) {
  JointVector<7> v;
  for (int i = 0; i < 7; ++i) v(i) = a[static_cast<size_t>(i)];
  return v;
}

// Franka's checks on the recorded command stream, from rest at the start pose, with the
// model's published limits (independently of the controller's own check).
FrankaSignalCheck<7>::Counts check_stream(const SignalRun& r, FrankaSignalCheck<7>::Peaks* peaks = nullptr) {
  const ArmModel<7> model = make_arm_model<7>(r.config.robot, r.config.tool);
  FrankaSignalCheck<7> check(model.v_max_rad_s, *model.a_max_rad_s2, *model.j_max_rad_s3, 1.0 / r.config.rate_hz);
  check.reset(to_vector(kStart));
  check.begin_motion();
  for (const TickRecord& t : r.recorder.records) check.push(to_vector(t.q_cmd));
  check.end_motion();
  if (peaks != nullptr) *peaks = check.peaks();
  return check.counts();
}

std::string describe(const FrankaSignalCheck<7>::Counts& c) {
  return "velocity " + std::to_string(c.velocity) + ", acceleration " + std::to_string(c.acceleration) + ", jerk " +
         std::to_string(c.jerk) + ", start " + std::to_string(c.start) + ", end " + std::to_string(c.end);
}

void expect_clean_stream(const SignalRun& r) {
  FrankaSignalCheck<7>::Peaks peaks;
  const FrankaSignalCheck<7>::Counts c = check_stream(r, &peaks);
  EXPECT_EQ(c.total(), 0) << describe(c) << " (peaks: velocity " << peaks.velocity << ", acceleration "
                          << peaks.acceleration << ", jerk " << peaks.jerk << " of the limits)";
  EXPECT_EQ(r.io.last_status().enforcer_cuts, 0u);
}

// The tick at which the command's acceleration (largest |ddq_i| / a_max_i) first reaches its
// peak over a move from rest: where the jerk switches off its first ramp.
uint64_t peak_acceleration_tick(const config::DaemonConfig& config, const std::vector<double>& target) {
  SignalRun r(config, {{0, move_joints(1, target)}}, 3000);
  r.run();
  const ArmModel<7> model = make_arm_model<7>(config.robot, config.tool);
  const double dt = 1.0 / config.rate_hz;
  double best = 0.0;
  uint64_t best_tick = 0;
  for (size_t t = 2; t < r.recorder.records.size(); ++t) {
    const JointVector<7> q0 = to_vector(r.recorder.records[t - 2].q_cmd);
    const JointVector<7> q1 = to_vector(r.recorder.records[t - 1].q_cmd);
    const JointVector<7> q2 = to_vector(r.recorder.records[t].q_cmd);
    const double ratio = (((q2 - 2 * q1 + q0) / (dt * dt)).cwiseAbs().array() / model.a_max_rad_s2->array()).maxCoeff();
    if (ratio > best * (1 + 1e-9)) {
      best = ratio;
      best_tick = t;
    }
  }
  return best_tick;
}

// The demo script (the same code path as helixd --sim-time --script): every request completes.
TEST(ControllerSignals, DemoScriptPassesFrankasChecksOnBothProfiles) {
  for (const std::string& profile : kProfiles) {
    SCOPED_TRACE(profile);
    SignalRun r(profile_config(profile), load_script(std::string(HELIX_SOURCE_DIR) + "/config/demo-script.yaml"), 20000);
    r.run();
    for (const ScriptEntry& e : r.io.entries()) {
      EXPECT_EQ(reply_kinds(r.io, e.request.id).back(), ReplyKind::kCompleted)
          << e.request.id << ": " << last_reason(r.io, e.request.id);
    }
    expect_clean_stream(r);
    std::string ticks;
    for (const ScriptEntry& e : r.io.entries()) ticks += " " + std::to_string(r.io.final_reply(e.request.id)->tick);
    std::printf("%s demo script final replies at ticks:%s\n", profile.c_str(), ticks.c_str());
  }
}

MotionRequest pose_of(uint32_t id, const config::DaemonConfig& config, const std::vector<double>& q) {
  const ArmModel<7> model = make_arm_model<7>(config.robot, config.tool);
  const Mat4 T = fk(model, to_vector(q));
  MotionRequest r = simple(id, RequestKind::kMovePose);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) r.T_target[static_cast<size_t>(4 * row + col)] = T(row, col);
  }
  return r;
}

// A move_joints taken over at the moment of its peak acceleration by another move_joints, a
// move_pose, a stop and a hold: the new motion begins from the command's position, velocity
// and acceleration, so the stream stays continuous in acceleration (Franka's jerk check).
TEST(ControllerSignals, PreemptionAtPeakAccelerationKeepsTheStreamWithinFrankasChecks) {
  for (const std::string& profile : kProfiles) {
    const config::DaemonConfig config = profile_config(profile);
    const uint64_t peak = peak_acceleration_tick(config, kTargetA);
    ASSERT_GT(peak, 2u);
    const std::vector<std::pair<const char*, MotionRequest>> successors = {
        {"move_joints", move_joints(2, kTargetB)},
        {"move_joints back", move_joints(2, kStart)},
        {"move_pose", pose_of(2, config, kTargetB)},
        {"stop", simple(2, RequestKind::kStop)},
        {"hold", simple(2, RequestKind::kHold)},
    };
    for (const auto& [name, successor] : successors) {
      SCOPED_TRACE(profile + ", preempted at tick " + std::to_string(peak) + " by " + name);
      SignalRun r(config, {{0, move_joints(1, kTargetA)}, {peak, successor}}, 6000);
      r.run();
      EXPECT_EQ(reply_kinds(r.io, 1).back(), ReplyKind::kFailed);
      EXPECT_EQ(reply_kinds(r.io, 2).back(), ReplyKind::kCompleted) << last_reason(r.io, 2);
      expect_clean_stream(r);
      EXPECT_EQ(r.io.last_status().signal_violations, 0u);
    }
  }
}

// A stop and a hold end at rest and stay: the last ticks' commands are all the same.
TEST(ControllerSignals, StopAndHoldComeToRestJerkLimited) {
  const config::DaemonConfig config = profile_config("fr3.yaml");
  for (RequestKind kind : {RequestKind::kStop, RequestKind::kHold}) {
    SignalRun r(config, {{0, move_joints(1, kTargetB)}, {300, simple(2, kind)}}, 2000);
    r.run();
    expect_clean_stream(r);
    const TickRecord& last = r.recorder.records.back();
    EXPECT_EQ(last.state, ControllerState::kHolding);
    for (size_t t = 1500; t < 2000; ++t) EXPECT_EQ(r.recorder.records[t].q_cmd, last.q_cmd) << t;
    // It braked over many ticks: a braked joint at full speed needs v / a + a / j at least.
    size_t moving_until = 300;
    for (size_t t = 300; t < 2000; ++t) {
      if (r.recorder.records[t].q_cmd != r.recorder.records[t - 1].q_cmd) moving_until = t;
    }
    EXPECT_GT(moving_until, 300u + 100u);
  }
}

// The watchdog (consecutive overruns) faults mid-move while the arm still answers: the fault
// stop brakes jerk-limited.
TEST(ControllerSignals, AWatchdogFaultBrakesWithinFrankasChecks) {
  for (const std::string& profile : kProfiles) {
    SCOPED_TRACE(profile);
    const config::DaemonConfig config = profile_config(profile);
    SignalRun r(config, {{0, move_joints(1, kTargetA)}}, 3000);
    // Late ticks from 100 on: the fault comes at full speed (the move lasts about 0.5 s).
    const uint64_t late_until = 100 + static_cast<uint64_t>(config.max_consecutive_overruns);
    r.recorder.hook = [&](const TickRecord& t) {
      if (t.tick >= 100 && t.tick < late_until) r.clock.advance_ns(1'500'000);
    };
    r.run();
    EXPECT_EQ(r.recorder.records.back().state, ControllerState::kFault);
    EXPECT_NE(last_reason(r.io, 1).find("consecutive overruns"), std::string::npos) << last_reason(r.io, 1);
    expect_clean_stream(r);
  }
}

}  // namespace
}  // namespace helix::runtime
