// execute_trajectory through the deterministic script runner (the same controller code as
// helixd): timed trajectories from a seeded generator accepted or refused as the limits say and
// followed to 1e-6 rad of their interpolation, untimed ones timed through every waypoint,
// refusals before the arm moves naming the waypoint and joint, replacement of a running motion
// within Franka's checks, an empty trajectory as a stop, malformed requests rejected.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <random>

#include "helix/planners/franka_signal_check.hpp"
#include "helix/planners/generator_limits.hpp"
#include "helix/planners/joint_trajectory.hpp"
#include "runtime_test_support.hpp"
#include "script/script.hpp"
#include "types/trajectory_payload.hpp"

namespace helix::runtime {
namespace {

using namespace helix::runtime::testing;

const std::vector<double> kStart = deg({0, 0, 0, -90, 0, 90, 0});
const std::vector<double> kTargetA = deg({30, -20, 15, -120, 20, 110, 45});

using TrajectoryRun = ScriptedRun;

JointVector<7> start_q() {
  JointVector<7> v;
  for (int i = 0; i < 7; ++i) v(i) = kStart[static_cast<size_t>(i)];
  return v;
}

// The recorded stream through Franka's checks with the model's published limits, from rest.
int signal_violations(const TrajectoryRun& r) {
  const ArmModel<7> model = make_arm_model<7>(r.config.robot, r.config.tool);
  FrankaSignalCheck<7> check(model.v_max_rad_s, *model.a_max_rad_s2, *model.j_max_rad_s3, 1.0 / r.config.rate_hz);
  check.reset(start_q());
  check.begin_motion();
  for (size_t t = 0; t < r.recorder.records.size(); ++t) check.push(r.q_cmd(t));
  check.end_motion();
  return check.counts().total();
}

ScriptEntry trajectory_entry(uint64_t tick, uint32_t id, std::shared_ptr<const TrajectoryPayload> points) {
  ScriptEntry e;
  e.tick = tick;
  e.request.id = id;
  e.request.kind = RequestKind::kExecuteTrajectory;
  e.trajectory = std::move(points);
  return e;
}

using Waypoints = std::vector<JointWaypoint<7>>;

std::shared_ptr<TrajectoryPayload> payload_of(const Waypoints& points) {
  auto p = std::make_shared<TrajectoryPayload>();
  p->point_count = static_cast<uint16_t>(points.size());
  p->joint_count = 7;
  p->has_times = !points.empty() && points[0].time_from_start_s.has_value();
  p->has_velocities = !points.empty() && points[0].dq.has_value();
  p->has_accelerations = !points.empty() && points[0].ddq.has_value();
  for (size_t k = 0; k < points.size(); ++k) {
    if (p->has_times) p->time_from_start_s[k] = *points[k].time_from_start_s;
    for (size_t i = 0; i < 7; ++i) {
      p->q[k][i] = points[k].q(static_cast<int>(i));
      if (p->has_velocities) p->dq[k][i] = (*points[k].dq)(static_cast<int>(i));
      if (p->has_accelerations) p->ddq[k][i] = (*points[k].ddq)(static_cast<int>(i));
    }
  }
  return p;
}

// The generator's limits as the model publishes them less libfranka's margins (what the test
// judges against; the controller plans a hair inside them).
OtgLimits<7> model_limits(const config::DaemonConfig& c) {
  return generator_limits(make_arm_model<7>(c.robot, c.tool), "the daemon's model");
}

// Largest backward-difference velocity, acceleration and jerk of the interpolation sampled
// every dt from rest at the start (three ticks held at the end), each as a share of its limit.
double peak_share(const JointTrajectory<7>& tr, const OtgLimits<7>& l, double dt) {
  JointVector<7> q1 = start_q(), q2 = start_q(), q3 = start_q();
  double peak = 0.0;
  const long ticks = static_cast<long>(std::ceil(tr.duration() / dt - 1e-9)) + 3;
  for (long m = 1; m <= ticks; ++m) {
    const JointVector<7> q = tr.at(static_cast<double>(m) * dt).q;
    const JointVector<7> v = (q - q1) / dt;
    const JointVector<7> a = (q - 2 * q1 + q2) / (dt * dt);
    const JointVector<7> j = (q - 3 * q1 + 3 * q2 - q3) / (dt * dt * dt);
    peak = std::max({peak, (v.cwiseAbs().array() / l.v_max.array()).maxCoeff(),
                     (a.cwiseAbs().array() / l.a_max.array()).maxCoeff(),
                     (j.cwiseAbs().array() / l.j_max.array()).maxCoeff()});
    q3 = q2;
    q2 = q1;
    q1 = q;
  }
  return peak;
}

// A seeded timed trajectory: 2 to 6 waypoints within 0.3 rad of the start, 0.5 to 1.5 s apart
// (on the 1 ms grid; `hurried`: 0.05 to 0.15 s, mostly beyond the limits), cubic or quintic
// (the last at rest).
Waypoints random_timed(std::mt19937& rng, bool quintic, bool hurried) {
  std::uniform_real_distribution<double> offset(-0.3, 0.3), gap(0.5, 1.5), speed(-0.3, 0.3), accel(-1.0, 1.0);
  const int count = std::uniform_int_distribution<int>(2, 6)(rng);
  Waypoints w(static_cast<size_t>(count));
  double t = 0.0;
  for (int k = 0; k < count; ++k) {
    JointWaypoint<7>& p = w[static_cast<size_t>(k)];
    t += std::round(gap(rng) * (hurried ? 100.0 : 1000.0)) / 1000.0;
    p.time_from_start_s = t;
    for (int i = 0; i < 7; ++i) p.q(i) = kStart[static_cast<size_t>(i)] + offset(rng);
    const bool last = k == count - 1;
    p.dq = JointVector<7>::Zero();
    if (!last) {
      for (int i = 0; i < 7; ++i) (*p.dq)(i) = speed(rng);
    }
    if (quintic) {
      p.ddq = JointVector<7>::Zero();
      if (!last) {
        for (int i = 0; i < 7; ++i) (*p.ddq)(i) = accel(rng);
      }
    }
  }
  return w;
}

// 60 seeded timed trajectories on panda-fci.yaml: where the interpolation stays clearly inside
// Franka's limits (peak below 95% of them) the controller follows it to 1e-6 rad tick by tick
// and completes with a clean stream; where it clearly leaves them (above 105%) the request
// fails before the arm moves, naming a waypoint and a joint.
TEST(ControllerTrajectory, TimedTrajectoriesAreFollowedOrRefusedAsTheLimitsSay) {
  const config::DaemonConfig config = fci_config();
  const OtgLimits<7> limits = model_limits(config);
  const double dt = 1.0 / config.rate_hz;
  std::mt19937 rng(20261215);
  int followed = 0, refused = 0, unclear = 0;
  for (int n = 0; n < 60; ++n) {
    const Waypoints w = random_timed(rng, n % 2 == 0, n % 3 == 0);
    JointTrajectory<7> tr;
    for (const auto& p : w) tr.push_back(p);
    OtgState<7> rest;
    rest.q = start_q();
    rest.dq.setZero();
    rest.ddq.setZero();
    ASSERT_TRUE(tr.plan(rest, limits, JointVector<7>::Constant(-10), JointVector<7>::Constant(10)).ok());
    const double share = peak_share(tr, limits, dt);
    SCOPED_TRACE("trajectory " + std::to_string(n) + ", peak " + std::to_string(share) + " of the limits");
    if (share > 0.95 && share < 1.05) {
      ++unclear;
      continue;
    }
    const uint64_t t0 = 20;
    const size_t ticks = t0 + static_cast<size_t>(tr.duration() / dt) + 600;
    TrajectoryRun r(config, {trajectory_entry(t0, 1, payload_of(w))}, ticks);
    r.run();
    const std::string reason = last_reason(r.io, 1);
    if (share <= 0.95) {
      ++followed;
      ASSERT_EQ(reply_kinds(r.io, 1), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kCompleted})) << reason;
      EXPECT_NE(reason.find("as timed"), std::string::npos) << reason;
      // Tick t0 commands the interpolation at dt, and so on to the last waypoint.
      const long steps = static_cast<long>(std::ceil(tr.duration() / dt - 1e-9));
      double worst = 0.0;
      for (long m = 1; m <= steps; ++m) {
        const JointVector<7> expected = tr.at(std::min(static_cast<double>(m) * dt, tr.duration())).q;
        worst = std::max(worst, (r.q_cmd(t0 + static_cast<size_t>(m) - 1) - expected).cwiseAbs().maxCoeff());
      }
      EXPECT_LE(worst, 1e-6);
      EXPECT_EQ(signal_violations(r), 0);
      EXPECT_EQ(r.io.last_status().enforcer_cuts, 0u);
    } else {
      ++refused;
      ASSERT_EQ(reply_kinds(r.io, 1).back(), ReplyKind::kFailed) << reason;
      EXPECT_NE(reason.find("refused before moving"), std::string::npos) << reason;
      EXPECT_NE(reason.find("waypoint"), std::string::npos) << reason;
      EXPECT_NE(reason.find("joint"), std::string::npos) << reason;
      for (size_t t = 0; t < r.recorder.records.size(); ++t) ASSERT_EQ(r.q_cmd(t), start_q()) << "tick " << t;
    }
  }
  std::printf("timed trajectories: %d followed, %d refused, %d within 5%% of a limit (not judged)\n", followed,
              refused, unclear);
  EXPECT_GE(followed, 10);
  EXPECT_GE(refused, 10);
}

// Positions only, timed: the generator's profile stretched to each segment's time; the stream
// is exactly at each waypoint at its time.
TEST(ControllerTrajectory, PositionsOnlyTimedPassesEveryWaypointAtItsTime) {
  const config::DaemonConfig config = fci_config();
  Waypoints w(3);
  const std::vector<std::vector<double>> q = {deg({10, -10, 5, -100, 5, 100, 10}), deg({-10, 10, -5, -80, -5, 80, -10}),
                                              deg({0, 0, 0, -90, 0, 90, 0})};
  const std::vector<double> times = {1.0, 2.0, 3.5};
  for (size_t k = 0; k < 3; ++k) {
    for (int i = 0; i < 7; ++i) w[k].q(i) = q[k][static_cast<size_t>(i)];
    w[k].time_from_start_s = times[k];
  }
  const uint64_t t0 = 20;
  TrajectoryRun r(config, {trajectory_entry(t0, 1, payload_of(w))}, 4200);
  r.run();
  ASSERT_EQ(reply_kinds(r.io, 1).back(), ReplyKind::kCompleted) << last_reason(r.io, 1);
  for (size_t k = 0; k < 3; ++k) {
    const size_t tick = t0 + static_cast<size_t>(std::lround(times[k] * 1000.0)) - 1;
    EXPECT_LE((r.q_cmd(tick) - w[k].q).cwiseAbs().maxCoeff(), 1e-9) << "waypoint " << k + 1;
  }
  EXPECT_EQ(signal_violations(r), 0);
  EXPECT_EQ(r.io.last_status().enforcer_cuts, 0u);
}

// Untimed: helix times it through every waypoint and says how long it took; the speed scale
// slows it down.
TEST(ControllerTrajectory, UntimedTrajectoryIsTimedThroughEveryWaypoint) {
  const config::DaemonConfig config = fci_config();
  Waypoints w(4);
  const std::vector<std::vector<double>> q = {deg({20, -10, 10, -110, 10, 100, 20}), deg({40, 0, 20, -100, 20, 110, 40}),
                                              deg({0, 20, -20, -70, -20, 80, 0}), deg({0, 0, 0, -90, 0, 90, 0})};
  for (size_t k = 0; k < 4; ++k) {
    for (int i = 0; i < 7; ++i) w[k].q(i) = q[k][static_cast<size_t>(i)];
  }
  double durations[2] = {0, 0};
  for (int s = 0; s < 2; ++s) {
    auto points = payload_of(w);
    ScriptEntry e = trajectory_entry(20, 1, points);
    e.request.speed_scale = s == 0 ? 1.0 : 0.5;
    TrajectoryRun r(config, {e}, 12000);
    r.run();
    const std::string reason = last_reason(r.io, 1);
    ASSERT_EQ(reply_kinds(r.io, 1).back(), ReplyKind::kCompleted) << reason;
    EXPECT_NE(reason.find("timed by helix"), std::string::npos) << reason;
    ASSERT_EQ(std::sscanf(reason.c_str(), "4 waypoints in %lf s", &durations[s]), 1) << reason;
    // Every waypoint passed: some tick's command within one tick's travel of it.
    const double v_max = model_limits(config).v_max.maxCoeff();
    for (size_t k = 0; k < 4; ++k) {
      double nearest = 1e9;
      for (size_t t = 20; t < r.recorder.records.size(); ++t) {
        nearest = std::min(nearest, (r.q_cmd(t) - w[k].q).cwiseAbs().maxCoeff());
      }
      EXPECT_LE(nearest, v_max * 1e-3) << "waypoint " << k + 1;
    }
    EXPECT_LE((r.q_cmd(r.recorder.records.size() - 1) - w[3].q).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(signal_violations(r), 0);
    EXPECT_EQ(r.io.last_status().enforcer_cuts, 0u);
  }
  // Half the speed: twice the time, to the planner's rounding of the stretched profile.
  EXPECT_NEAR(durations[1], 2.0 * durations[0], 0.01 * durations[0]);
}

// A dense untimed path (120 waypoints 0.5 deg apart on a curve) with a blend tolerance: the
// commanded stream passes every waypoint within it, ends exactly at the last, stays within
// Franka's checks, and takes less time than through every waypoint exactly; the reply says so.
TEST(ControllerTrajectory, BlendedUntimedTrajectoryPassesEveryWaypointWithinTheTolerance) {
  const config::DaemonConfig config = fci_config();
  Waypoints w(120);
  for (size_t k = 0; k < w.size(); ++k) {
    const double s = 2.0 * M_PI * static_cast<double>(k + 1) / static_cast<double>(w.size());
    w[k].q = start_q();
    for (int i = 0; i < 7; ++i) w[k].q(i) += 0.15 * (std::sin(s + 0.6 * i) - std::sin(0.6 * i));
  }
  constexpr double kTolerance = 0.005;
  double durations[2] = {0, 0};
  for (int blended = 0; blended < 2; ++blended) {
    SCOPED_TRACE(blended ? "blended" : "exact");
    auto points = payload_of(w);
    points->blend_tolerance_rad = blended ? kTolerance : 0.0;
    TrajectoryRun r(config, {trajectory_entry(20, 1, points)}, 12000);
    r.run();
    const std::string reason = last_reason(r.io, 1);
    ASSERT_EQ(reply_kinds(r.io, 1).back(), ReplyKind::kCompleted) << reason;
    ASSERT_EQ(std::sscanf(reason.c_str(), "120 waypoints in %lf s", &durations[blended]), 1) << reason;
    int said_blended = 0;
    double said_within = 0.0;
    const size_t at = reason.find("; ");
    if (blended) {
      std::printf("blended: %s\n", reason.c_str());
      ASSERT_NE(at, std::string::npos) << reason;
      ASSERT_EQ(std::sscanf(reason.c_str() + at, "; %d blended, within %lf rad", &said_blended, &said_within), 2)
          << reason;
      EXPECT_GT(said_blended, 60) << reason;
    } else {
      EXPECT_EQ(at, std::string::npos) << reason;
    }
    double worst = 0.0;
    for (size_t k = 0; k < w.size(); ++k) {
      double nearest = 1e9;
      for (size_t t = 20; t < r.recorder.records.size(); ++t) {
        nearest = std::min(nearest, (r.q_cmd(t) - w[k].q).cwiseAbs().maxCoeff());
      }
      worst = std::max(worst, nearest);
    }
    EXPECT_LE(worst, blended ? kTolerance : model_limits(config).v_max.maxCoeff() * 1e-3);
    // The reply's figure (3 digits) is measured on the same command ticks, near each waypoint's
    // place on the path: no nearer tick elsewhere can make it smaller than this.
    if (blended) {
      EXPECT_LE(worst, said_within * 1.005) << "the reply's figure is the commanded stream's";
    }
    EXPECT_LE((r.q_cmd(r.recorder.records.size() - 1) - w.back().q).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(signal_violations(r), 0);
    EXPECT_EQ(r.io.last_status().enforcer_cuts, 0u);
  }
  std::printf("120 waypoints: %.4f s exactly, %.4f s blended within %.3g rad\n", durations[0], durations[1], kTolerance);
  EXPECT_LT(durations[1], 0.8 * durations[0]);
}

// A first waypoint too soon, a velocity jump and an end in motion are refused before the arm
// moves; the reason names the waypoint and the joint.
TEST(ControllerTrajectory, InfeasibleTrajectoriesAreRefusedBeforeTheArmMoves) {
  const config::DaemonConfig config = fci_config();
  struct Case {
    const char* name;
    Waypoints points;
    const char* expected;
  };
  std::vector<Case> cases;
  {
    Waypoints w(1);  // joint 1 by 1 rad in 50 ms
    w[0].q = start_q();
    w[0].q(0) += 1.0;
    w[0].time_from_start_s = 0.05;
    cases.push_back({"too soon", w, "waypoint 1 of 1, joint 1"});
  }
  {
    Waypoints w(3);  // joint 3 asked for 2 rad/s at waypoint 2 with a cubic: jerk far beyond
    for (size_t k = 0; k < 3; ++k) {
      w[k].q = start_q();
      w[k].dq = JointVector<7>::Zero();
      w[k].time_from_start_s = 1.0 + static_cast<double>(k);
    }
    w[1].q(2) += 0.3;
    (*w[1].dq)(2) = 2.0;
    // Its acceleration jumps where waypoint 2's segment ends and the next begins: the first
    // tick of segment 3.
    cases.push_back({"velocity", w, "jerk_limit_exceeded at waypoint 3 of 3, joint 3"});
  }
  {
    Waypoints w(2);  // the last waypoint still moving
    for (size_t k = 0; k < 2; ++k) {
      w[k].q = start_q();
      w[k].dq = JointVector<7>::Zero();
      w[k].time_from_start_s = 1.0 + static_cast<double>(k);
    }
    w[1].q(5) += 0.2;
    (*w[1].dq)(5) = 0.5;
    cases.push_back({"end moving", w, "end_not_at_rest"});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    TrajectoryRun r(config, {trajectory_entry(10, 1, payload_of(c.points))}, 400);
    r.run();
    const std::string reason = last_reason(r.io, 1);
    EXPECT_EQ(reply_kinds(r.io, 1), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kFailed})) << reason;
    EXPECT_NE(reason.find(c.expected), std::string::npos) << reason;
    for (size_t t = 0; t < r.recorder.records.size(); ++t) ASSERT_EQ(r.q_cmd(t), start_q()) << "tick " << t;
  }
}

// Malformed waypoints are rejected with the request, naming what is wrong.
TEST(ControllerTrajectory, MalformedTrajectoriesAreRejected) {
  const config::DaemonConfig config = fci_config();
  Waypoints ok(2);
  for (size_t k = 0; k < 2; ++k) {
    ok[k].q = start_q();
    ok[k].time_from_start_s = 1.0 + static_cast<double>(k);
  }
  struct Case {
    const char* name;
    std::function<void(TrajectoryPayload&)> spoil;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"joint count", [](TrajectoryPayload& p) { p.joint_count = 6; }, "the waypoints have 6 joints, the arm has 7"},
      {"NaN", [](TrajectoryPayload& p) { p.q[1][4] = std::nan(""); }, "waypoint 2, joint 5: not a finite number"},
      {"time order", [](TrajectoryPayload& p) { p.time_from_start_s[1] = 0.5; }, "waypoint 2: time_from_start 0.5"},
      {"range", [](TrajectoryPayload& p) { p.q[0][3] = 0.5; }, "waypoint 1: q4 = 0.5 rad is outside"},
      {"count", [](TrajectoryPayload& p) { p.point_count = 300; }, "300 waypoints: at most 256"},
      {"accelerations alone", [](TrajectoryPayload& p) { p.has_accelerations = true; }, "accelerations given without"},
      {"blend of timed", [](TrajectoryPayload& p) { p.blend_tolerance_rad = 0.01; },
       "a blend tolerance applies to untimed waypoints of positions only (these have times)"},
      {"blend too large", [](TrajectoryPayload& p) { p.blend_tolerance_rad = 0.6; },
       "blend tolerance 0.6 rad is outside [0, 0.5] rad"},
      {"blend NaN", [](TrajectoryPayload& p) { p.blend_tolerance_rad = std::nan(""); }, "blend tolerance nan rad"},
      {"blend negative", [](TrajectoryPayload& p) { p.blend_tolerance_rad = -0.01; }, "blend tolerance -0.01 rad"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    auto p = payload_of(ok);
    c.spoil(*p);
    TrajectoryRun r(config, {trajectory_entry(10, 1, p)}, 50);
    r.run();
    EXPECT_EQ(reply_kinds(r.io, 1), (std::vector<ReplyKind>{ReplyKind::kRejected}));
    EXPECT_NE(last_reason(r.io, 1).find(c.expected), std::string::npos) << last_reason(r.io, 1);
  }
  ScriptEntry missing = trajectory_entry(10, 1, nullptr);
  TrajectoryRun r(config, {missing}, 50);
  r.run();
  EXPECT_EQ(last_reason(r.io, 1), "execute_trajectory without waypoints");
}

// A trajectory takes over a move_joints at its peak acceleration, and another trajectory takes
// over the first mid-way: each begins after a jerk-limited brake from the commanded state, so
// the whole stream stays within Franka's checks; an empty trajectory then stops.
TEST(ControllerTrajectory, ReplacementMidMotionStaysWithinFrankasChecks) {
  const config::DaemonConfig config = fci_config();
  Waypoints first(2), second(2);
  for (size_t k = 0; k < 2; ++k) {
    first[k].q = start_q();
    second[k].q = start_q();
    first[k].time_from_start_s = second[k].time_from_start_s = 1.0 + static_cast<double>(k);
  }
  first[0].q(0) += 0.5;
  first[1].q(1) += 0.4;
  second[0].q(2) -= 0.4;
  second[1].q(3) += 0.3;
  auto empty = std::make_shared<TrajectoryPayload>();
  TrajectoryRun r(config,
        {{10, move_joints(1, kTargetA)},
         trajectory_entry(150, 2, payload_of(first)),
         trajectory_entry(1400, 3, payload_of(second)),
         trajectory_entry(4200, 4, payload_of(first)),
         trajectory_entry(4800, 5, empty)},
        6500);
  r.run();
  EXPECT_EQ(reply_kinds(r.io, 1).back(), ReplyKind::kFailed);
  EXPECT_NE(last_reason(r.io, 1).find("preempted by request 2 (execute_trajectory)"), std::string::npos);
  EXPECT_EQ(reply_kinds(r.io, 2).back(), ReplyKind::kFailed);
  EXPECT_EQ(reply_kinds(r.io, 3).back(), ReplyKind::kCompleted) << last_reason(r.io, 3);
  EXPECT_EQ(reply_kinds(r.io, 4).back(), ReplyKind::kFailed);  // taken over by the empty one
  EXPECT_EQ(reply_kinds(r.io, 5).back(), ReplyKind::kCompleted) << last_reason(r.io, 5);
  EXPECT_EQ(r.recorder.records.back().state, ControllerState::kHolding);
  EXPECT_EQ(signal_violations(r), 0);
  EXPECT_EQ(r.io.last_status().enforcer_cuts, 0u);
  // The brake before the second trajectory took time: request 3 ended its 2 s later than 1400.
  EXPECT_GT(r.io.final_reply(3)->tick, 1400u + 2000u - 1u);
}

// The script form: a trajectory CSV relative to the script, and inline points.
TEST(ControllerTrajectory, ScriptTakesAFileOrPoints) {
  const std::string dir = ::testing::TempDir();
  {
    std::FILE* f = std::fopen((dir + "/wave.csv").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("t,q1,q2,q3,q4,q5,q6,q7\n1.0,0.1,0,0,-1.5707963267948966,0,1.5707963267948966,0\n"
               "2.0,0,0,0,-1.5707963267948966,0,1.5707963267948966,0\n", f);
    std::fclose(f);
    f = std::fopen((dir + "/traj-script.yaml").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("requests:\n"
               "  - {tick: 10, kind: execute_trajectory, file: wave.csv}\n"
               "  - {tick: 2500, kind: execute_trajectory, blend_tolerance: 0.01, points: [{q_deg: [5, 0, 0, -90, 0, 90, 0]},"
               " {q_deg: [0, 0, 0, -90, 0, 90, 0]}]}\n"
               "  - {tick: 4500, kind: execute_trajectory, points: []}\n",
               f);
    std::fclose(f);
  }
  const std::vector<ScriptEntry> script = load_script(dir + "/traj-script.yaml");
  ASSERT_EQ(script.size(), 3u);
  ASSERT_NE(script[0].trajectory, nullptr);
  EXPECT_EQ(script[0].trajectory->point_count, 2);
  EXPECT_TRUE(script[0].trajectory->has_times);
  EXPECT_DOUBLE_EQ(script[0].trajectory->q[0][0], 0.1);
  EXPECT_FALSE(script[1].trajectory->has_times);
  EXPECT_NEAR(script[1].trajectory->q[0][0], 5 * kDeg, 1e-15);
  EXPECT_EQ(script[1].trajectory->blend_tolerance_rad, 0.01);
  EXPECT_EQ(script[0].trajectory->blend_tolerance_rad, 0.0);
  EXPECT_EQ(script[2].trajectory->point_count, 0);
  TrajectoryRun r(fci_config(), script, 5000);
  r.run();
  for (uint32_t id = 1; id <= 3; ++id) EXPECT_EQ(reply_kinds(r.io, id).back(), ReplyKind::kCompleted) << id << ": " << last_reason(r.io, id);
  EXPECT_EQ(signal_violations(r), 0);
}

TEST(ControllerTrajectory, ScriptErrorsNameTheLine) {
  const std::string file = ::testing::TempDir() + "/bad-traj-script.yaml";
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("requests:\n  - {tick: 0, kind: execute_trajectory}\n"
             "  - {tick: 5, kind: execute_trajectory, points: [{q: [0, 0]}, {q: [0, 0], dq: [1, 1]}]}\n", f);
  std::fclose(f);
  try {
    load_script(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("execute_trajectory needs points or file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace helix::runtime
