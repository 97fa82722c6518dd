// move_linear through the deterministic script runner (the same controller code as helixd):
// seeded random lines on panda-fci.yaml followed within 0.5 mm and Franka's checks, at the
// path's own time optimum where no joint limit binds; a line beyond a joint limit and one out of
// reach refused before the arm moves; a line taken over mid-way.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/planners/franka_signal_check.hpp"
#include "helix/planners/linear_path.hpp"
#include "runtime_test_support.hpp"
#include "script/script.hpp"

namespace helix::runtime {
namespace {

using namespace helix::runtime::testing;

const std::vector<double> kStart = deg({0, 0, 0, -90, 0, 90, 0});

JointVector<7> vec(const std::vector<double>& a) {
  JointVector<7> v;
  for (int i = 0; i < 7; ++i) v(i) = a[static_cast<size_t>(i)];
  return v;
}

JointVector<7> vec(const std::array<double, kMaxJoints>& a) {
  JointVector<7> v;
  for (int i = 0; i < 7; ++i) v(i) = a[static_cast<size_t>(i)];
  return v;
}

using LinearRun = ScriptedRun;

config::DaemonConfig config_starting_at(const JointVector<7>& q) {
  config::DaemonConfig c = fci_config();
  c.sim_initial_q_rad.assign(q.data(), q.data() + 7);
  return c;
}

MotionRequest linear_to(uint32_t id, const Mat4& T, double speed_scale = 1.0) {
  MotionRequest r = simple(id, RequestKind::kMoveLinear);
  r.speed_scale = speed_scale;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) r.T_target[static_cast<size_t>(4 * row + col)] = T(row, col);
  }
  return r;
}

int signal_violations(const LinearRun& r, const JointVector<7>& start) {
  const ArmModel<7> model = make_arm_model<7>(r.config.robot, r.config.tool);
  FrankaSignalCheck<7> check(model.v_max_rad_s, *model.a_max_rad_s2, *model.j_max_rad_s3, 1.0 / r.config.rate_hz);
  check.reset(start);
  check.begin_motion();
  for (const TickRecord& t : r.recorder.records) check.push(vec(t.q_cmd));
  check.end_motion();
  return check.counts().total();
}

// The measured tool's largest distance from the segment and rotation from the slerp between
// the end orientations at its own fraction along the segment (computed here, independently of
// LinearPath).
struct Deviation {
  double line_m = 0.0;
  double rotation_rad = 0.0;
};

Deviation measured_deviation(const LinearRun& r, const ArmModel<7>& model, const Mat4& T0, const Mat4& T1) {
  const Vec3 p0 = T0.topRightCorner<3, 1>(), p1 = T1.topRightCorner<3, 1>();
  const Eigen::Quaterniond r0(Mat3(T0.topLeftCorner<3, 3>())), r1(Mat3(T1.topLeftCorner<3, 3>()));
  Deviation worst;
  for (const TickRecord& t : r.recorder.records) {
    const Mat4 T = fk(model, vec(t.q));
    const Vec3 p = T.topRightCorner<3, 1>();
    const double along = std::clamp((p - p0).dot(p1 - p0) / (p1 - p0).squaredNorm(), 0.0, 1.0);
    worst.line_m = std::max(worst.line_m, (p - (p0 + along * (p1 - p0))).norm());
    const Eigen::Quaterniond on_path = r0.slerp(along, r1);
    worst.rotation_rad = std::max(worst.rotation_rad, on_path.angularDistance(Eigen::Quaterniond(Mat3(T.topLeftCorner<3, 3>()))));
  }
  return worst;
}

// Seeded random lines: a start within 0.5 rad of the chapter 3 start, a goal pose of a q within
// 0.35 rad of the start (in reach by construction), straight in Cartesian space between them.
TEST(ControllerLinear, RandomLinesAreFollowedWithinHalfAMillimetreAndFrankasChecks) {
  std::mt19937 rng(1215);
  std::uniform_real_distribution<double> around(-0.5, 0.5), step(-0.35, 0.35);
  const config::DaemonConfig base = fci_config();
  const ArmModel<7> model = make_arm_model<7>(base.robot, base.tool);
  int followed = 0, refused = 0, slowed = 0;
  double worst_line = 0.0, worst_rotation = 0.0, worst_duration_error = 0.0;
  constexpr int kLines = 2000;
  for (int n = 0; n < kLines; ++n) {
    JointVector<7> q0 = vec(kStart), q1;
    for (int i = 0; i < 7; ++i) q0(i) += around(rng);
    for (int i = 0; i < 7; ++i) q1(i) = q0(i) + step(rng);
    const JointVector<7> lo = model.q_min_rad.array() + 0.1, hi = model.q_max_rad.array() - 0.1;
    q0 = q0.cwiseMax(lo).cwiseMin(hi);
    q1 = q1.cwiseMax(lo).cwiseMin(hi);
    const Mat4 T0 = fk(model, q0), T1 = fk(model, q1);
    LinearRun r(config_starting_at(q0), {{5, linear_to(1, T1)}}, 4000);
    r.run();
    const std::string reason = last_reason(r.io, 1);
    SCOPED_TRACE("line " + std::to_string(n) + ": " + reason);
    const std::vector<ReplyKind> kinds = reply_kinds(r.io, 1);
    ASSERT_FALSE(kinds.empty());
    if (kinds.back() == ReplyKind::kFailed) {
      ASSERT_NE(reason.find("line refused before moving"), std::string::npos);
      for (const TickRecord& t : r.recorder.records) ASSERT_EQ(vec(t.q_cmd), q0);
      ++refused;
      continue;
    }
    ASSERT_EQ(kinds.back(), ReplyKind::kCompleted);
    ++followed;
    const Deviation d = measured_deviation(r, model, T0, T1);
    worst_line = std::max(worst_line, d.line_m);
    worst_rotation = std::max(worst_rotation, d.rotation_rad);
    EXPECT_LE(d.line_m, 0.5e-3);
    EXPECT_EQ(signal_violations(r, q0), 0);
    EXPECT_EQ(r.io.last_status().enforcer_cuts, 0u);
    // The goal: within 0.1 mm and 1 mrad as commanded (the last command's FK).
    const Mat4 T_end = fk(model, vec(r.recorder.records.back().q_cmd));
    EXPECT_LE((T_end.topRightCorner<3, 1>() - T1.topRightCorner<3, 1>()).norm(), 0.1e-3);
    EXPECT_LE(rotation_angle(T_end.topLeftCorner<3, 3>().transpose() * T1.topLeftCorner<3, 3>()), 1e-3);
    // Where no joint limit bound (speed factor 1), the motion lasted the path's own optimum.
    if (reason.find("speed factor 1)") != std::string::npos) {
      LinearPath path;
      ASSERT_EQ(path.plan(T0, T1, CartesianLimits::franka()), LinearPathStatus::kOk);
      size_t last_change = 5;
      for (size_t t = 6; t < r.recorder.records.size(); ++t) {
        if (r.recorder.records[t].q_cmd != r.recorder.records[t - 1].q_cmd) last_change = t;
      }
      const double commanded_s = static_cast<double>(last_change - 5 + 1) * 1e-3;
      const double error = std::abs(commanded_s - path.duration()) / std::max(path.duration(), 1e-3);
      worst_duration_error = std::max(worst_duration_error, error);
      EXPECT_LE(error, 0.05) << commanded_s << " s against " << path.duration();
    } else {
      ++slowed;
    }
  }
  std::printf("lines: %d followed (%d slowed for the joints), %d refused; worst %.4f mm off the line, %.4f mrad, "
              "duration %.2f%% from the path's optimum\n",
              followed, slowed, refused, 1e3 * worst_line, 1e3 * worst_rotation, 100.0 * worst_duration_error);
  EXPECT_GE(followed, kLines / 2);
}

// A turn of the tool about its own axis by 170 deg needs joint 7 beyond its range (+-166 deg
// with the margin): refused before moving, with the fraction and the joint. Beyond the reach:
// rejected with the request. (A line to the stretched q = 0 pose is followed: the redundant
// arm reaches that pose with joint 4 inside its range, away from the singularity of q = 0.)
TEST(ControllerLinear, LinesBeyondAJointLimitOrOutOfReachAreRefusedBeforeMoving) {
  const config::DaemonConfig config = config_starting_at(vec(kStart));
  const ArmModel<7> model = make_arm_model<7>(config.robot, config.tool);
  const Mat4 T0 = fk(model, vec(kStart));
  Mat4 turned = T0;
  turned.topLeftCorner<3, 3>() = T0.topLeftCorner<3, 3>() * exp3(Vec3(0, 0, 170.0 * kDeg));
  LinearRun r(config, {{5, linear_to(1, turned)}}, 200);
  r.run();
  EXPECT_EQ(reply_kinds(r.io, 1), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kFailed}));
  const std::string reason = last_reason(r.io, 1);
  EXPECT_NE(reason.find("line refused before moving: position_limit at fraction"), std::string::npos) << reason;
  EXPECT_NE(reason.find("joint 7"), std::string::npos) << reason;
  for (const TickRecord& t : r.recorder.records) ASSERT_EQ(vec(t.q_cmd), vec(kStart));

  Mat4 far = T0;
  far(2, 3) += 1.0;
  LinearRun o(config, {{5, linear_to(1, far)}}, 50);
  o.run();
  EXPECT_EQ(reply_kinds(o.io, 1), (std::vector<ReplyKind>{ReplyKind::kRejected}));
  EXPECT_NE(last_reason(o.io, 1).find("beyond the arm's reach"), std::string::npos) << last_reason(o.io, 1);
}

// A line taken over mid-way by another line and by a stop: continuous (Franka's checks), and
// the second line still ends on its goal.
TEST(ControllerLinear, PreemptionMidLineStaysWithinFrankasChecks) {
  const config::DaemonConfig config = config_starting_at(vec(kStart));
  const ArmModel<7> model = make_arm_model<7>(config.robot, config.tool);
  const Mat4 T0 = fk(model, vec(kStart));
  Mat4 a = T0, b = T0;
  a(0, 3) += 0.15;
  a(2, 3) -= 0.10;
  b(1, 3) += 0.12;
  LinearRun r(config, {{5, linear_to(1, a, 0.5)}, {200, linear_to(2, b)}, {1500, simple(3, RequestKind::kStop)}}, 2500);
  r.run();
  EXPECT_EQ(reply_kinds(r.io, 1).back(), ReplyKind::kFailed);
  EXPECT_EQ(reply_kinds(r.io, 2).back(), ReplyKind::kCompleted) << last_reason(r.io, 2);
  EXPECT_EQ(reply_kinds(r.io, 3).back(), ReplyKind::kCompleted);
  EXPECT_EQ(signal_violations(r, vec(kStart)), 0);
  EXPECT_EQ(r.io.last_status().enforcer_cuts, 0u);
  const Mat4 T_end = fk(model, vec(r.recorder.records.back().q_cmd));
  EXPECT_LE((T_end.topRightCorner<3, 1>() - b.topRightCorner<3, 1>()).norm(), 0.1e-3);
}

// The same line twice: the second starts where the first ended, a fraction of a micrometre from
// its goal. Its one-tick path once carried the whole null-space drift of joint 7 (joint 1 at
// 3366 times its jerk limit: refused "joints_too_slow"); now it completes, and the whole stream
// passes Franka's checks.
TEST(ControllerLinear, TheSameLineAgainCompletesWithoutMoving) {
  const config::DaemonConfig config = config_starting_at(vec(kStart));
  const ArmModel<7> model = make_arm_model<7>(config.robot, config.tool);
  Mat4 goal = Mat4::Identity();
  goal.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(45.0 * kDeg, Vec3::UnitZ()) * Eigen::AngleAxisd(M_PI, Vec3::UnitX()))
                                   .toRotationMatrix();
  goal.topRightCorner<3, 1>() = Vec3(0.4, -0.1, 0.4);
  LinearRun r(config, {{5, linear_to(1, goal)}, {4000, linear_to(2, goal)}, {5000, linear_to(3, goal)}}, 6000);
  r.run();
  for (uint32_t id : {1u, 2u, 3u}) {
    EXPECT_EQ(reply_kinds(r.io, id).back(), ReplyKind::kCompleted) << id << ": " << last_reason(r.io, id);
  }
  EXPECT_EQ(signal_violations(r, vec(kStart)), 0);
  const Mat4 T_end = fk(model, vec(r.recorder.records.back().q_cmd));
  EXPECT_LE((T_end.topRightCorner<3, 1>() - goal.topRightCorner<3, 1>()).norm(), 0.1e-3);
}

}  // namespace
}  // namespace helix::runtime
