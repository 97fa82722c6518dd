// The URDF reader: what it takes from the test URDFs (tests/urdf), the Panda URDF against
// config/panda.yaml, the YAML that `helix model import` writes loading back to the same model
// bit for bit, and each kind of bad file refused with the file, the element and its line.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/model/model_source.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "helix/model/robot_model_writer.hpp"
#include "helix/model/urdf_model_loader.hpp"
#include "temp_file.hpp"

namespace helix {
namespace {

std::string urdf(const std::string& name) { return HELIX_SOURCE_DIR "/tests/urdf/" + name; }

TEST(UrdfModel, PandaChainJointsAndTools) {
  const RobotDescription robot = config::load_urdf_model(urdf("panda.urdf"), "panda_link0", "panda_link8");
  EXPECT_EQ(robot.name, "panda");
  ASSERT_EQ(robot.joints.size(), 7u);
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(robot.joints[i].name, "panda_joint" + std::to_string(i + 1));
  EXPECT_EQ(robot.joints[3].q_min_rad, -3.0718);
  EXPECT_EQ(robot.joints[3].q_max_rad, -0.0698);
  EXPECT_EQ(robot.joints[6].v_max_rad_s, 2.61);
  EXPECT_FALSE(robot.joints[0].continuous);
  EXPECT_FALSE(robot.has_acceleration_limits);
  // The hand and its TCP hang from the flange by fixed joints; the fingers are prismatic: not tools.
  ASSERT_EQ(robot.tools.size(), 3u);
  EXPECT_EQ(robot.default_tool, "panda_link8");
  EXPECT_NE(robot.find_tool("panda_hand"), nullptr);
  EXPECT_NE(robot.find_tool("panda_hand_tcp"), nullptr);
  EXPECT_EQ(robot.find_tool("panda_leftfinger"), nullptr);
  // Home flange pose from the DH table: x forward, z down, 0.926 m up.
  Mat4 M;
  M << 1, 0, 0, 0.088, 0, -1, 0, 0, 0, 0, -1, 0.926, 0, 0, 0, 1;
  EXPECT_LT((robot.M_flange - M).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(
      (robot.find_tool("panda_hand_tcp")->M_home.topRightCorner<3, 1>() - Vec3(0.088, 0, 0.926 - 0.1034))
          .norm(),
      1e-15);
}

TEST(UrdfModel, BaseDefaultsToTheRootLink) {
  const RobotDescription a = config::load_urdf_model(urdf("ur5e.urdf"), "", "wrist_3_link");
  const RobotDescription b = config::load_urdf_model(urdf("ur5e.urdf"), "base_link", "wrist_3_link");
  ASSERT_EQ(a.joints.size(), 6u);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(a.joints[i].screw_space, b.joints[i].screw_space);
}

TEST(UrdfModel, BranchesOffTheChainAreIgnored) {
  const RobotDescription ur = config::load_urdf_model(urdf("ur5e.urdf"), "base_link", "wrist_3_link");
  EXPECT_EQ(ur.find_tool("camera_link"), nullptr);
  EXPECT_EQ(ur.find_tool("base"), nullptr);
  EXPECT_NE(ur.find_tool("tool0"), nullptr);
  const RobotDescription slider = config::load_urdf_model(urdf("slider_arm.urdf"), "base", "wrist");
  ASSERT_EQ(slider.joints.size(), 4u);  // swivel, lift, roll, pitch: not the wheel
  EXPECT_EQ(slider.joints[0].name, "swivel");
  EXPECT_EQ(slider.joints[1].name, "lift");
  EXPECT_EQ(slider.joints[2].name, "roll");
  EXPECT_EQ(slider.joints[3].name, "pitch");
}

TEST(UrdfModel, JointKindsAndNormalisedAxes) {
  const RobotDescription slider = config::load_urdf_model(urdf("slider_arm.urdf"), "base", "wrist");
  // swivel: axis "0 0 2" in a frame turned about z only: omega = z exactly, through (0, 0, 0.2).
  EXPECT_TRUE(slider.joints[0].revolute);
  EXPECT_NEAR((slider.joints[0].screw_space.head<3>() - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  // lift: prismatic, axis "0.1 0 1" normalised.
  const JointDescription& lift = slider.joints[1];
  EXPECT_FALSE(lift.revolute);
  EXPECT_FALSE(lift.continuous);
  EXPECT_EQ(lift.screw_space.head<3>().norm(), 0.0);
  EXPECT_NEAR(lift.screw_space.tail<3>().norm(), 1.0, 1e-15);
  EXPECT_EQ(lift.q_min_rad, -0.15);
  EXPECT_EQ(lift.q_max_rad, 0.25);
  // pitch: axis "0.6 0 0.8" is already a unit vector; revolute screws have |omega| = 1, omega . v = 0.
  for (const JointDescription& j : slider.joints) {
    if (!j.revolute) continue;
    EXPECT_NEAR(j.screw_space.head<3>().norm(), 1.0, 1e-15) << j.name;
    EXPECT_NEAR(j.screw_space.head<3>().dot(j.screw_space.tail<3>()), 0.0, 1e-15) << j.name;
  }
  // roll: continuous, no position limit, and said so.
  const JointDescription& roll = slider.joints[2];
  EXPECT_TRUE(roll.continuous);
  EXPECT_EQ(roll.q_min_rad, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(roll.q_max_rad, std::numeric_limits<double>::infinity());
  EXPECT_EQ(roll.v_max_rad_s, 2.0);

  const RobotDescription gen3 = config::load_urdf_model(urdf("gen3.urdf"), "base_link", "bracelet_link");
  ASSERT_EQ(gen3.joints.size(), 7u);
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(gen3.joints[i].continuous, i % 2 == 0) << gen3.joints[i].name;
  // The arm stands straight at home: 1.1873 m to the tool interface, 0.12 m more to the TCP.
  EXPECT_NEAR(gen3.find_tool("end_effector_link")->M_home(2, 3), 1.1873, 1e-12);
  EXPECT_NEAR(gen3.find_tool("tool_frame")->M_home(2, 3), 1.3073, 1e-12);
}

// config/panda.yaml is the seed's Panda: the same arm, its flange frame turned -90 degrees about
// z from Franka's panda_link8, and its "hand" tool is Franka's panda_hand.
TEST(UrdfModel, PandaUrdfMatchesPandaYaml) {
  const RobotDescription from_urdf =
      config::load_urdf_model(urdf("panda.urdf"), "panda_link0", "panda_link8");
  const RobotDescription from_yaml = config::load_robot_model(HELIX_SOURCE_DIR "/config/panda.yaml");
  const ArmModel<7> urdf_flange = make_arm_model<7>(from_urdf, "panda_link8");
  const ArmModel<7> urdf_hand = make_arm_model<7>(from_urdf, "panda_hand");
  const ArmModel<7> yaml_flange = make_arm_model<7>(from_yaml, "flange");
  const ArmModel<7> yaml_hand = make_arm_model<7>(from_yaml, "hand");
  const Mat4 flange_turn = make_transform(exp3(Vec3(0, 0, -std::numbers::pi / 2)), Vec3::Zero());
  // The seed's limits are Franka's rounded to whole degrees.
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(urdf_flange.q_min_rad(i), yaml_flange.q_min_rad(i), 1e-4) << i;
    EXPECT_NEAR(urdf_flange.q_max_rad(i), yaml_flange.q_max_rad(i), 1e-4) << i;
  }
  std::mt19937_64 rng(14);
  double worst_flange = 0.0, worst_hand = 0.0, worst_jacobian = 0.0;
  for (int k = 0; k < 10000; ++k) {
    JointVector<7> q;
    for (int i = 0; i < 7; ++i) {
      q(i) = std::uniform_real_distribution<double>(yaml_flange.q_min_rad(i), yaml_flange.q_max_rad(i))(rng);
    }
    worst_flange = std::max(
        worst_flange, (fk(yaml_flange, q) - compose(fk(urdf_flange, q), flange_turn)).cwiseAbs().maxCoeff());
    worst_hand = std::max(worst_hand, (fk(yaml_hand, q) - fk(urdf_hand, q)).cwiseAbs().maxCoeff());
    worst_jacobian = std::max(
        worst_jacobian, (jacobian_space(yaml_hand, q) - jacobian_space(urdf_hand, q)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_flange, 1e-12);
  EXPECT_LT(worst_hand, 1e-12);
  EXPECT_LT(worst_jacobian, 1e-12);
}

// ---- helix model import: the YAML it writes loads to the same model, bit for bit --------------

template <int N>
void expect_same_arm(const RobotDescription& a, const RobotDescription& b, const std::string& tool) {
  const ArmModel<N> x = make_arm_model<N>(a, tool);
  const ArmModel<N> y = make_arm_model<N>(b, tool);
  EXPECT_TRUE(x.S_space == y.S_space) << tool;
  EXPECT_TRUE(x.B_body == y.B_body) << tool;
  EXPECT_TRUE(x.M_home == y.M_home) << tool;
  EXPECT_TRUE(x.q_min_rad == y.q_min_rad && x.q_max_rad == y.q_max_rad && x.v_max_rad_s == y.v_max_rad_s)
      << tool;
  std::mt19937_64 rng(7);
  JointVector<N> lower, upper;
  sampling_range(x, lower, upper);
  for (int k = 0; k < 100; ++k) {
    JointVector<N> q;
    for (int i = 0; i < N; ++i) q(i) = std::uniform_real_distribution<double>(lower(i), upper(i))(rng);
    EXPECT_TRUE(fk(x, q) == fk(y, q)) << tool;
    EXPECT_TRUE(jacobian_body(x, q) == jacobian_body(y, q)) << tool;
  }
}

template <int N>
void expect_import_round_trip(const std::string& file, const std::string& base, const std::string& tip) {
  SCOPED_TRACE(file);
  const RobotDescription from_urdf = config::load_urdf_model(urdf(file), base, tip);
  const testing::TempFile yaml("imported.yaml");
  yaml.write(config::robot_model_yaml(from_urdf, "imported from " + file));
  const RobotDescription loaded = config::load_robot_model(yaml.path());
  EXPECT_EQ(loaded.name, from_urdf.name);
  EXPECT_TRUE(loaded.M_flange == from_urdf.M_flange);
  ASSERT_EQ(loaded.joints.size(), from_urdf.joints.size());
  for (size_t i = 0; i < loaded.joints.size(); ++i) {
    const JointDescription& a = from_urdf.joints[i];
    const JointDescription& b = loaded.joints[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.revolute, b.revolute);
    EXPECT_EQ(a.continuous, b.continuous);
    EXPECT_TRUE(a.screw_space == b.screw_space) << a.name;
    EXPECT_EQ(a.q_min_rad, b.q_min_rad) << a.name;
    EXPECT_EQ(a.q_max_rad, b.q_max_rad) << a.name;
    EXPECT_EQ(a.v_max_rad_s, b.v_max_rad_s) << a.name;
    ASSERT_TRUE(b.origin_home.has_value());
    EXPECT_TRUE(*a.origin_home == *b.origin_home) << a.name;
  }
  ASSERT_EQ(loaded.tools.size(), from_urdf.tools.size());
  EXPECT_EQ(loaded.default_tool, from_urdf.default_tool);
  for (const ToolDescription& t : from_urdf.tools) {
    const ToolDescription* u = loaded.find_tool(t.name);
    ASSERT_NE(u, nullptr) << t.name;
    EXPECT_TRUE(u->M_home == t.M_home) << t.name;
    EXPECT_TRUE(u->T_flange_tool == t.T_flange_tool) << t.name;
    expect_same_arm<N>(from_urdf, loaded, t.name);
  }
}

TEST(UrdfModel, ImportWritesYamlThatLoadsToTheSameModel) {
  expect_import_round_trip<7>("panda.urdf", "panda_link0", "panda_link8");
  expect_import_round_trip<7>("fr3.urdf", "fr3_link0", "fr3_link8");
  expect_import_round_trip<6>("ur5e.urdf", "base_link", "wrist_3_link");
  expect_import_round_trip<7>("gen3.urdf", "base_link", "bracelet_link");
  expect_import_round_trip<4>("slider_arm.urdf", "base", "wrist");
}

// A YAML model with everything the jerk-limited planners read (config/panda-fci.yaml: jerk and
// acceleration limits, margins, command rate) keeps all of it through the writer.
TEST(UrdfModel, WriterKeepsAccelerationJerkMarginsAndCommandRate) {
  const RobotDescription fci = config::load_robot_model(HELIX_SOURCE_DIR "/config/panda-fci.yaml");
  ASSERT_TRUE(fci.has_acceleration_limits && fci.has_jerk_limits);
  const testing::TempFile yaml("fci.yaml");
  yaml.write(config::robot_model_yaml(fci, "written from config/panda-fci.yaml"));
  const RobotDescription loaded = config::load_robot_model(yaml.path());
  EXPECT_TRUE(loaded.has_acceleration_limits);
  EXPECT_TRUE(loaded.has_jerk_limits);
  EXPECT_EQ(loaded.command_rate_hz, fci.command_rate_hz);
  EXPECT_EQ(loaded.margins.limit_eps, fci.margins.limit_eps);
  EXPECT_EQ(loaded.margins.lost_packets, fci.margins.lost_packets);
  ASSERT_EQ(loaded.joints.size(), fci.joints.size());
  for (size_t i = 0; i < fci.joints.size(); ++i) {
    EXPECT_EQ(loaded.joints[i].a_max_rad_s2, fci.joints[i].a_max_rad_s2) << i;
    EXPECT_EQ(loaded.joints[i].j_max_rad_s3, fci.joints[i].j_max_rad_s3) << i;
  }
  const PlanningLimits<7> a = planning_limits(make_arm_model<7>(fci, "flange"));
  const PlanningLimits<7> b = planning_limits(make_arm_model<7>(loaded, "flange"));
  EXPECT_TRUE(a.v_max_rad_s == b.v_max_rad_s);
  EXPECT_TRUE(*a.j_max_rad_s3 == *b.j_max_rad_s3);
}

// ---- bad files ----------------------------------------------------------------------------------

// A two-joint arm (links a, b, c) with `joints` in place of its joints.
std::string arm_urdf(const std::string& joints, const std::string& links = "") {
  return "<?xml version=\"1.0\"?>\n<robot name=\"bad\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n"
         "  <link name=\"c\"/>\n" +
         links + joints + "</robot>\n";
}

std::string joint(
    const std::string& name, const std::string& parent, const std::string& child,
    const std::string& type = "revolute", const std::string& origin = "<origin xyz=\"0 0 0.1\"/>",
    const std::string& axis = "<axis xyz=\"0 0 1\"/>",
    const std::string& limit = "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>") {
  return "  <joint name=\"" + name + "\" type=\"" + type + "\">\n    <parent link=\"" + parent +
         "\"/>\n    <child link=\"" + child + "\"/>\n    " + origin + "\n    " + axis + "\n    " + limit +
         "\n  </joint>\n";
}

const std::string kGoodJoints = joint("j1", "a", "b") + joint("j2", "b", "c");

int line_of(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  if (at == std::string::npos) {
    ADD_FAILURE() << "not in the file: " << needle;
    return -1;
  }
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

class BadUrdf : public ::testing::Test {
 protected:
  // Loads `text` as a URDF file, base a, tip c (unless given), and returns the refusal.
  InputError error(const std::string& text, const std::string& base = "a", const std::string& tip = "c") {
    text_ = text;
    file_.write(text);
    try {
      config::load_urdf_model(file_.path(), base, tip);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file_.path());
      EXPECT_NE(std::string(e.what()).find(file_.path()), std::string::npos) << e.what();
      return e;
    }
    ADD_FAILURE() << "the bad file was accepted";
    return InputError("", 0, "", "");
  }
  void expect(const InputError& e, int line, const std::string& field, const std::string& phrase) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
    if (line > 0) {
      EXPECT_NE(std::string(e.what()).find(file_.path() + ":" + std::to_string(line) + ":"),
                std::string::npos)
          << e.what();
    }
  }
  int line(const std::string& needle) const { return line_of(text_, needle); }

  testing::TempFile file_{"bad.urdf"};
  std::string text_;
};

TEST_F(BadUrdf, GoodArmLoads) {
  file_.write(arm_urdf(kGoodJoints));
  const RobotDescription robot = config::load_urdf_model(file_.path(), "a", "c");
  EXPECT_EQ(robot.joints.size(), 2u);
  // ROS 2 hears the URDF's own names (a helixd.yaml with a URDF model and ros2 on once failed
  // with "'ros.joint_names': needs 1..8 names, got 0").
  EXPECT_EQ(robot.ros_joint_names, (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(robot.ros_base_link, "a");
}

TEST_F(BadUrdf, ADocumentTypeDeclarationIsNamedWithItsLine) {
  const std::string text = "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n  <!ENTITY len \"0.1\">\n]>\n" +
                           arm_urdf(kGoodJoints).substr(22);
  expect(error(text), 2, "", "a document type declaration");
}

// A file named .urdf is a URDF whatever it holds: YAML in it is "not XML", not a YAML model.
TEST_F(BadUrdf, ANonXmlUrdfFileIsToldItIsNotXml) {
  file_.write("name: panda\njoints: []\n");
  try {
    config::load_model({file_.path(), "a", "c"});
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not XML"), std::string::npos) << e.what();
  }
}

TEST_F(BadUrdf, NotXml) {
  // tinyxml2 reports the element left open, at the line where its end tag is missing.
  const InputError e = error("<?xml version=\"1.0\"?>\n<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n");
  EXPECT_EQ(e.line(), 3) << e.what();
  EXPECT_NE(std::string(e.what()).find("not XML"), std::string::npos) << e.what();
}

TEST_F(BadUrdf, NotARobot) {
  expect(error("<?xml version=\"1.0\"?>\n<model name=\"x\"/>\n"), 2, "", "not a URDF");
}

TEST_F(BadUrdf, MissingFile) {
  try {
    config::load_urdf_model("/nonexistent/arm.urdf", "a", "c");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/arm.urdf");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST_F(BadUrdf, MissingLink) {
  const InputError e = error(arm_urdf(joint("j1", "a", "b") + joint("j2", "b", "nope")));
  expect(e, line("<child link=\"nope\"/>"), "joint[j2]/child", "no link named 'nope'");
}

TEST_F(BadUrdf, MissingJoint) {
  // c hangs from nothing: two roots, which liburdfdom refuses (it names the links, not a line).
  const InputError e = error(arm_urdf(joint("j1", "a", "b")));
  EXPECT_NE(std::string(e.what()).find("root"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("liburdfdom"), std::string::npos) << e.what();
  EXPECT_GT(e.line(), 0) << e.what();  // the line of the link it names
}

TEST_F(BadUrdf, TipLinkNotInTheFile) {
  expect(error(arm_urdf(kGoodJoints), "a", "d"), 0, "tip_link", "no link named 'd'");
}

TEST_F(BadUrdf, BaseAndTipNotConnected) {
  // d is a second branch from a: c is not below d.
  const std::string text = arm_urdf(kGoodJoints + joint("j3", "a", "d"), "  <link name=\"d\"/>\n");
  expect(error(text, "d", "c"), line_of(text, "<link name=\"c\"/>"), "link[c]", "not connected");
}

TEST_F(BadUrdf, LoopThroughTwoParents) {
  const std::string text = arm_urdf(kGoodJoints + joint("j3", "a", "c"));
  expect(error(text), line_of(text, "<joint name=\"j3\""), "joint[j3]", "a loop");
}

TEST_F(BadUrdf, LoopBackToItself) {
  // a -> b -> c -> a: every link has one parent, and there is no root.
  const std::string text = arm_urdf(kGoodJoints + joint("j3", "c", "a"));
  const InputError e = error(text);
  EXPECT_NE(std::string(e.what()).find("a loop"), std::string::npos) << e.what();
  EXPECT_EQ(e.field().rfind("joint[", 0), 0u) << e.what();
  EXPECT_GT(e.line(), 0);
}

TEST_F(BadUrdf, UnknownJointType) {
  const std::string text = arm_urdf(joint("j1", "a", "b") + joint("j2", "b", "c", "spherical"));
  expect(error(text), line_of(text, "<joint name=\"j2\""), "joint[j2]", "unknown joint type 'spherical'");
}

TEST_F(BadUrdf, ZeroAxis) {
  const std::string text =
      arm_urdf(joint("j1", "a", "b") +
               joint("j2", "b", "c", "revolute", "<origin xyz=\"0 0 0.1\"/>", "<axis xyz=\"0 0 0\"/>"));
  expect(error(text), line_of(text, "<axis xyz=\"0 0 0\"/>"), "joint[j2]/axis", "zero axis");
}

// Finite numbers that overflow on the way: liburdfdom's normalisation turned 1e200 0 0 into a
// zero axis (a joint that moves nothing), and a 1e308 offset overflows the home pose.
TEST_F(BadUrdf, AxisThatCannotBeNormalisedAndOffsetBeyondAnyCell) {
  const std::string huge_axis =
      arm_urdf(joint("j1", "a", "b") +
               joint("j2", "b", "c", "revolute", "<origin xyz=\"0 0 0.1\"/>", "<axis xyz=\"1e200 0 0\"/>"));
  expect(error(huge_axis), line_of(huge_axis, "<axis xyz=\"1e200 0 0\"/>"), "joint[j2]/axis", "too long to normalise");
  const std::string tiny_axis =
      arm_urdf(joint("j1", "a", "b") +
               joint("j2", "b", "c", "revolute", "<origin xyz=\"0 0 0.1\"/>", "<axis xyz=\"1e-200 0 0\"/>"));
  expect(error(tiny_axis), line_of(tiny_axis, "<axis xyz=\"1e-200 0 0\"/>"), "joint[j2]/axis", "too short to normalise");
  const std::string far =
      arm_urdf(joint("j1", "a", "b", "revolute", "<origin xyz=\"1e308 0 0.1\"/>") + joint("j2", "b", "c"));
  expect(error(far), line_of(far, "<origin xyz=\"1e308 0 0.1\"/>"), "joint[j1]/origin",
         "xyz: an offset of 1e+308 m; a joint sits within 1000 m");
}

TEST_F(BadUrdf, NanInOrigin) {
  const std::string text =
      arm_urdf(joint("j1", "a", "b", "revolute", "<origin xyz=\"0 nan 0.1\"/>") + joint("j2", "b", "c"));
  expect(error(text), line_of(text, "<origin xyz=\"0 nan 0.1\"/>"), "joint[j1]/origin",
         "xyz: 'nan' is not a finite number");
}

TEST_F(BadUrdf, LowerAboveUpper) {
  const std::string limit = "<limit lower=\"1\" upper=\"-1\" velocity=\"1\" effort=\"1\"/>";
  const std::string text =
      arm_urdf(joint("j1", "a", "b") + joint("j2", "b", "c", "revolute", "<origin xyz=\"0 0 0.1\"/>",
                                             "<axis xyz=\"0 0 1\"/>", limit));
  expect(error(text), line_of(text, limit), "joint[j2]/limit", "must be below upper");
}

TEST_F(BadUrdf, NoVelocityLimit) {
  const std::string limit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\"/>";
  const std::string text =
      arm_urdf(joint("j1", "a", "b") + joint("j2", "b", "c", "revolute", "<origin xyz=\"0 0 0.1\"/>",
                                             "<axis xyz=\"0 0 1\"/>", limit));
  // liburdfdom finds this one; its messages name the joint and the element.
  expect(error(text), line_of(text, limit), "joint[j2]/limit", "liburdfdom: joint limit: no velocity");
}

TEST_F(BadUrdf, MimicJointOnTheChain) {
  // The Panda's right finger mimics the left one: a chain to it is refused, with the reason.
  try {
    config::load_urdf_model(urdf("panda.urdf"), "panda_link0", "panda_rightfinger");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "joint[panda_finger_joint2]/mimic") << e.what();
    EXPECT_EQ(e.line(), 104) << e.what();
    EXPECT_NE(std::string(e.what()).find("mimic joint on the chain"), std::string::npos) << e.what();
  }
}

TEST_F(BadUrdf, MoreThanEightJoints) {
  // a -> b -> c, then seven more: nine moving joints from a to l7.
  std::string links, joints = kGoodJoints;
  for (int i = 1; i <= 7; ++i) {
    links += "  <link name=\"l" + std::to_string(i) + "\"/>\n";
    joints += joint("k" + std::to_string(i), i == 1 ? "c" : "l" + std::to_string(i - 1), "l" + std::to_string(i));
  }
  const InputError e = error(arm_urdf(joints, links), "a", "l7");
  EXPECT_NE(std::string(e.what()).find("has 9 moving joints; helix handles 1 to 8"), std::string::npos) << e.what();
  EXPECT_EQ(e.field(), "link[l7]");
  EXPECT_GT(e.line(), 0);
}

TEST_F(BadUrdf, NoMovingJoint) {
  const std::string text = arm_urdf(joint("j1", "a", "b", "fixed") + joint("j2", "b", "c", "fixed"));
  expect(error(text), line_of(text, "<link name=\"c\"/>"), "link[c]", "no moving joint");
}

}  // namespace
}  // namespace helix
