// The chapter 3 controllers on the seed's reach cases (3.2), from q0 = [0, 0, 0, -pi/2, 0, pi/2, 0]
// with the cylinder tool (3.1), plus the invalid-input, wall and allocation cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "helix/planners/tool_tip_controller.hpp"

namespace helix {
namespace {

constexpr double kPi = std::numbers::pi;
using Controller = ToolTipController<7, 8>;

ArmModel<7> cylinder_model() {
  const RobotDescription robot = config::load_robot_model(std::string(HELIX_SOURCE_DIR) + "/config/panda.yaml");
  return make_arm_model<7>(robot, "cylinder");
}

JointVector<7> q0() {
  JointVector<7> q;
  q << 0.0, 0.0, 0.0, -kPi / 2.0, 0.0, kPi / 2.0, 0.0;
  return q;
}

struct Case {
  const char* name;
  Vec3 goal;
  VirtualWall wall;  // normal toward the start tip's (and the goal's) side
  int seed_iterations[4];  // (a), (b), (c), (d) as the seed reports them
};

std::vector<Case> seed_cases() {
  return {
      {"forward", Vec3(0.75, 0.0, 0.3), {Vec3(0, 0, 1), Vec3(0, 0, 0.29)}, {5, 5, 5, 6}},
      {"side", Vec3(0.0, 0.5, 0.3), {Vec3(1, 0, -1), Vec3(0, 0, 0.5)}, {10, 8, 8, 7}},
      {"backward", Vec3(-0.4, 0.3, 0.6), {Vec3(0.5, std::sqrt(3.0) / 2.0, 0), Vec3(-0.2, 0, 0)}, {14, 8, 11, 10}},
  };
}

TEST(ToolTipController, CylinderToolIsTheSeedsM) {
  const ArmModel<7> model = cylinder_model();
  Mat4 M;
  M << 0.7071, 0.7071, 0, 0.088, 0.7071, -0.7071, 0, 0, 0, 0, -1, 0.826, 0, 0, 0, 1;
  EXPECT_LT((model.M_home - M).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(ToolTipController, SeedWallsAreOnTheStartTipsSide) {
  const ArmModel<7> model = cylinder_model();
  const Vec3 tip = fk(model, q0()).topRightCorner<3, 1>();
  for (const Case& c : seed_cases()) {
    EXPECT_GT(c.wall.normal.dot(tip - c.wall.point_m), 0.0) << c.name;
    EXPECT_GE(c.wall.normal.dot(c.goal - c.wall.point_m), 0.0) << c.name;
  }
}

TEST(ToolTipController, FourVariantsThreeReaches) {
  const ArmModel<7> model = cylinder_model();
  const char* variant_names[4] = {"(a) position", "(b) keep axis", "(c) walls", "(d) keep axis + walls"};
  for (int variant = 0; variant < 4; ++variant) {
    for (const Case& c : seed_cases()) {
      ToolTipSettings settings;
      settings.keep_axis = variant == 1 || variant == 3;
      const bool with_wall = variant >= 2;
      Controller controller(model, settings);
      std::vector<Controller::TraceRow> trace(static_cast<size_t>(settings.max_iterations + 1));
      controller.set_trace(trace);
      std::span<const VirtualWall> walls;
      if (with_wall) walls = std::span<const VirtualWall>(&c.wall, 1);
      const ReachResult<7> r = controller.run(q0(), c.goal, walls);
      SCOPED_TRACE(std::string(variant_names[variant]) + " " + c.name);
      ASSERT_EQ(r.status, ReachStatus::kConverged) << to_string(r.status);
      EXPECT_LE((r.state.tip - c.goal).norm(), 0.003);
      EXPECT_GE(r.iterations, 3);
      EXPECT_LE(r.iterations, 30);
      ASSERT_EQ(controller.trace_size(), r.iterations + 1);
      for (int k = 0; k < controller.trace_size(); ++k) {
        const auto& row = trace[static_cast<size_t>(k)];
        EXPECT_EQ(row.iteration, k);
        EXPECT_TRUE(within_limits(model, JointVector<7>(row.q))) << "iterate " << k;
        if (with_wall) {
          EXPECT_GE(row.wall_distance[0], 0.0) << "iterate " << k;
          EXPECT_GE(c.wall.normal.normalized().dot(row.tip - c.wall.point_m), 0.0) << "iterate " << k;
        }
      }
      if (settings.keep_axis) {
        EXPECT_LE((r.state.axis - Vec3(0, 0, -1)).norm(), 0.01);
      }
      std::printf("[reach] %-22s %-8s iterations %2d (seed %2d)  tip (%.4f, %.4f, %.4f)  axis (%.3f, %.3f, %.3f)\n",
                  variant_names[variant], c.name, r.iterations, c.seed_iterations[variant], r.state.tip.x(),
                  r.state.tip.y(), r.state.tip.z(), r.state.axis.x(), r.state.axis.y(), r.state.axis.z());
    }
  }
}

TEST(ToolTipController, NanAndInfInputsAreInvalid) {
  const ArmModel<7> model = cylinder_model();
  Controller controller(model, ToolTipSettings{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  JointVector<7> q = q0();
  q(2) = nan;
  EXPECT_EQ(controller.run(q, Vec3(0.5, 0, 0.3), {}).status, ReachStatus::kInvalidInput);
  q = q0();
  q(5) = inf;
  EXPECT_EQ(controller.run(q, Vec3(0.5, 0, 0.3), {}).status, ReachStatus::kInvalidInput);
  EXPECT_EQ(controller.run(q0(), Vec3(nan, 0, 0.3), {}).status, ReachStatus::kInvalidInput);
  EXPECT_EQ(controller.run(q0(), Vec3(0.5, inf, 0.3), {}).status, ReachStatus::kInvalidInput);
  const VirtualWall bad_wall{Vec3(0, nan, 1), Vec3(0, 0, 0.29)};
  EXPECT_EQ(controller.run(q0(), Vec3(0.75, 0, 0.3), std::span(&bad_wall, 1)).status, ReachStatus::kInvalidInput);
  const VirtualWall zero_normal{Vec3::Zero(), Vec3(0, 0, 0.29)};
  EXPECT_EQ(controller.run(q0(), Vec3(0.75, 0, 0.3), std::span(&zero_normal, 1)).status, ReachStatus::kInvalidInput);
  // NaN in the per-step bounds: invalid, q untouched and finite.
  ASSERT_EQ(controller.start(q0(), Vec3(0.75, 0, 0.3), {}), ReachStatus::kRunning);
  JointVector<7> lo = JointVector<7>::Constant(-0.1);
  JointVector<7> hi = JointVector<7>::Constant(0.1);
  lo(3) = nan;
  EXPECT_EQ(controller.step(lo, hi), ReachStatus::kInvalidInput);
  EXPECT_TRUE(controller.state().q.allFinite());
  EXPECT_EQ(controller.state().q, q0());
}

// Finite but absurd goals overflow inside the step (|b1|^2 ~ 1e600): each run ends with a
// verdict, and every iterate it took is finite and inside the joint limits.
TEST(ToolTipController, HugeFiniteGoalsNeverYieldANonFiniteIterate) {
  const ArmModel<7> model = cylinder_model();
  const VirtualWall floor{Vec3(0, 0, 1), Vec3(0, 0, 0.05)};
  for (const bool keep_axis : {false, true}) {
    ToolTipSettings settings;
    settings.keep_axis = keep_axis;
    settings.max_iterations = 200;
    Controller controller(model, settings);
    for (const double far : {1e150, 1e200, 1e300, std::numeric_limits<double>::max()}) {
      for (const Vec3& goal : {Vec3(far, 0, 0.3), Vec3(0.5, -far, 0.3), Vec3(0.4, 0.1, far)}) {
        ReachStatus status = controller.start(q0(), goal, std::span(&floor, 1));
        int steps = 0;
        while (status == ReachStatus::kRunning && steps++ < 1000) status = controller.step();
        SCOPED_TRACE(::testing::Message() << "goal " << goal.transpose() << " keep_axis " << keep_axis);
        EXPECT_NE(status, ReachStatus::kRunning);
        EXPECT_NE(status, ReachStatus::kConverged);
        EXPECT_TRUE(controller.state().q.allFinite());
        EXPECT_TRUE((controller.state().q.array() >= model.q_min_rad.array()).all());
        EXPECT_TRUE((controller.state().q.array() <= model.q_max_rad.array()).all());
        std::printf("goal %.3g %.3g %.3g keep_axis %d: %s after %d steps\n", goal.x(), goal.y(), goal.z(),
                    keep_axis ? 1 : 0, to_string(status), controller.iterations());
      }
    }
  }
}

TEST(ToolTipController, StartOnTheWrongSideOfAWall) {
  const ArmModel<7> model = cylinder_model();
  Controller controller(model, ToolTipSettings{});
  const VirtualWall flipped{Vec3(0, 0, -1), Vec3(0, 0, 0.29)};  // allowed z <= 0.29: start is above
  EXPECT_EQ(controller.run(q0(), Vec3(0.75, 0, 0.3), std::span(&flipped, 1)).status,
            ReachStatus::kStartViolatesWall);
  // With the side taken from the start, the same wall is fine.
  ToolTipSettings from_start;
  from_start.allowed_side_from_start = true;
  Controller oriented(model, from_start);
  EXPECT_EQ(oriented.run(q0(), Vec3(0.75, 0, 0.3), std::span(&flipped, 1)).status, ReachStatus::kConverged);
  EXPECT_GT(oriented.wall_normal(0).z(), 0.99);
}

TEST(ToolTipController, ContradictoryWallsAreInfeasible) {
  const ArmModel<7> model = cylinder_model();
  Controller controller(model, ToolTipSettings{});
  const VirtualWall walls[2] = {{Vec3(0, 0, 1), Vec3(0, 0, 0.6)},    // z >= 0.6
                                {Vec3(0, 0, -1), Vec3(0, 0, 0.2)}};  // z <= 0.2
  EXPECT_EQ(controller.run(q0(), Vec3(0.5, 0, 0.4), walls).status, ReachStatus::kInfeasible);
}

TEST(ToolTipController, PerStepBoundsAreRespected) {
  const ArmModel<7> model = cylinder_model();
  ToolTipSettings settings;
  settings.keep_axis = true;
  Controller controller(model, settings);
  const Case c = seed_cases()[2];
  ASSERT_EQ(controller.start(q0(), c.goal, std::span(&c.wall, 1)), ReachStatus::kRunning);
  const JointVector<7> limit = JointVector<7>::Constant(0.05);
  ReachStatus status = ReachStatus::kRunning;
  int steps = 0;
  JointVector<7> previous = controller.state().q;
  while (status == ReachStatus::kRunning && steps < 200) {
    status = controller.step(-limit, limit);
    EXPECT_LE((controller.state().q - previous).cwiseAbs().maxCoeff(), 0.05 + 1e-12);
    previous = controller.state().q;
    ++steps;
  }
  EXPECT_EQ(status, ReachStatus::kConverged);
  std::printf("[reach] backward (d) with |dq| <= 0.05 per step: %d steps\n", steps);
  // Bounds that leave no room inside the joint limits: infeasible, q unchanged.
  ToolTipSettings plain;
  Controller other(model, plain);
  ASSERT_EQ(other.start(q0(), c.goal, {}), ReachStatus::kRunning);
  JointVector<7> lo = JointVector<7>::Zero();
  lo(3) = 2.0;  // q4 = -pi/2 + 2 > q4_max = -4 deg
  EXPECT_EQ(other.step(lo, JointVector<7>::Constant(3.0)), ReachStatus::kInfeasible);
  EXPECT_EQ(other.state().q, q0());
}

TEST(ToolTipController, StepAllocatesNothing) {
  const ArmModel<7> model = cylinder_model();
  ToolTipSettings settings;
  settings.keep_axis = true;
  Controller controller(model, settings);
  const Case c = seed_cases()[2];
  std::vector<Controller::TraceRow> trace(8);
  long count = 0;
  {
    testing::AllocationGuard guard;
    controller.start(q0(), c.goal, std::span(&c.wall, 1));
    controller.step();
    controller.step();
    count = guard.count();
  }
  EXPECT_EQ(count, 0);
  controller.set_trace(trace);  // tracing into the caller's buffer allocates nothing either
  {
    testing::AllocationGuard guard;
    controller.start(q0(), c.goal, std::span(&c.wall, 1));
    controller.step();
    count = guard.count();
  }
  EXPECT_EQ(count, 0);
  EXPECT_EQ(controller.trace_size(), 2);
}

}  // namespace
}  // namespace helix
