// The robot model file: the good one loads, and each kind of bad file is refused with one
// error naming the file, the line and the key.
#include "config/robot_model_loader.hpp"

#include <gtest/gtest.h>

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
  EXPECT_FALSE(robot.has_acceleration_limits);
  EXPECT_EQ(robot.default_tool, "flange");
  EXPECT_NE(robot.find_tool("cylinder"), nullptr);
  EXPECT_THROW(make_arm_model<7>(robot, "no-such-tool"), InputError);
  EXPECT_THROW(make_arm_model<6>(robot, "flange"), InputError);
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

TEST(RobotModel, MissingFile) {
  try {
    config::load_robot_model("/nonexistent/robot.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace helix
