// Arms from URDF in helixd: robot_model: {urdf, base_link, tip_link, limits} in helixd.yaml,
// and a 6-joint UR5e, a 7-joint Gen3 (four continuous joints) and the 4-joint slider arm
// (a prismatic and a continuous joint) running move_joints, move_pose and move_point on the
// simulated clock like the Panda.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>

#include "config/daemon_config.hpp"
#include "daemon/daemon.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "daemon_config_text.hpp"
#include "helix/model/model_source.hpp"
#include "runtime_test_support.hpp"
#include "script/script.hpp"
#include "temp_file.hpp"

namespace helix::runtime {
namespace {

using namespace helix::runtime::testing;

const std::string kUrdf = HELIX_SOURCE_DIR "/tests/urdf/";

const helix::testing::TempDir& scratch() {
  static const helix::testing::TempDir dir("helix-urdf-arm-test");
  return dir;
}

using helix::testing::line_of;
using helix::testing::with_line;

// Each joint in the middle of its range (0 for a continuous joint), in degrees, as a list.
std::string mid_range_deg(const std::string& urdf, const std::string& base, const std::string& tip) {
  const RobotDescription robot = config::load_model({kUrdf + urdf, base, tip});
  std::string list = "[";
  for (const auto& j : robot.joints) {
    const double q = j.continuous ? 0.0 : 0.5 * (j.q_min_rad + j.q_max_rad);
    list += (list.size() > 1 ? ", " : "") + std::to_string(q * 180.0 / std::numbers::pi);
  }
  return list + "]";
}

// The shipped helixd.yaml (every setting given) on a URDF arm: its robot_model, tool and a
// mid-range start.
std::string with_urdf_arm(const std::string& robot_model, const std::string& tool, const std::string& initial_q_deg) {
  std::string text = with_line("robot_model", robot_model);
  text = with_line("tool", "tool: " + tool, text);
  return with_line("initial_q_deg", "initial_q_deg: " + initial_q_deg, text);
}

std::string config_for(const std::string& urdf, const std::string& base, const std::string& tip,
                       const std::string& tool) {
  return with_urdf_arm("robot_model: {urdf: " + kUrdf + urdf + ", base_link: " + base + ", tip_link: " + tip + "}",
                       tool, mid_range_deg(urdf, base, tip));
}

InputError config_error(const std::string& text) {
  const std::string file = scratch().write("bad.yaml", text);
  try {
    config::load_daemon_config(file);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded:\n" << text;
  return InputError("", 0, "", "");
}

TEST(UrdfDaemonConfig, RobotModelFromUrdfWithAccelerationAndJerkLimits) {
  const std::string file = scratch().write(
      "ur5e.yaml", with_urdf_arm("robot_model:\n  urdf: " + kUrdf +
                                     "ur5e.urdf\n  base_link: base_link\n  tip_link: wrist_3_link\n"
                                     "  limits:\n    acceleration_limit_deg_s2: [100, 100, 100, 200, 200, 300]\n"
                                     "    jerk_limit_rad_s3: [1000, 1000, 1000, 2000, 2000, 4000]",
                                 "tool0", "[0, 0, 0, 0, 0, 0]"));
  const config::DaemonConfig c = config::load_daemon_config(file);
  ASSERT_EQ(c.joint_count(), 6);
  EXPECT_EQ(c.robot.joints[0].name, "shoulder_pan_joint");
  // The shipped ros2: block is on: ROS 2 hears the URDF's names (no ros: block needed).
  EXPECT_TRUE(c.ros2.enabled);
  ASSERT_EQ(c.robot.ros_joint_names.size(), 6u);
  EXPECT_EQ(c.robot.ros_joint_names[0], "shoulder_pan_joint");
  EXPECT_EQ(c.robot.ros_joint_names[5], "wrist_3_joint");
  EXPECT_EQ(c.robot.ros_base_link, "base_link");
  EXPECT_TRUE(c.robot.has_acceleration_limits);
  EXPECT_NEAR(c.robot.joints[5].a_max_rad_s2, 300.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_TRUE(c.robot.has_jerk_limits);
  EXPECT_EQ(c.robot.joints[3].j_max_rad_s3, 2000.0);
  EXPECT_EQ(c.robot.joints[5].j_max_rad_s3, 4000.0);
  // What the jerk-limited generator plans with: both limits reach the model.
  const ArmModel<6> model = make_arm_model<6>(c.robot, c.tool);
  const PlanningLimits<6> plan = planning_limits(model);
  ASSERT_TRUE(plan.a_max_rad_s2 && plan.j_max_rad_s3);
  EXPECT_EQ((*plan.j_max_rad_s3)(5), 4000.0);
  EXPECT_EQ(c.robot.joints[0].v_max_rad_s, 3.141592653589793);
  EXPECT_EQ(c.tool, "tool0");
  for (double q : c.sim_initial_q_rad) EXPECT_EQ(q, 0.0);
  const config::DaemonConfig g = config::load_daemon_config(
      scratch().write("gen3.yaml", config_for("gen3.urdf", "base_link", "bracelet_link", "tool_frame")));
  for (double q : g.sim_initial_q_rad) EXPECT_TRUE(std::isfinite(q));
  EXPECT_FALSE(g.robot.has_acceleration_limits);
}

TEST(UrdfDaemonConfig, BadRobotModelBlocksNameLineAndKey) {
  const auto bad = [](const std::string& robot_model) {
    return with_urdf_arm(robot_model, "tool0", "[0, 0, 0, 0, 0, 0]");
  };
  std::string text = bad("robot_model:\n  urdf: " + kUrdf +
                         "ur5e.urdf\n  tip_link: wrist_3_link\n"
                         "  limits: {acceleration_limit_rad_s2: [1, 2, 3]}");
  InputError e = config_error(text);
  EXPECT_EQ(e.line(), line_of(text, "limits")) << e.what();
  EXPECT_EQ(e.field(), "robot_model.limits.acceleration_limit_rad_s2") << e.what();
  EXPECT_NE(std::string(e.what()).find("expected 6 numbers, got 3"), std::string::npos) << e.what();

  text = bad("robot_model:\n  urdf: " + kUrdf +
             "ur5e.urdf\n  tip_link: wrist_3_link\n"
             "  limits:\n    jerk_limit_rad_s3: [1, 1, 1, 1, 0, 1]");
  e = config_error(text);
  EXPECT_EQ(e.line(), line_of(text, "jerk_limit_rad_s3")) << e.what();
  EXPECT_NE(e.field().find("robot_model.limits.jerk_limit_rad_s3"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("must be positive"), std::string::npos) << e.what();

  e = config_error(bad("robot_model: {urdf: " + kUrdf + "ur5e.urdf, tip: wrist_3_link}"));
  EXPECT_EQ(e.field(), "robot_model.tip") << e.what();
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();

  e = config_error(bad("robot_model: {urdf: " + kUrdf + "ur5e.urdf, base_link: base_link}"));
  EXPECT_EQ(e.field(), "robot_model.tip_link") << e.what();

  e = config_error(bad("robot_model: {urdf: no-such.urdf, tip_link: x}"));
  EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();

  // The URDF's own problems name the URDF file.
  e = config_error(bad("robot_model: {urdf: " + kUrdf + "ur5e.urdf, base_link: base_link, tip_link: wrist_9_link}"));
  EXPECT_EQ(e.file(), kUrdf + "ur5e.urdf") << e.what();
  EXPECT_NE(std::string(e.what()).find("no link named 'wrist_9_link'"), std::string::npos) << e.what();
}

std::string row(const Mat4& T, int r) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "[%.17g, %.17g, %.17g, %.17g]", T(r, 0), T(r, 1), T(r, 2), T(r, 3));
  return buffer;
}

std::string numbers(const std::vector<double>& v) {
  std::string out = "[";
  char buffer[32];
  for (size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%s%.17g", i ? ", " : "", v[i]);
    out += buffer;
  }
  return out + "]";
}

template <int N>
JointVector<N> vec(const std::vector<double>& v) {
  JointVector<N> q;
  for (int i = 0; i < N; ++i) q(i) = v[static_cast<size_t>(i)];
  return q;
}

struct Session {
  std::string urdf, base, tip, tool;
  std::vector<double> q_joints;  // move_joints target
  std::vector<double> q_pose;    // move_pose targets the tool pose here (none when empty)
  std::vector<double> q_point;   // move_point's goal is the tool origin here
  std::string ik_method = "best";
};

// Runs move_joints, move_pose (when given) and move_point one after another on the simulated
// clock and returns the replies' final kinds, "completed" when all went well.
template <int N>
void expect_session_completes(const Session& s) {
  SCOPED_TRACE(s.urdf);
  const std::string config_file =
      scratch().write(s.urdf + ".yaml", config_for(s.urdf, s.base, s.tip, s.tool));
  const config::DaemonConfig config = config::load_daemon_config(config_file);
  ASSERT_EQ(config.joint_count(), N);
  const ArmModel<N> model = make_arm_model<N>(config.robot, s.tool);
  std::string script =
      "requests:\n  - {tick: 0, id: 1, kind: move_joints, q_target: " + numbers(s.q_joints) + "}\n";
  uint32_t id = 2;
  if (!s.q_pose.empty()) {
    const Mat4 T = fk(model, vec<N>(s.q_pose));
    script +=
        "  - tick: 4000\n    id: 2\n    kind: move_pose\n    ik_method: " + s.ik_method + "\n    T_target:\n";
    for (int r = 0; r < 4; ++r) script += "      - " + row(T, r) + "\n";
    id = 3;
  }
  const Vec3 p = fk(model, vec<N>(s.q_point)).template topRightCorner<3, 1>();
  script += "  - {tick: 9000, id: " + std::to_string(id) +
            ", kind: move_point, p_goal: " + numbers({p.x(), p.y(), p.z()}) + "}\n";
  ScriptIo io(load_script(scratch().write(s.urdf + "-script.yaml", script)));
  SimulatedArm arm(config.sim_initial_q_rad, config.sim_lag_time_constant_s);
  SimulatedClock clock;
  StopFlag stop;
  DaemonOptions options;
  options.max_ticks = 20000;
  EXPECT_EQ(run_daemon(config, clock, io, arm, stop, options), 0);
  for (uint32_t k = 1; k <= id; ++k) {
    const std::vector<ReplyKind> kinds = reply_kinds(io, k);
    ASSERT_FALSE(kinds.empty()) << "request " << k << " got no reply";
    EXPECT_EQ(kinds.back(), ReplyKind::kCompleted) << "request " << k << ": " << last_reason(io, k);
  }
}

TEST(UrdfArmsInHelixd, Ur5eSixJoints) {
  expect_session_completes<6>({"ur5e.urdf",
                               "base_link",
                               "wrist_3_link",
                               "tool0",
                               {0.2, -1.3, 1.5, -1.8, -1.5, 0.3},
                               {0.5, -1.1, 1.3, -1.6, -1.3, 0.6},
                               {0.1, -1.4, 1.7, -1.9, -1.6, 0.2}});
}

TEST(UrdfArmsInHelixd, Ur5eSixJointsDls) {
  Session s{"ur5e.urdf",
            "base_link",
            "wrist_3_link",
            "tool0",
            {0.2, -1.3, 1.5, -1.8, -1.5, 0.3},
            {0.4, -1.2, 1.4, -1.7, -1.4, 0.5},
            {0.1, -1.4, 1.7, -1.9, -1.6, 0.2}};
  s.ik_method = "dls";
  expect_session_completes<6>(s);
}

TEST(UrdfArmsInHelixd, Gen3WithContinuousJoints) {
  expect_session_completes<7>({"gen3.urdf",
                               "base_link",
                               "bracelet_link",
                               "tool_frame",
                               {0.3, 0.5, -0.2, 1.6, 0.1, 0.9, 0.2},
                               {0.6, 0.7, -0.4, 1.4, 0.3, 0.7, 0.5},
                               {0.2, 0.6, -0.1, 1.7, 0.0, 0.8, 0.1}});
}

TEST(UrdfArmsInHelixd, SliderArmFourJoints) {
  // Four joints cannot hold a whole pose: move_joints and move_point only.
  expect_session_completes<4>(
      {"slider_arm.urdf", "base", "wrist", "gripper", {0.4, 0.1, 0.5, -0.6}, {}, {0.6, 0.05, 0.7, -0.4}});
}

// A straight line through the UR5e's wrist singularity: from q5 = +0.3 rad to the pose at
// q5 = -0.3 rad (the other joints the same), the tool turning about joint 5's axis. The path
// must pass q5 = 0, where joints 4 and 6 align and the Jacobian loses a rank: refused before
// the arm moves, naming the fraction. The same line stopped short of the singularity (to
// q5 = +0.1) is followed.
TEST(UrdfArmsInHelixd, Ur5eLineThroughTheWristSingularityIsRefusedBeforeMoving) {
  const std::vector<double> q_start = {0.2, -1.3, 1.5, -1.8, 0.3, 0.3};
  std::string start_deg = "[";
  for (size_t i = 0; i < q_start.size(); ++i) {
    start_deg += (i ? ", " : "") + std::to_string(q_start[i] * 180.0 / std::numbers::pi);
  }
  const std::string config_file = scratch().write(
      "ur5e-singular.yaml",
      with_urdf_arm("robot_model: {urdf: " + kUrdf + "ur5e.urdf, base_link: base_link, tip_link: wrist_3_link}",
                    "tool0", start_deg + "]"));
  const config::DaemonConfig config = config::load_daemon_config(config_file);
  const ArmModel<6> model = make_arm_model<6>(config.robot, "tool0");
  for (const double q5_goal : {-0.3, 0.1}) {
    SCOPED_TRACE("q5 goal " + std::to_string(q5_goal));
    std::vector<double> q_goal = q_start;
    q_goal[4] = q5_goal;
    const Mat4 T = fk(model, vec<6>(q_goal));
    std::string script = "requests:\n  - tick: 5\n    id: 1\n    kind: move_linear\n    T_target:\n";
    for (int r = 0; r < 4; ++r) script += "      - " + row(T, r) + "\n";
    ScriptIo io(load_script(scratch().write("ur5e-singular-script.yaml", script)));
    SimulatedArm arm(config.sim_initial_q_rad, config.sim_lag_time_constant_s);
    SimulatedClock clock;
    StopFlag stop;
    DaemonOptions options;
    options.max_ticks = 4000;
    EXPECT_EQ(run_daemon(config, clock, io, arm, stop, options), 0);
    const std::string reason = last_reason(io, 1);
    std::printf("q5 to %g: %s\n", q5_goal, reason.c_str());
    if (q5_goal < 0.0) {
      EXPECT_EQ(reply_kinds(io, 1), (std::vector<ReplyKind>{ReplyKind::kAccepted, ReplyKind::kFailed})) << reason;
      EXPECT_NE(reason.find("line refused before moving: singular at fraction"), std::string::npos) << reason;
      for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(io.last_command().q[i], config.sim_initial_q_rad[i]) << "the arm moved: joint " << i + 1;
      }
    } else {
      EXPECT_EQ(reply_kinds(io, 1).back(), ReplyKind::kCompleted) << reason;
    }
  }
}

}  // namespace
}  // namespace helix::runtime
