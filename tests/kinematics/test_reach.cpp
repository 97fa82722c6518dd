// reach_radius_m: a bound that holds for every q, and is not loose where it can be exact.
#include "helix/kinematics/reach.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "helix/kinematics/forward_kinematics.hpp"
#include "panda_fixture.hpp"

namespace helix {
namespace {

template <int N>
double farthest_sampled_tool_origin_m(const ArmModel<N>& model, double q_range_rad, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-q_range_rad, q_range_rad);
  double farthest = 0.0;
  for (int k = 0; k < 100000; ++k) {
    JointVector<N> q;
    for (int j = 0; j < N; ++j) q(j) = u(rng);
    farthest = std::max(farthest, fk(model, q).template topRightCorner<3, 1>().norm());
  }
  return farthest;
}

TEST(Reach, HoldsEveryPandaToolOriginForAnyJointValues) {
  for (const char* tool : {"flange", "cylinder"}) {
    const ArmModel<7>& model = test::panda(tool);
    const double radius = reach_radius_m(model);
    // Limits ignored: the bound claims every q, so sample far outside the Panda's limits.
    const double farthest = farthest_sampled_tool_origin_m(model, 2.0 * std::numbers::pi, 11);
    EXPECT_LE(farthest, radius) << tool;
    // Not loose: the Panda stretched straight up reaches about 1.2 m (flange) of the bound.
    EXPECT_GT(farthest, 0.85 * radius) << tool;
    std::printf("panda %s: reach bound %.4f m, farthest of 1e5 samples %.4f m\n", tool, radius, farthest);
  }
}

TEST(Reach, IncludesPrismaticStrokesAndGeneralAxes) {
  const ArmModel<4> model = make_arm_model<4>(test::mixed_arm());
  const double radius = reach_radius_m(model);
  // The prismatic joint's stroke is +-3 (test::mixed_arm), so sample its whole range.
  EXPECT_LE(farthest_sampled_tool_origin_m(model, 3.0, 12), radius);
}

TEST(Reach, IsExactForAPlanarArmStretchedOutAtHome) {
  // Two z axes 1.0 m apart along x, the tool 0.5 m further: 1.5 m, reached at q = 0.
  RobotDescription robot;
  robot.source = "planar";
  robot.name = "planar";
  for (const double x : {0.0, 1.0}) {
    JointDescription j;
    j.revolute = true;
    j.screw_space << 0, 0, 1, -Vec3::UnitZ().cross(Vec3(x, 0, 0));
    j.q_min_rad = -3.0;
    j.q_max_rad = 3.0;
    j.v_max_rad_s = 1.0;
    robot.joints.push_back(j);
  }
  ToolDescription tool;
  tool.name = "tip";
  tool.M_home = make_transform(Mat3::Identity(), Vec3(1.5, 0, 0));
  robot.tools = {tool};
  robot.default_tool = "tip";
  EXPECT_NEAR(reach_radius_m(make_arm_model<2>(robot)), 1.5, 1e-15);
}

}  // namespace
}  // namespace helix
