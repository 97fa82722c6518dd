// The robot model file: the good one loads, and each kind of bad file is refused with one
// error naming the file, the line and the key.
#include "helix/model/robot_model_loader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>

#include "panda_variant_test.hpp"

namespace helix {
namespace {

const std::string kPanda = HELIX_SOURCE_DIR "/config/panda.yaml";

class BadModel : public testing::PandaVariantTest {
 protected:
  void expect_error(int line, const std::string& field, const std::string& phrase) {
    const InputError e = load_error();
    EXPECT_EQ(e.file(), path());
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path() + ":" + std::to_string(line)), std::string::npos) << e.what();
  }
};

TEST(RobotModel, PandaLoads) {
  const RobotDescription robot = config::load_robot_model(kPanda);
  EXPECT_EQ(robot.name, "panda");
  ASSERT_EQ(robot.joints.size(), 7u);
  EXPECT_NEAR(robot.joints[3].q_min_rad, -176.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(robot.joints[3].q_max_rad, -4.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(robot.joints[6].v_max_rad_s, 180.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_TRUE(robot.has_acceleration_limits);  // the file's joint_defaults
  EXPECT_TRUE(robot.has_jerk_limits);
  EXPECT_EQ(robot.default_tool, "flange");
  EXPECT_NE(robot.find_tool("cylinder"), nullptr);
  EXPECT_THROW(make_arm_model<7>(robot, "no-such-tool"), InputError);
  EXPECT_THROW(make_arm_model<6>(robot, "flange"), InputError);
}

// panda.yaml gives acceleration and jerk defaults for every joint and no margins: the model's
// limits are the file's.
TEST(RobotModel, PandaDefaultsApplyToEveryJoint) {
  const ArmModel<7> model = make_arm_model<7>(config::load_robot_model(kPanda));
  ASSERT_TRUE(model.a_max_rad_s2 && model.j_max_rad_s3);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ((*model.a_max_rad_s2)(i), 10.0);
    EXPECT_EQ((*model.j_max_rad_s3)(i), 5000.0);
  }
  EXPECT_NEAR(model.v_max_rad_s(0), 150.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(model.v_max_rad_s(6), 180.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(planning_limits(model).v_max_rad_s, model.v_max_rad_s);  // no margins in the file
}

// libfranka's constants (include/franka/rate_limiting.h), written out here: the planning limits
// must be its kMaxJointVelocity / kMaxJointAcceleration / kMaxJointJerk for the Panda, the
// model's own limits the published ones.
constexpr double kLimitEps = 1e-3;
constexpr double kTolNumberPacketsLost = 3.0;
constexpr double kDeltaT = 1e-3;

TEST(RobotModel, PandaFciTakesLibfrankasMargins) {
  const RobotDescription robot = config::load_robot_model(HELIX_SOURCE_DIR "/config/panda-fci.yaml");
  EXPECT_EQ(robot.command_rate_hz, 1000.0);
  const ArmModel<7> model = make_arm_model<7>(robot);
  const PlanningLimits<7> plan = planning_limits(model);
  const double v[7] = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
  const double a[7] = {15, 7.5, 10, 12.5, 15, 20, 20};
  const double j[7] = {7500, 3750, 5000, 6250, 7500, 10000, 10000};
  ASSERT_TRUE(model.a_max_rad_s2 && model.j_max_rad_s3 && plan.a_max_rad_s2 && plan.j_max_rad_s3);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(model.v_max_rad_s(i), v[i]) << i;
    EXPECT_EQ((*model.a_max_rad_s2)(i), a[i]) << i;
    EXPECT_EQ((*model.j_max_rad_s3)(i), j[i]) << i;
    const double a_franka = a[i] - kLimitEps;
    EXPECT_NEAR((*plan.a_max_rad_s2)(i), a_franka, 1e-12) << i;
    EXPECT_NEAR((*plan.j_max_rad_s3)(i), j[i] - kLimitEps, 1e-9) << i;
    EXPECT_NEAR(plan.v_max_rad_s(i), v[i] - kLimitEps - kTolNumberPacketsLost * kDeltaT * a_franka, 1e-12) << i;
  }
  EXPECT_NEAR(plan.v_max_rad_s(0), 2.129003, 1e-12);
}

TEST(RobotModel, Fr3Loads) {
  const ArmModel<7> model = make_arm_model<7>(config::load_robot_model(HELIX_SOURCE_DIR "/config/fr3.yaml"));
  const PlanningLimits<7> plan = planning_limits(model);
  const double v[7] = {2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26};
  const double q_max[7] = {2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(model.v_max_rad_s(i), v[i]);
    EXPECT_EQ((*model.a_max_rad_s2)(i), 10.0);  // joint_defaults
    EXPECT_NEAR((*plan.a_max_rad_s2)(i), 10.0 - kLimitEps, 1e-12);
    EXPECT_NEAR((*plan.j_max_rad_s3)(i), 5000.0 - kLimitEps, 1e-9);
    EXPECT_NEAR(plan.v_max_rad_s(i), v[i] - kLimitEps - kTolNumberPacketsLost * kDeltaT * (10.0 - kLimitEps), 1e-12);
    EXPECT_EQ(model.q_max_rad(i), q_max[i]);
  }
  EXPECT_EQ(model.q_min_rad(5), 0.5445);
}

TEST_F(BadModel, NegativeJerk) {
  const int line = write_variant("velocity_limit_deg_s: 150}\n  - {name: A3", "velocity_limit_deg_s: 150, jerk_limit_rad_s3: -5}\n  - {name: A3");
  expect_error(line, "joints[1].jerk_limit_rad_s3", "must be positive");
}

TEST_F(BadModel, UnknownDefault) {
  const int line = write_variant("  jerk_limit_rad_s3: 5000\n", "  jerk_limit_rad_s4: 5000\n");
  expect_error(line, "joint_defaults.jerk_limit_rad_s4", "unknown key");
}

TEST_F(BadModel, JerkOnSomeJointsOnly) {
  // Without the default, one joint's own jerk limit is not enough.
  std::ifstream in(kPanda);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  s.replace(s.find("  jerk_limit_rad_s3: 5000\n"), 26, "");
  s.replace(s.find("velocity_limit_deg_s: 180}"), 26, "velocity_limit_deg_s: 180, jerk_limit_rad_s3: 9}");
  testing::TempFile file("jerk-some.yaml");
  file.write(s);
  try {
    config::load_robot_model(file.path());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "joints");
    EXPECT_NE(std::string(e.what()).find("jerk limits must be given for every joint or for none"), std::string::npos) << e.what();
  }
}

TEST_F(BadModel, LostPacketsNeedTheCommandRate) {
  const int line = write_variant("joint_defaults:\n", "limit_margins: {lost_packets: 3}\njoint_defaults:\n");
  expect_error(line, "limit_margins.lost_packets", "needs command_rate_hz");
}

TEST_F(BadModel, MarginsLargerThanALimit) {
  const int line = write_variant("joint_defaults:\n", "limit_margins: {limit_eps: 20}\njoint_defaults:\n");
  const InputError e = load_error();
  EXPECT_EQ(e.field(), "joints[0]") << e.what();
  EXPECT_NE(std::string(e.what()).find("not above the file's limit_margins"), std::string::npos) << e.what();
  EXPECT_GT(e.line(), line);
}

TEST_F(BadModel, MissingKey) {
  const int line = write_variant("omega: [0, 1, 0],  v: [-0.333, 0, 0],     ", "omega: [0, 1, 0], ");
  expect_error(line, "joints[1].v", "missing key");
}

TEST_F(BadModel, MissingTopLevelKey) {
  write_variant("home:", "hme:");
  const InputError e = load_error();
  EXPECT_EQ(e.field(), "hme");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
}

TEST_F(BadModel, WrongLength) {
  const int line = write_variant("{name: A1, omega: [0, 0, 1],  v: [0, 0, 0],", "{name: A1, omega: [0, 0, 1],  v: [0, 0],");
  expect_error(line, "joints[0].v", "expected 3 numbers, got 2");
}

TEST_F(BadModel, NonUnitOmega) {
  const int line = write_variant("{name: A5, omega: [0, 0, 1]", "{name: A5, omega: [0, 0, 1.1]");
  expect_error(line, "joints[4].omega", "unit vector");
}

TEST_F(BadModel, OmegaNotOrthogonalToV) {
  const int line = write_variant("v: [1.033, 0, 0]", "v: [1.033, 0.2, 0]");
  expect_error(line, "joints[5].v", "orthogonal");
}

TEST_F(BadModel, MinNotBelowMax) {
  const int line = write_variant("position_limits_deg: [-176, -4]", "position_limits_deg: [-4, -176]");
  expect_error(line, "joints[3].position_limits_deg", "min must be below max");
}

TEST_F(BadModel, NonNumber) {
  const int line = write_variant("velocity_limit_deg_s: 150}\n  - {name: A3", "velocity_limit_deg_s: fast}\n  - {name: A3");
  expect_error(line, "joints[1].velocity_limit_deg_s", "expected a number, got 'fast'");
}

TEST_F(BadModel, NonRigidHome) {
  const int line = write_variant("  - [1, 0, 0, 0]\n", "  - [1, 0.5, 0, 0]\n");
  expect_error(line - 1, "home", "not a rigid transform");
}

TEST_F(BadModel, SyntaxError) {
  const int line = write_variant("tools:\n", "tools: [\n");
  const InputError e = load_error();
  EXPECT_GE(e.line(), line);
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
}

TEST_F(BadModel, UnknownJointKey) {
  const int line = write_variant("{name: A7,", "{name: A7, velocty_limit: 3,");
  expect_error(line, "joints[6].velocty_limit", "unknown key");
}

TEST_F(BadModel, DuplicateKeyNamesBothLines) {
  const int first = write_variant("default_tool: flange", "default_tool: hand\ndefault_tool: flange");
  expect_error(first + 1, "default_tool", "duplicate key (first given at line " + std::to_string(first) + ")");
}

TEST_F(BadModel, DuplicateKeyInsideAJoint) {
  const int line = write_variant("{name: A3, omega: [0, 0, 1],", "{name: A3, omega: [0, 0, 1], omega: [0, 0, 1],");
  expect_error(line, "joints[2].omega", "duplicate key (first given at line " + std::to_string(line) + ")");
}

// The limits main's generator reads (joint_defaults, a joint's own jerk and acceleration) get
// the same refusal as every other key.
TEST_F(BadModel, DuplicateJerkDefaultNamesBothLines) {
  const int first = write_variant("  jerk_limit_rad_s3: 5000\n", "  jerk_limit_rad_s3: 5000\n  jerk_limit_rad_s3: 9000\n");
  expect_error(first + 1, "joint_defaults.jerk_limit_rad_s3",
               "duplicate key (first given at line " + std::to_string(first) + ")");
}

TEST_F(BadModel, DuplicateAccelerationInsideAJoint) {
  const int line = write_variant("velocity_limit_deg_s: 150}\n  - {name: A3",
                                 "velocity_limit_deg_s: 150, acceleration_limit_rad_s2: 8, "
                                 "acceleration_limit_rad_s2: 9}\n  - {name: A3");
  expect_error(line, "joints[1].acceleration_limit_rad_s2", "duplicate key (first given at line " + std::to_string(line) + ")");
}

TEST_F(BadModel, DuplicateToolNamesBothLines) {
  const int first = write_variant("  hand: {rpy_deg: [0, 0, 45]}", "  hand: {rpy_deg: [0, 0, 45]}\n  hand: {}");
  expect_error(first + 1, "tools.hand", "duplicate key (first given at line " + std::to_string(first) + ")");
}

TEST_F(BadModel, DuplicateJointNameNamesBothLines) {
  const int line = write_variant("{name: A6,", "{name: A2,");
  // A2 is joints[1], four lines above A6 in config/panda.yaml.
  expect_error(line, "joints[5].name", "duplicate joint name 'A2' (also joints[1] at line " + std::to_string(line - 4) + ")");
}

TEST_F(BadModel, TooManyJointsIsRefusedBeforeTheyAreRead) {
  std::string joints;
  for (size_t i = 0; i <= config::kMaxModelJoints; ++i) {
    joints += "  - {name: J" + std::to_string(i) +
              ", omega: [0, 0, 1], v: [0, 0, 0], position_limits_deg: [-1, 1], velocity_limit_deg_s: 1}\n";
  }
  const int line = write_variant("joints:\n", "joints:\n" + joints);
  expect_error(line + 1, "joints", "a model may have at most 64");
}

TEST_F(BadModel, OversizedFileIsRefusedBeforeParsing) {
  // 100k joints (about 10 MB): refused by its size; parsing it had taken 1.2 GB.
  std::string joints;
  joints.reserve(11 << 20);
  for (int i = 0; i < 100000; ++i) {
    joints += "  - {name: J" + std::to_string(i) +
              ", omega: [0, 0, 1], v: [0, 0, 0], position_limits_deg: [-1, 1], velocity_limit_deg_s: 1}\n";
  }
  write_variant("joints:\n", "joints:\n" + joints);
  const InputError e = load_error();
  EXPECT_EQ(e.file(), path());
  EXPECT_NE(std::string(e.what()).find("a robot model may have at most 262144"), std::string::npos) << e.what();
}

TEST_F(BadModel, DeeplyNestedFlowListsAreRefusedBeforeParsing) {
  const int line = write_variant("tools:\n", "extra: " + std::string(100000, '[') + "\ntools:\n");
  const InputError e = load_error();
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_NE(std::string(e.what()).find("nested deeper than 64"), std::string::npos) << e.what();
}

TEST(RobotModel, MissingFileAndDirectoryAreNamed) {
  const std::pair<std::string, std::string> cases[] = {
      {"/nonexistent/robot.yaml", "/nonexistent/robot.yaml: no such file"},
      {HELIX_SOURCE_DIR "/config", HELIX_SOURCE_DIR "/config: is a directory, not a file"},
  };
  for (const auto& [file, message] : cases) {
    try {
      config::load_robot_model(file);
      ADD_FAILURE() << file << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
}

// The ros: block: Franka's ROS 2 names (franka_description: <arm>_joint1..7, <arm>_link0).
TEST(RobotModel, RosNamesAreFrankasForEachArm) {
  for (const std::string arm : {"panda", "panda-fci", "fr3"}) {
    const RobotDescription robot = config::load_robot_model(HELIX_SOURCE_DIR "/config/" + arm + ".yaml");
    const std::string ros_arm = arm == "fr3" ? "fr3" : "panda";
    ASSERT_EQ(robot.ros_joint_names.size(), 7u) << arm;
    for (size_t i = 0; i < 7; ++i) {
      EXPECT_EQ(robot.ros_joint_names[i], ros_arm + "_joint" + std::to_string(i + 1)) << arm;
      EXPECT_EQ(robot.joints[i].name, "A" + std::to_string(i + 1)) << arm;  // the model's own names stay
    }
    EXPECT_EQ(robot.ros_base_link, ros_arm + "_link0") << arm;
  }
}

TEST_F(BadModel, WithoutRosBlockTheJointNamesAndBaseLink) {
  std::ifstream in(kPanda);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const size_t at = s.find("\nros:\n");
  ASSERT_NE(at, std::string::npos);
  const helix::testing::TempFile file("panda-no-ros.yaml");
  file.write(s.substr(0, at + 1));
  const RobotDescription robot = config::load_robot_model(file.path());
  ASSERT_EQ(robot.ros_joint_names.size(), 7u);
  EXPECT_EQ(robot.ros_joint_names[3], "A4");
  EXPECT_EQ(robot.ros_base_link, "base_link");
}

TEST_F(BadModel, RosNamesCountMustMatchTheJoints) {
  const int line = write_variant("panda_joint6, panda_joint7]", "panda_joint6]");
  expect_error(line, "ros.joint_names", "needs one name a joint (7), got 6");
}

TEST_F(BadModel, RosNamesMustBeRosNamesAndUnique) {
  int line = write_variant("panda_joint6,", "panda-joint6,");
  expect_error(line, "ros.joint_names[5]", "is not a ROS name");
  line = write_variant("panda_joint6,", "panda_joint1,");
  expect_error(line, "ros.joint_names[5]", "given twice");
  line = write_variant("base_link: panda_link0", "base_link: 'panda link0'");
  expect_error(line, "ros.base_link", "not a ROS frame name");
  line = write_variant("  base_link: panda_link0", "  base_frame: panda_link0");
  expect_error(line, "ros.base_frame", "unknown key");
}

}  // namespace
}  // namespace helix
