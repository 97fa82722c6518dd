// Deterministic loop tests of the controller on the simulated clock: state transitions,
// completion and failure replies, limits at every tick, faults and recover, bad requests.
#include "controller/controller.hpp"

#include <gtest/gtest.h>

#include "helix/kinematics/forward_kinematics.hpp"
#include "runtime_test_support.hpp"
#include "script/script.hpp"

namespace helix::runtime {
namespace {

using namespace helix::runtime::testing;

using Session = ScriptedRun;

const std::vector<double> kStart = deg({0, 0, 0, -90, 0, 90, 0});
const std::vector<double> kTargetA = deg({30, -20, 15, -120, 20, 110, 45});
const std::vector<double> kTargetB = deg({-60, 40, -30, -60, -45, 60, -90});

TEST(Controller, MoveJointsIdleMovingIdle) {
  Session s(shipped_config(), {{10, move_joints(1, kTargetA, 0.5)}}, 3000);
  EXPECT_EQ(s.run(), 0);
  EXPECT_EQ(s.at(5).state, ControllerState::kIdle);
  EXPECT_EQ(s.at(10).state, ControllerState::kMoving);
  EXPECT_EQ(s.at(10).active_request_id, 1u);
  EXPECT_EQ(reply_kinds(s.io, 1), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kCompleted}));
  const uint64_t done = s.io.final_reply(1)->tick;
  EXPECT_EQ(s.at(done).state, ControllerState::kIdle);
  EXPECT_EQ(s.at(done).active_request_id, 0u);
  // Commanded exactly at the target, measured within the completion tolerance.
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(s.at(done).q_cmd[static_cast<size_t>(i)], kTargetA[static_cast<size_t>(i)]);
    EXPECT_NEAR(s.at(done).q[static_cast<size_t>(i)], kTargetA[static_cast<size_t>(i)], s.config.completion_tolerance_rad);
  }
  // Speed scale 0.5: joint 5/6 moved 20 deg at <= 90 deg/s, so it took at least 0.22 s.
  EXPECT_GT(done - 10, 220u);
}

// Commanded values at every tick: inside limits minus margin, velocity (and acceleration) limits.
void expect_limits_held(const Session& s) {
  const ArmModel<7> model = make_arm_model<7>(s.config.robot, s.config.tool);
  const JointLimits<7> l = JointLimits<7>::from_model(model, s.config.position_margin_rad, s.config.velocity_fraction,
                                                      s.config.use_acceleration_limits, s.config.acceleration_fraction);
  const double dt = 1.0 / s.config.rate_hz;
  std::array<double, kMaxJoints> prev = {}, prev_v = {};
  for (size_t i = 0; i < 7; ++i) prev[i] = kStart[i];
  for (const TickRecord& r : s.recorder.records) {
    for (size_t i = 0; i < 7; ++i) {
      const int j = static_cast<int>(i);
      ASSERT_GE(r.q_cmd[i], l.q_min_rad(j)) << "tick " << r.tick << " joint " << i;
      ASSERT_LE(r.q_cmd[i], l.q_max_rad(j)) << "tick " << r.tick << " joint " << i;
      const double v = (r.q_cmd[i] - prev[i]) / dt;
      ASSERT_LE(std::abs(v), l.v_max_rad_s(j) * (1 + 1e-9)) << "tick " << r.tick << " joint " << i;
      if (l.a_max_rad_s2) {
        ASSERT_LE(std::abs(v - prev_v[i]) / dt, (*l.a_max_rad_s2)(j) * (1 + 1e-6) + 1e-6)
            << "tick " << r.tick << " joint " << i;
      }
      prev[i] = r.q_cmd[i];
      prev_v[i] = v;
    }
  }
}

std::vector<ScriptEntry> busy_script() {
  // Full-speed moves, a preemption mid-move, a stop mid-move, targets at the margin.
  std::vector<double> edge = deg({166, 101, -166, -4, 166, 215, -166});
  for (double& v : edge) v += (v > 0 ? -1.0 : 1.0) * 1.0 * kDeg;  // exactly at the limit minus 1 deg margin
  edge[3] = -4.0 * kDeg - 1.0 * kDeg;
  edge[5] = 215.0 * kDeg - 1.0 * kDeg;
  return {{0, move_joints(1, kTargetA, 1.0)},
          {400, move_joints(2, kTargetB, 1.0)},   // preempts 1 mid-motion
          {900, simple(3, RequestKind::kStop)},   // stops 2 mid-motion
          {1500, move_joints(4, edge, 1.0)},
          {5000, move_joints(5, kStart, 1.0)}};
}

TEST(Controller, CommandsNeverExceedPositionOrVelocityLimits) {
  Session s(shipped_config(), busy_script(), 8000);
  s.run();
  expect_limits_held(s);
  EXPECT_EQ(reply_kinds(s.io, 1).back(), ReplyKind::kFailed);
  EXPECT_NE(last_reason(s.io, 1).find("preempted by request 2"), std::string::npos);
  EXPECT_NE(last_reason(s.io, 2).find("stopped by request 3"), std::string::npos);
  EXPECT_EQ(reply_kinds(s.io, 3).back(), ReplyKind::kCompleted);
  EXPECT_EQ(reply_kinds(s.io, 4).back(), ReplyKind::kCompleted);
  EXPECT_EQ(reply_kinds(s.io, 5).back(), ReplyKind::kCompleted);
}

TEST(Controller, CommandsNeverExceedAccelerationLimitsWhenConfigured) {
  Session s(fci_config(), busy_script(), 8000);
  s.run();
  expect_limits_held(s);
  EXPECT_EQ(reply_kinds(s.io, 5).back(), ReplyKind::kCompleted);
  // The preemption at tick 400 reverses most joints at full speed: the generator turns the
  // velocity around within the limits itself, so the enforcer has nothing to cut.
  EXPECT_EQ(s.io.last_status().enforcer_cuts, 0u);
}

// The chapter 3 forward reach with its wall (config/demo-script.yaml keeps the axis too).
MotionRequest forward_reach(uint32_t id, bool keep_axis) {
  MotionRequest r = simple(id, RequestKind::kMovePoint);
  r.p_goal = {0.75, 0.0, 0.3};
  r.keep_axis = keep_axis;
  r.wall_count = 1;
  r.walls[0] = {{0, 0, 1}, {0, 0, 0.29}};
  return r;
}

// The commanded tool tip is never below the horizontal wall z = wall_z (forward kinematics of
// every tick's command: a tip the arm is sent past the wall is a crossing, whatever the
// planner reports).
void expect_command_never_past_wall(const Session& s, double wall_z) {
  const ArmModel<7> model = make_arm_model<7>(s.config.robot, s.config.tool);
  double deepest_m = 0.0;
  uint64_t at = 0;
  for (const TickRecord& r : s.recorder.records) {
    JointVector<7> q;
    for (int i = 0; i < 7; ++i) q(i) = r.q_cmd[static_cast<size_t>(i)];
    const double past_m = wall_z - fk(model, q)(2, 3);
    if (past_m > deepest_m) {
      deepest_m = past_m;
      at = r.tick;
    }
  }
  EXPECT_EQ(deepest_m, 0.0) << "commanded tip " << deepest_m << " m past the wall at tick " << at;
}

// The joint accelerations of the command over the ticks [from, to), rad/s^2 (largest |.|).
JointVector<7> command_acceleration(const Session& s, uint64_t from, uint64_t to) {
  const double dt = 1.0 / s.config.rate_hz;
  JointVector<7> a_max = JointVector<7>::Zero();
  for (uint64_t t = std::max<uint64_t>(from, 2); t < to; ++t) {
    for (size_t i = 0; i < 7; ++i) {
      const double a = (s.at(t).q_cmd[i] - 2 * s.at(t - 1).q_cmd[i] + s.at(t - 2).q_cmd[i]) / (dt * dt);
      a_max(static_cast<int>(i)) = std::max(a_max(static_cast<int>(i)), std::abs(a));
    }
  }
  return a_max;
}

// The last tick at which the command moved.
uint64_t last_moving_tick(const Session& s) {
  uint64_t last = 0;
  for (size_t t = 1; t < s.recorder.records.size(); ++t) {
    if (s.at(t).q_cmd != s.at(t - 1).q_cmd) last = t;
  }
  return last;
}

// move_point used to cruise into the 3 mm tolerance sphere and stop dead: the command's joint
// acceleration at the end was ~1900 rad/s^2 on panda.yaml (1.9 rad/s to 0 in one tick). Now
// the approach brakes at the planning acceleration (motion.move_acceleration_rad_s2 without
// model limits). panda.yaml has no acceleration limit in the enforcer, so what is checked here
// is the motion generator's own command, untouched.
TEST(Controller, MovePointDeceleratesIntoItsGoal) {
  Session s(shipped_config(), {{10, forward_reach(1, true)}}, 9000);
  s.run();
  ASSERT_EQ(reply_kinds(s.io, 1).back(), ReplyKind::kCompleted) << last_reason(s.io, 1);
  expect_command_never_past_wall(s, 0.29);
  const uint64_t end = last_moving_tick(s);
  ASSERT_GT(end, 300u);
  // The 2x covers the straight-line estimate of each joint's remaining travel.
  const JointVector<7> a_end = command_acceleration(s, end - 200, end + 2);
  EXPECT_LE(a_end.maxCoeff(), 2.0 * s.config.move_acceleration_rad_s2) << a_end.transpose();
  // It really slowed down: the last step is at most one tick of the planning acceleration.
  for (size_t i = 0; i < 7; ++i) {
    EXPECT_LE(std::abs(s.at(end).q_cmd[i] - s.at(end - 1).q_cmd[i]), s.config.move_acceleration_rad_s2 * 1e-6 * (1 + 1e-9))
        << "joint " << i;
  }
}

// With config/panda-fci.yaml the enforcer's acceleration limits are on: every commanded
// acceleration, the end of the approach included, stays within them. (Without keep_axis; the
// keep-axis reaches on the FCI model are in FciKeepAxisForwardReachesToTheWall.)
TEST(Controller, MovePointEndsWithinTheFciAccelerationLimits) {
  Session s(fci_config(), {{10, forward_reach(1, false)}}, 9000);
  s.run();
  ASSERT_EQ(reply_kinds(s.io, 1).back(), ReplyKind::kCompleted) << last_reason(s.io, 1);
  expect_limits_held(s);
  expect_command_never_past_wall(s, 0.29);
  const uint64_t done = s.io.final_reply(1)->tick;
  const JointLimits<7> l = JointLimits<7>::from_model(make_arm_model<7>(s.config.robot, s.config.tool),
                                                      s.config.position_margin_rad, 1.0, true, 1.0);
  const JointVector<7> a_end = command_acceleration(s, done - 200, last_moving_tick(s) + 2);
  for (int i = 0; i < 7; ++i) EXPECT_LE(a_end(i), (*l.a_max_rad_s2)(i) * (1 + 1e-9)) << "joint " << i;
}

// The README's helixctl session: move-joints, move-pose (DLS), then move-point 0.35 0 0.5
// --keep-axis with a wall at z = 0.05. It used to stall 13.9 mm from the goal: the per-tick box
// lets no joint reverse within a tick, the box-optimal QP step then corrected the axis at the
// cost of the tip, and the seed's tip-only line search found no alpha. Not a local minimum:
// the same reach from the same start converges without the box (helix reach --start).
TEST(Controller, MovePointAfterTheReadmeMovesReachesItsGoal) {
  MotionRequest pose = simple(2, RequestKind::kMovePose);
  pose.ik_method = IkMethod::kDls;
  pose.T_target = {1, 0, 0, 0.4, 0, -1, 0, 0, 0, 0, -1, 0.4, 0, 0, 0, 1};  // --rpy 180 0 0
  MotionRequest point = simple(3, RequestKind::kMovePoint);
  point.p_goal = {0.35, 0.0, 0.5};
  point.keep_axis = true;
  point.wall_count = 1;
  point.walls[0] = {{0, 0, 1}, {0, 0, 0.05}};
  Session s(shipped_config(), {{0, move_joints(1, deg({10, -10, 5, -100, 0, 95, 10}))}, {3000, pose}, {8000, point}},
            14000);
  s.run();
  EXPECT_EQ(reply_kinds(s.io, 2).back(), ReplyKind::kCompleted) << last_reason(s.io, 2);
  EXPECT_EQ(reply_kinds(s.io, 3).back(), ReplyKind::kCompleted) << last_reason(s.io, 3);
  expect_limits_held(s);
}

// --- move_point on config/panda-fci.yaml: the command is what the planner planned. ---

// The README's helixctl session up to its move-point (move-joints, move-pose DLS), then `point`.
std::vector<ScriptEntry> readme_session(const MotionRequest& point) {
  MotionRequest pose = simple(2, RequestKind::kMovePose);
  pose.ik_method = IkMethod::kDls;
  pose.T_target = {1, 0, 0, 0.4, 0, -1, 0, 0, 0, 0, -1, 0.4, 0, 0, 0, 1};  // --xyz 0.4 0 0.4 --rpy 180 0 0
  return {{0, move_joints(1, deg({10, -10, 5, -100, 0, 95, 10}))}, {3000, pose}, {8000, point}};
}

MotionRequest point_request(uint32_t id, std::array<double, 3> goal, bool keep_axis, double wall_z) {
  MotionRequest r = simple(id, RequestKind::kMovePoint);
  r.p_goal = goal;
  r.keep_axis = keep_axis;
  r.wall_count = 1;
  r.walls[0] = {{0, 0, 1}, {0, 0, wall_z}};
  return r;
}

// The largest commanded joint speed at tick t, rad/s.
double command_speed(const Session& s, uint64_t t) {
  double v = 0.0;
  for (size_t i = 0; i < 7; ++i) v = std::max(v, std::abs(s.at(t).q_cmd[i] - s.at(t - 1).q_cmd[i]) * s.config.rate_hz);
  return v;
}

// Every request done (completed, or failed with a reason); the command within the FCI position,
// velocity and acceleration limits at every tick; the enforcer never had to change a command;
// each move ended with the command at rest, having come in slowly.
void expect_clean_fci_session(const Session& s) {
  expect_limits_held(s);
  EXPECT_EQ(s.io.last_status().enforcer_cuts, 0u);
  for (const ScriptEntry& e : s.io.entries()) {
    const RecordedReply* r = s.io.final_reply(e.request.id);
    ASSERT_NE(r, nullptr) << e.request.id;
    ASSERT_TRUE(r->reply.kind == ReplyKind::kCompleted || r->reply.kind == ReplyKind::kFailed) << e.request.id;
    if (r->reply.kind == ReplyKind::kFailed) {
      EXPECT_NE(r->reply.reason[0], '\0') << e.request.id;
    }
    if (r->reply.kind == ReplyKind::kCompleted) {
      EXPECT_LE(command_speed(s, r->tick), 0.01) << e.request.id << " at tick " << r->tick;
    }
  }
}

// Sim-time ticks at which each request of the session got its final reply (for the report).
std::string final_ticks(const Session& s) {
  std::string out;
  for (const ScriptEntry& e : s.io.entries()) {
    const RecordedReply* r = s.io.final_reply(e.request.id);
    out += " " + std::to_string(e.request.id) + ":" + (r == nullptr ? std::string("-") : std::to_string(r->tick)) +
           (r != nullptr && r->reply.kind == ReplyKind::kCompleted ? "" : "(" + last_reason(s.io, e.request.id) + ")");
  }
  return out;
}

TEST(Controller, FciDemoScriptCompletesWithinTheLimitsAndNothingCut) {
  Session s(fci_config(), load_script(std::string(HELIX_SOURCE_DIR) + "/config/demo-script.yaml"), 20000);
  s.run();
  for (const ScriptEntry& e : s.io.entries()) {
    EXPECT_EQ(reply_kinds(s.io, e.request.id).back(), ReplyKind::kCompleted) << final_ticks(s);
  }
  expect_clean_fci_session(s);
  std::printf("FCI demo script final replies:%s\n", final_ticks(s).c_str());
}

TEST(Controller, FciReadmeMovePointsCompleteWithinTheLimitsAndNothingCut) {
  // The README's move-point 0.45 0 0.3 --keep-axis --wall 0 0 1 0 0 0.25, and the earlier
  // README example 0.35 0 0.5 --keep-axis with a wall at z = 0.05.
  for (const MotionRequest& point : {point_request(3, {0.45, 0.0, 0.3}, true, 0.25),
                                     point_request(3, {0.35, 0.0, 0.5}, true, 0.05)}) {
    Session s(fci_config(), readme_session(point), 16000);
    s.run();
    SCOPED_TRACE(final_ticks(s));
    EXPECT_EQ(reply_kinds(s.io, 3).back(), ReplyKind::kCompleted) << last_reason(s.io, 3);
    expect_clean_fci_session(s);
    expect_command_never_past_wall(s, point.walls[0].point[2]);
    std::printf("FCI README move-point %.2f %.2f %.2f:%s\n", point.p_goal[0], point.p_goal[1], point.p_goal[2],
                final_ticks(s).c_str());
  }
}

TEST(Controller, FciKeepAxisForwardReachesToTheWall) {
  // The chapter 3 reaches with the z = 0.29 wall from the chapter 3 start pose, with and
  // without keep_axis, and 0.45 0 0.3 (they used to stall at the wall on the FCI model).
  for (const MotionRequest& point : {forward_reach(1, true), forward_reach(1, false),
                                     point_request(1, {0.45, 0.0, 0.3}, true, 0.29)}) {
    Session s(fci_config(), {{10, point}}, 12000);
    s.run();
    SCOPED_TRACE(final_ticks(s));
    EXPECT_EQ(reply_kinds(s.io, 1).back(), ReplyKind::kCompleted) << last_reason(s.io, 1);
    expect_clean_fci_session(s);
    expect_command_never_past_wall(s, point.walls[0].point[2]);
    std::printf("FCI move-point %.2f %.2f %.2f keep_axis %d:%s\n", point.p_goal[0], point.p_goal[1], point.p_goal[2],
                point.keep_axis ? 1 : 0, final_ticks(s).c_str());
  }
}

// A move taken over mid-motion by one in another direction, on the FCI model: the new move
// turns the velocity within the acceleration limits (no enforcer cut) and completes at rest.
TEST(Controller, FciPreemptingMovesTurnWithinTheLimitsAndNothingCut) {
  std::vector<double> joint1_only = kStart, joint2_only = kStart;
  joint1_only[0] += 60.0 * kDeg;
  joint2_only[1] += 40.0 * kDeg;
  const std::vector<std::vector<ScriptEntry>> scripts = {
      // perpendicular in joint space, joint 1 at full speed when it is taken over
      {{0, move_joints(1, joint1_only, 1.0)}, {300, move_joints(2, joint2_only, 1.0)}},
      // reversed, taken over while still accelerating
      {{0, move_joints(1, kTargetA, 1.0)}, {150, move_joints(2, kStart, 1.0)}},
      // a move_point on its way to the wall, taken over by a joint move
      {{10, forward_reach(1, true)}, {700, move_joints(2, kStart, 0.5)}},
  };
  for (const std::vector<ScriptEntry>& script : scripts) {
    Session s(fci_config(), script, 8000);
    s.run();
    SCOPED_TRACE(final_ticks(s));
    EXPECT_EQ(reply_kinds(s.io, 1).back(), ReplyKind::kFailed);
    EXPECT_NE(last_reason(s.io, 1).find("preempted by request 2"), std::string::npos);
    EXPECT_EQ(reply_kinds(s.io, 2).back(), ReplyKind::kCompleted) << last_reason(s.io, 2);
    expect_clean_fci_session(s);
  }
}

TEST(Controller, StopDeceleratesThenHolds) {
  Session s(shipped_config(), {{0, move_joints(1, kTargetB, 1.0)}, {300, simple(2, RequestKind::kStop)}}, 2000);
  s.run();
  EXPECT_EQ(s.at(299).state, ControllerState::kMoving);
  EXPECT_EQ(s.at(300).state, ControllerState::kHolding);
  EXPECT_EQ(reply_kinds(s.io, 2), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kCompleted}));
  const uint64_t at_rest = s.io.final_reply(2)->tick;
  EXPECT_GT(at_rest, 310u);  // decelerated over many ticks, not in one
  EXPECT_EQ(s.at(1999).state, ControllerState::kHolding);
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(s.at(1999).q_cmd[i], s.at(at_rest).q_cmd[i]);
}

TEST(Controller, HoldFromIdleAndMoveFromHolding) {
  Session s(shipped_config(), {{5, simple(1, RequestKind::kHold)}, {50, move_joints(2, kTargetA, 1.0)}}, 2000);
  s.run();
  EXPECT_EQ(reply_kinds(s.io, 1), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kCompleted}));
  EXPECT_EQ(s.at(10).state, ControllerState::kHolding);
  EXPECT_EQ(s.at(50).state, ControllerState::kMoving);
  EXPECT_EQ(reply_kinds(s.io, 2).back(), ReplyKind::kCompleted);
  EXPECT_EQ(s.at(1999).state, ControllerState::kIdle);
}

TEST(Controller, HoldWhileMovingHolds) {
  Session s(shipped_config(), {{0, move_joints(1, kTargetA, 1.0)}, {100, simple(2, RequestKind::kHold)}}, 1000);
  s.run();
  EXPECT_EQ(s.at(100).state, ControllerState::kHolding);
  EXPECT_EQ(reply_kinds(s.io, 1).back(), ReplyKind::kFailed);
  EXPECT_EQ(s.at(999).state, ControllerState::kHolding);
}

struct FaultCase {
  FaultyArm::Fault fault;
  const char* reason;
};

TEST(Controller, BackendFaultsHoldTheArmUntilRecover) {
  for (const FaultCase& f : {FaultCase{FaultyArm::Fault::kReadError, "backend error: reading"},
                             FaultCase{FaultyArm::Fault::kWriteError, "backend error: the arm refused"},
                             FaultCase{FaultyArm::Fault::kNanReading, "non-finite measured q[2]"},
                             FaultCase{FaultyArm::Fault::kNoData, "no joint state from the arm for 51.0 ms"}}) {
    Session s(shipped_config(),
              {{0, move_joints(1, kTargetA, 1.0)},
               {400, move_joints(2, kTargetB, 1.0)},  // rejected: in fault
               {1200, simple(3, RequestKind::kRecover)},
               {1300, move_joints(4, kStart, 1.0)}},
              4000);
    s.arm.fault = f.fault;
    s.arm.from_tick = 200;
    s.arm.until_tick = 300;
    EXPECT_EQ(s.run(), 0);
    SCOPED_TRACE(f.reason);
    const uint64_t fault_tick = s.io.final_reply(1)->tick;
    EXPECT_GE(fault_tick, 200u);
    EXPECT_EQ(s.at(fault_tick).state, ControllerState::kFault);
    EXPECT_EQ(reply_kinds(s.io, 1).back(), ReplyKind::kFailed);
    EXPECT_NE(last_reason(s.io, 1).find(f.reason), std::string::npos) << last_reason(s.io, 1);
    EXPECT_EQ(reply_kinds(s.io, 2), (std::vector<ReplyKind>{ReplyKind::kRejected}));
    EXPECT_NE(last_reason(s.io, 2).find("in fault"), std::string::npos);
    EXPECT_NE(last_reason(s.io, 2).find("send recover first"), std::string::npos);
    // Held: the command comes to rest and stays.
    EXPECT_EQ(s.at(1100).state, ControllerState::kFault);
    for (size_t i = 0; i < 7; ++i) EXPECT_EQ(s.at(1100).q_cmd[i], s.at(1199).q_cmd[i]);
    EXPECT_EQ(reply_kinds(s.io, 3), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kCompleted}));
    EXPECT_EQ(s.at(1250).state, ControllerState::kIdle);
    EXPECT_EQ(reply_kinds(s.io, 4).back(), ReplyKind::kCompleted);
  }
}

TEST(Controller, ConsecutiveOverrunsFault) {
  Session s(shipped_config(), {{0, move_joints(1, kTargetA, 0.3)}}, 1000);
  // The observer runs inside the tick: advancing the simulated clock there makes the tick late.
  s.recorder.hook = [&](const TickRecord& r) {
    if (r.tick >= 100 && r.tick < 110) s.clock.advance_ns(1'500'000);             // 10 in a row: fault
    if (r.tick >= 20 && r.tick < 60 && r.tick % 2 == 0) s.clock.advance_ns(1'500'000);  // isolated: no fault
  };
  s.run();
  EXPECT_EQ(s.counters.overruns, 30u);
  EXPECT_EQ(s.at(99).state, ControllerState::kMoving);
  EXPECT_EQ(s.at(109).state, ControllerState::kMoving);  // the 10th overrun is seen by the next tick
  EXPECT_EQ(s.at(110).state, ControllerState::kFault);
  EXPECT_NE(last_reason(s.io, 1).find("10 consecutive overruns"), std::string::npos) << last_reason(s.io, 1);
}

double max_gap(const TickRecord& r, const std::vector<double>& q) {
  double gap = 0.0;
  for (size_t i = 0; i < q.size(); ++i) gap = std::max(gap, std::abs(r.q_cmd[i] - q[i]));
  return gap;
}

// The arm stops answering mid-move and comes back at another pose (a driver killed and
// restarted): the faulted command must start again from where the arm is, never pull it back
// to the old command, and nothing moves until recover.
TEST(Controller, AfterLostContactTheCommandRestartsFromTheArmAndNothingMovesUntilRecover) {
  Session s(shipped_config(),
            {{10, move_joints(1, kTargetA)}, {1200, simple(2, RequestKind::kRecover)}, {1300, move_joints(3, kStart)}},
            5000);
  s.arm.fault = FaultyArm::Fault::kNoData;
  s.arm.from_tick = 300;
  s.arm.until_tick = 600;
  s.arm.restart_q_rad = kTargetB;
  s.run();
  EXPECT_EQ(reply_kinds(s.io, 1).back(), ReplyKind::kFailed);
  EXPECT_NE(last_reason(s.io, 1).find("no joint state from the arm"), std::string::npos) << last_reason(s.io, 1);
  for (uint64_t t = 600; t < 1200; ++t) {
    ASSERT_EQ(s.at(t).state, ControllerState::kFault) << t;
    ASSERT_LE(max_gap(s.at(t), kTargetB), 1e-12) << "tick " << t << ": the command left the arm's pose";
    for (size_t i = 0; i < 7; ++i) ASSERT_NEAR(s.at(t).q[i], kTargetB[i], 1e-12) << "tick " << t << " joint " << i;
  }
  EXPECT_EQ(reply_kinds(s.io, 2), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kCompleted}));
  EXPECT_LE(max_gap(s.at(1299), kTargetB), 1e-12);  // recovered where the arm is, at rest
  EXPECT_EQ(reply_kinds(s.io, 3).back(), ReplyKind::kCompleted);
  EXPECT_EQ(s.counters.overruns, 0u);
}

// A recover while the arm still sends nothing is refused: there is no pose to restart from.
TEST(Controller, RecoverIsRefusedWhileTheArmSendsNothing) {
  Session s(shipped_config(), {{400, simple(1, RequestKind::kRecover)}}, 500);
  s.arm.fault = FaultyArm::Fault::kNoData;
  s.arm.from_tick = 100;
  s.run();
  EXPECT_EQ(reply_kinds(s.io, 1), (std::vector<ReplyKind>{ReplyKind::kRejected}));
  EXPECT_NE(last_reason(s.io, 1).find("no joint state from the arm since the fault"), std::string::npos)
      << last_reason(s.io, 1);
  EXPECT_EQ(s.at(499).state, ControllerState::kFault);
}

// The arm turns up far from the command without a stale period (a restart faster than the
// stale timeout): the gap faults, and the command is set to the arm instead of closing it.
TEST(Controller, AGapBetweenMeasuredAndCommandedFaultsInsteadOfJumping) {
  Session s(shipped_config(), {}, 400);
  s.arm.fault = FaultyArm::Fault::kNoData;
  s.arm.from_tick = 100;
  s.arm.until_tick = 110;  // 10 ms: inside the 50 ms stale timeout
  s.arm.restart_q_rad = kTargetB;
  s.run();
  EXPECT_EQ(s.at(109).state, ControllerState::kIdle);
  EXPECT_EQ(s.at(110).state, ControllerState::kFault);
  for (uint64_t t = 110; t < 400; ++t) ASSERT_LE(max_gap(s.at(t), kTargetB), 1e-12) << t;
  EXPECT_NE(std::string(s.io.last_status().fault_reason.data()).find("rad from the command (limit 0.1 rad)"),
            std::string::npos)
      << s.io.last_status().fault_reason.data();
}

TEST(Controller, RecoverWhenNotInFaultIsHarmless) {
  Session s(shipped_config(), {{3, simple(1, RequestKind::kRecover)}}, 10);
  s.run();
  EXPECT_EQ(reply_kinds(s.io, 1), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kCompleted}));
  EXPECT_NE(last_reason(s.io, 1).find("not in fault"), std::string::npos);
  EXPECT_EQ(s.at(9).state, ControllerState::kIdle);
}

TEST(Controller, BadRequestsAreRejectedWithTheirReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> q_nan = kTargetA;
  q_nan[4] = nan;
  std::vector<double> q_out = kTargetA;
  q_out[1] = 101.5 * kDeg;  // inside the model's limit, outside the 1 deg margin
  std::vector<ScriptEntry> script;
  auto add = [&](MotionRequest r) { script.push_back({5, r}); };
  add(move_joints(1, q_nan));
  add(move_joints(2, deg({0, 0, 0, -90, 0, 90})));
  add(move_joints(3, q_out));
  add(move_joints(4, kTargetA, 0.0));
  add(move_joints(5, kTargetA, 1.5));
  add(move_joints(6, kTargetA, nan));
  add(move_joints(14, kTargetA, 1e-300));  // would never finish
  MotionRequest pose = simple(7, RequestKind::kMovePose);
  pose.T_target = {1, 0, 0, 0.3, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1};
  pose.ik_method = static_cast<IkMethod>(9);
  add(pose);
  pose.id = 8;
  pose.ik_method = IkMethod::kDls;
  pose.T_target[0] = 1.1;  // not a rotation
  add(pose);
  pose.id = 9;
  pose.T_target[0] = 1.0;
  pose.T_target[7] = std::numeric_limits<double>::infinity();
  add(pose);
  MotionRequest unknown = simple(10, static_cast<RequestKind>(42));
  add(unknown);
  add(move_joints(0, kTargetA));
  MotionRequest point = simple(11, RequestKind::kMovePoint);
  point.p_goal = {0.5, 0.0, nan};
  add(point);
  point.id = 12;
  point.p_goal = {3.0, 0.0, 0.4};  // 3 m away: beyond any Panda pose (reach bound 1.42 m)
  add(point);
  MotionRequest behind = forward_reach(15, true);
  behind.p_goal = {0.5, 0.0, 0.2};  // below the z = 0.29 wall
  add(behind);
  pose.id = 13;
  pose.T_target[7] = 0.0;
  pose.T_target[3] = std::numeric_limits<double>::max();
  add(pose);
  std::vector<std::pair<uint32_t, std::string>> expected = {
      {1, "q_target[4] is not a finite number"},
      {2, "wrong joint count: q_target has 6 values, the arm has 7 joints"},
      {3, "q_target[1] = 1.77151 rad is outside joint 2's limits [-1.74533, 1.74533] rad (with margin)"},
      {4, "speed_scale 0 is outside [0.001, 1] (a fraction of the velocity limits)"},
      {5, "speed_scale 1.5 is outside [0.001, 1] (a fraction of the velocity limits)"},
      {6, "speed_scale nan is outside [0.001, 1] (a fraction of the velocity limits)"},
      {15, "p_goal is 0.09 m behind wall 0: it cannot be reached"},
      {14, "speed_scale 1e-300 is outside [0.001, 1] (a fraction of the velocity limits)"},
      {7, "unknown IK method 9"},
      {8, "T_target is not a rigid transform"},
      {9, "T_target[1][3] is not a finite number"},
      {10, "unknown request kind 42"},
      {0, "request id 0 is reserved"},
      {12, "p_goal (3, 0, 0.4) is 3.02655 m from the base, beyond the arm's reach of 1.421 m"},
      {13, "T_target's position (1.79769e+308, 0, 0.5) is inf m from the base, beyond the arm's reach of 1.421 m"},
  };
  Session s(shipped_config(), script, 200);
  s.run();
  for (const auto& [id, reason] : expected) {
    EXPECT_EQ(reply_kinds(s.io, id), (std::vector<ReplyKind>{ReplyKind::kRejected})) << id;
    EXPECT_NE(last_reason(s.io, id).find(reason), std::string::npos) << id << ": " << last_reason(s.io, id);
  }
  EXPECT_EQ(reply_kinds(s.io, 11), (std::vector<ReplyKind>{ReplyKind::kRejected}));
  EXPECT_NE(last_reason(s.io, 11).find("p_goal[2] is not a finite number"), std::string::npos) << last_reason(s.io, 11);
  // The loop kept its rate and the arm never moved.
  EXPECT_EQ(s.counters.ticks, 200u);
  EXPECT_EQ(s.counters.overruns, 0u);
  for (const TickRecord& r : s.recorder.records) {
    EXPECT_EQ(r.state, ControllerState::kIdle);
    for (size_t i = 0; i < 7; ++i) ASSERT_EQ(r.q_cmd[i], kStart[i]);
  }
}

TEST(Controller, AFloodIsTakenAFewRequestsATick) {
  std::vector<ScriptEntry> script;
  for (uint32_t id = 1; id <= 1000; ++id) script.push_back({0, move_joints(id, deg({0, 0, 0, -90, 0, 90}))});
  Session s(shipped_config(), script, 400);
  s.run();
  // max_requests_per_tick = 4: 1000 requests need 250 ticks, each gets its reason.
  EXPECT_EQ(s.io.replies().size(), 1000u);
  EXPECT_EQ(s.io.replies().back().tick, 249u);
  for (const RecordedReply& r : s.io.replies()) EXPECT_EQ(r.reply.kind, ReplyKind::kRejected);
  EXPECT_EQ(s.counters.ticks, 400u);
}

}  // namespace
}  // namespace helix::runtime
