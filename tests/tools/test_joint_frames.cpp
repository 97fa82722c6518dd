// Joint origins for drawing: the model file's optional per-joint `origin` (checked against the
// screw axis by the loader) and joint_frames_space, which carries the origins to a
// configuration.
#include "helix/kinematics/joint_frames.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "allocation_counter.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/kinematics/robot_description.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "panda_variant_test.hpp"

namespace helix {
namespace {

const std::string kPanda = HELIX_SOURCE_DIR "/config/panda.yaml";

JointPoints<7> origins_of(const RobotDescription& robot) {
  JointPoints<7> o;
  for (int i = 0; i < 7; ++i) o.col(i) = robot.joints[static_cast<size_t>(i)].origin_home.value();
  return o;
}

JointVector<7> degrees(double a, double b, double c, double d, double e, double f, double g) {
  JointVector<7> q;
  q << a, b, c, d, e, f, g;
  return q * (std::numbers::pi / 180.0);
}

TEST(JointOrigins, PandaFileGivesFrankaOrigins) {
  const RobotDescription robot = config::load_robot_model(kPanda);
  const JointPoints<7> o = origins_of(robot);
  JointPoints<7> expected;
  expected << 0, 0, 0, 0.0825, 0, 0, 0.088,  //
      0, 0, 0, 0, 0, 0, 0,                   //
      0.333, 0.333, 0.649, 0.649, 1.033, 1.033, 1.033;
  EXPECT_TRUE(o.isApprox(expected, 1e-15)) << o;
}

TEST(JointOrigins, AtHomeTheFramesAreTheFileOrigins) {
  const RobotDescription robot = config::load_robot_model(kPanda);
  const ArmModel<7> model = make_arm_model<7>(robot, "flange");
  std::array<Mat4, 7> T;
  joint_frames_space(model, JointVector<7>::Zero().eval(), origins_of(robot), T);
  for (int i = 0; i < 7; ++i) {
    const Mat4& Ti = T[static_cast<size_t>(i)];
    EXPECT_TRUE((Ti.topLeftCorner<3, 3>().isIdentity(1e-15)));
    EXPECT_NEAR((Vec3(Ti.topRightCorner<3, 1>()) - origins_of(robot).col(i)).norm(), 0.0, 1e-15);
  }
}

// Seed case 2: the flange is 0.107 m from joint 7 along joint 7's axis (Franka's flange
// offset), so the last origin plus 0.107 m along omega_7(q) must be fk's flange position
// (0.312, 0, 0.7665 in the seed).
TEST(JointOrigins, SeedCase2LastOriginLeadsToTheFlange) {
  const RobotDescription robot = config::load_robot_model(kPanda);
  const ArmModel<7> model = make_arm_model<7>(robot, "flange");
  const JointVector<7> q = degrees(0, -40, 0, -110, 0, 90, 0);
  std::array<Mat4, 7> T;
  joint_frames_space(model, q, origins_of(robot), T);
  Mat4 T_sb;
  Jacobian<7> J_s;
  fk_jacobian_space(model, q, T_sb, J_s);
  const Vec3 omega7 = J_s.col(6).head<3>();
  const Vec3 flange = T[6].topRightCorner<3, 1>() + 0.107 * omega7;
  EXPECT_NEAR((flange - T_sb.topRightCorner<3, 1>()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(T_sb(0, 3), 0.312, 5e-4);
  EXPECT_NEAR(T_sb(2, 3), 0.7665, 5e-4);
  // Joints 3 and 4 are a4 = 0.0825 m apart, joints 2 and 3 d3 = 0.316 m, at any q.
  EXPECT_NEAR((T[3].topRightCorner<3, 1>() - T[2].topRightCorner<3, 1>()).norm(),
              0.0825, 1e-12);
  EXPECT_NEAR((T[2].topRightCorner<3, 1>() - T[1].topRightCorner<3, 1>()).norm(), 0.316, 1e-12);
}

// At any configuration each origin lies on its screw axis at q (v = -omega x origin, from the
// space Jacobian's columns), the link lengths between origins are those at home, the flange
// pose follows from the last frame, and nothing is allocated.
TEST(JointOrigins, RandomConfigurationsStayOnTheirAxes) {
  const RobotDescription robot = config::load_robot_model(kPanda);
  const ArmModel<7> model = make_arm_model<7>(robot, "flange");
  const JointPoints<7> home = origins_of(robot);
  std::mt19937_64 rng(20261212);
  std::array<Mat4, 7> T;
  for (int n = 0; n < 2000; ++n) {
    JointVector<7> q;
    for (int i = 0; i < 7; ++i) q(i) = std::uniform_real_distribution<double>(model.q_min_rad(i), model.q_max_rad(i))(rng);
    long allocations = 0;
    {
      testing::AllocationGuard guard;
      joint_frames_space(model, q, home, T);
      allocations = guard.count();
    }
    ASSERT_EQ(allocations, 0);
    const Jacobian<7> J_s = jacobian_space(model, q);
    for (int i = 0; i < 7; ++i) {
      const Vec3 o = T[static_cast<size_t>(i)].topRightCorner<3, 1>();
      const Vec3 w = J_s.col(i).head<3>();
      const Vec3 v = J_s.col(i).tail<3>();
      ASSERT_LT((v + w.cross(o)).norm(), 1e-12) << "joint " << i + 1;
      if (i > 0) {
        const double at_q = (o - T[static_cast<size_t>(i - 1)].topRightCorner<3, 1>()).norm();
        ASSERT_NEAR(at_q, (home.col(i) - home.col(i - 1)).norm(), 1e-12);
      }
    }
    const Mat4 T_sb = fk_space_poe(model, q);
    const Mat4 T_7b = compose(inverse_transform(T[6]), T_sb);
    const Mat4 expected = compose(make_transform(Mat3::Identity(), -home.col(6)), model.M_home);
    ASSERT_TRUE(T_7b.isApprox(expected, 1e-12));
  }
}

// The loader refuses an origin off its axis (naming line and key) and a partial set.
using OriginFile = testing::PandaVariantTest;

TEST_F(OriginFile, OffAxisOriginIsRefused) {
  const int line = write_variant("origin: [0.0825, 0, 0.649]", "origin: [0.09, 0, 0.649]");
  const InputError e = load_error();
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_EQ(e.field(), "joints[3].origin") << e.what();
  EXPECT_NE(std::string(e.what()).find("not on the joint axis"), std::string::npos) << e.what();
}

TEST_F(OriginFile, AnyPointOnTheAxisIsAccepted) {
  write_variant("origin: [0.0825, 0, 0.649]", "origin: [0.0825, 0.5, 0.649]");  // axis 4 is along y
  const RobotDescription robot = config::load_robot_model(path());
  EXPECT_NEAR(robot.joints[3].origin_home->y(), 0.5, 0);
}

TEST_F(OriginFile, SomeButNotAllOriginsIsRefused) {
  write_variant("origin: [0, 0, 0.649],      ", "");
  const InputError e = load_error();
  EXPECT_EQ(e.field(), "joints") << e.what();
  EXPECT_NE(std::string(e.what()).find("every joint or for none"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace helix
