// The URDF reader against KDL on the same files: kdl_parser builds KDL's chain from each test
// URDF (tests/urdf), and helix's model of the same chain must give the same tool pose and
// Jacobians on 10,000 random configurations, to 1e-12, for the tip and every tool link.
#include <gtest/gtest.h>

#include <random>
#include <span>
#include <string>
#include <vector>

#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/model/urdf_model_loader.hpp"
#include "kdl_urdf_reference.hpp"

namespace helix {
namespace {

constexpr int kConfigurations = 10000;
constexpr double kTolerance = 1e-12;

struct Case {
  std::string file;  // in tests/urdf
  std::string base;
  std::string tip;
  std::vector<std::string> tools;  // links fixed to the tip, besides the tip itself
  size_t joints;
};

std::string urdf(const std::string& name) { return HELIX_SOURCE_DIR "/tests/urdf/" + name; }

template <int N>
void expect_same_as_kdl(const Case& c, const RobotDescription& robot, const std::string& tool) {
  SCOPED_TRACE(c.file + " tool " + tool);
  const ArmModel<N> model = make_arm_model<N>(robot, tool);
  const testing::KdlUrdfChain kdl(urdf(c.file), c.base, tool);
  ASSERT_EQ(kdl.joint_count(), static_cast<size_t>(N));
  const std::vector<std::string> names = kdl.joint_names();
  for (int i = 0; i < N; ++i)
    EXPECT_EQ(robot.joints[static_cast<size_t>(i)].name, names[static_cast<size_t>(i)]);

  std::mt19937_64 rng(1400 + N);
  JointVector<N> lower, upper;
  sampling_range(model, lower, upper);
  double worst_pose = 0.0, worst_space = 0.0, worst_body = 0.0;
  for (int k = 0; k < kConfigurations; ++k) {
    JointVector<N> q;
    for (int i = 0; i < N; ++i) q(i) = std::uniform_real_distribution<double>(lower(i), upper(i))(rng);
    const std::span<const double> qs(q.data(), N);

    Mat4 T_kdl;
    const std::array<double, 16> T = kdl.fk(qs);
    for (int r = 0; r < 4; ++r) {
      for (int col = 0; col < 4; ++col) T_kdl(r, col) = T[static_cast<size_t>(4 * r + col)];
    }
    const Mat4 T_sb = fk(model, q);
    worst_pose = std::max(worst_pose, (T_sb - T_kdl).cwiseAbs().maxCoeff());
    worst_pose = std::max(worst_pose, (fk_space_poe(model, q) - T_kdl).cwiseAbs().maxCoeff());

    // KDL: rows [v; omega], base-frame axes, velocity of the tool origin. helix's J_s gives the
    // velocity of the point at the base origin: v_s = v_tool - omega x p_tool; J_b = Ad(T_bs) J_s.
    const std::vector<double> J = kdl.jacobian(qs);
    const Vec3 p = T_kdl.topRightCorner<3, 1>();
    const Mat3 R = T_kdl.topLeftCorner<3, 3>();
    Jacobian<N> J_s_kdl, J_b_kdl;
    for (int i = 0; i < N; ++i) {
      const Vec3 v(J[static_cast<size_t>(0 * N + i)], J[static_cast<size_t>(1 * N + i)],
                   J[static_cast<size_t>(2 * N + i)]);
      const Vec3 w(J[static_cast<size_t>(3 * N + i)], J[static_cast<size_t>(4 * N + i)],
                   J[static_cast<size_t>(5 * N + i)]);
      J_s_kdl.col(i) << w, v - w.cross(p);
      J_b_kdl.col(i) << R.transpose() * w, R.transpose() * v;
    }
    worst_space = std::max(worst_space, (jacobian_space(model, q) - J_s_kdl).cwiseAbs().maxCoeff());
    worst_body = std::max(worst_body, (jacobian_body(model, q) - J_b_kdl).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_pose, kTolerance);
  EXPECT_LT(worst_space, kTolerance);
  EXPECT_LT(worst_body, kTolerance);
  std::printf("  %s, tool %s: worst |T - T_kdl| %.2e, |J_s - J_s,kdl| %.2e, |J_b - J_b,kdl| %.2e\n",
              c.file.c_str(), tool.c_str(), worst_pose, worst_space, worst_body);
}

template <int N>
void check_case(const Case& c) {
  const RobotDescription robot = config::load_urdf_model(urdf(c.file), c.base, c.tip);
  ASSERT_EQ(robot.joints.size(), static_cast<size_t>(N));
  expect_same_as_kdl<N>(c, robot, c.tip);
  for (const std::string& tool : c.tools) expect_same_as_kdl<N>(c, robot, tool);
}

TEST(UrdfAgainstKdl, Panda) {
  check_case<7>({"panda.urdf", "panda_link0", "panda_link8", {"panda_hand", "panda_hand_tcp"}, 7});
}

TEST(UrdfAgainstKdl, Fr3) {
  check_case<7>({"fr3.urdf", "fr3_link0", "fr3_link8", {"fr3_hand", "fr3_hand_tcp"}, 7});
}

TEST(UrdfAgainstKdl, Ur5e) {
  check_case<6>({"ur5e.urdf", "base_link", "wrist_3_link", {"flange", "tool0"}, 6});
}

TEST(UrdfAgainstKdl, Gen3) {
  check_case<7>({"gen3.urdf", "base_link", "bracelet_link", {"end_effector_link", "tool_frame"}, 7});
}

TEST(UrdfAgainstKdl, SliderArm) { check_case<4>({"slider_arm.urdf", "base", "wrist", {"gripper"}, 4}); }

// A chain that starts above the root: the UR5e's forearm to its flange (3 joints).
TEST(UrdfAgainstKdl, ChainFromAMiddleLink) {
  check_case<3>({"ur5e.urdf", "forearm_link", "flange", {"tool0"}, 3});
}

}  // namespace
}  // namespace helix
