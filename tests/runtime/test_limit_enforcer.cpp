#include "controller/limit_enforcer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace helix::runtime {
namespace {

using V3 = JointVector<3>;
constexpr double kDt = 1e-3;

JointLimits<3> limits(bool with_acceleration) {
  JointLimits<3> l;
  l.q_min_rad = V3(-1.0, -2.0, -0.5);
  l.q_max_rad = V3(1.0, 2.0, 0.5);
  l.v_max_rad_s = V3(2.0, 1.0, 4.0);
  if (with_acceleration) l.a_max_rad_s2 = V3(10.0, 20.0, 40.0);
  return l;
}

TEST(LimitEnforcer, FromModelAppliesMarginAndFractions) {
  ArmModel<3> model;
  model.q_min_rad = V3(-1.0, -2.0, -0.5);
  model.q_max_rad = V3(1.0, 2.0, 0.5);
  model.v_max_rad_s = V3(2.0, 1.0, 4.0);
  model.a_max_rad_s2 = V3(10.0, 20.0, 40.0);
  const JointLimits<3> l = JointLimits<3>::from_model(model, 0.1, 0.5, true, 0.25);
  EXPECT_DOUBLE_EQ(l.q_min_rad(0), -0.9);
  EXPECT_DOUBLE_EQ(l.q_max_rad(2), 0.4);
  EXPECT_DOUBLE_EQ(l.v_max_rad_s(1), 0.5);
  ASSERT_TRUE(l.a_max_rad_s2.has_value());
  EXPECT_DOUBLE_EQ((*l.a_max_rad_s2)(2), 10.0);
  EXPECT_FALSE(JointLimits<3>::from_model(model, 0.1, 0.5, false, 1.0).a_max_rad_s2.has_value());
}

TEST(LimitEnforcer, PositionExactlyAtTheLimitPasses) {
  LimitEnforcer<3> e(limits(false), kDt);
  e.reset(V3(0.999, 0.0, 0.0));
  V3 q, dq;
  const EnforcerReport r = e.apply(V3(1.0, 0.0, 0.0), q, dq);
  EXPECT_FALSE(r.position_clamped);
  EXPECT_FALSE(r.velocity_scaled);
  EXPECT_EQ(q(0), 1.0);
}

TEST(LimitEnforcer, PositionJustBeyondTheLimitIsClamped) {
  LimitEnforcer<3> e(limits(false), kDt);
  e.reset(V3(0.9995, 0.0, -0.4999));
  V3 q, dq;
  const EnforcerReport r = e.apply(V3(1.0 + 1e-9, 0.0, -0.5 - 1e-12), q, dq);
  EXPECT_TRUE(r.position_clamped);
  EXPECT_EQ(q(0), 1.0);
  EXPECT_EQ(q(2), -0.5);
}

TEST(LimitEnforcer, VelocityExactlyAtTheLimitPasses) {
  LimitEnforcer<3> e(limits(false), kDt);
  e.reset(V3::Zero());
  V3 q, dq;
  const V3 step(2.0 * kDt, -1.0 * kDt, 4.0 * kDt);  // every joint at its limit
  const EnforcerReport r = e.apply(step, q, dq);
  EXPECT_FALSE(r.velocity_scaled);
  EXPECT_NEAR((q - step).norm(), 0.0, 1e-18);
}

TEST(LimitEnforcer, TooLongStepIsScaledAsAWholeVector) {
  LimitEnforcer<3> e(limits(false), kDt);
  e.reset(V3(0.1, 0.2, -0.1));
  V3 q, dq;
  const V3 desired_step(0.01, 0.001, -0.002);  // joint 0 at 5x its limit, the others within theirs
  const EnforcerReport r = e.apply(V3(0.1, 0.2, -0.1) + desired_step, q, dq);
  EXPECT_TRUE(r.velocity_scaled);
  EXPECT_NEAR(r.velocity_scale, 0.2, 1e-12);
  const V3 step = q - V3(0.1, 0.2, -0.1);
  // Same direction: parallel to the desired step, same sense.
  EXPECT_NEAR(step.normalized().dot(desired_step.normalized()), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(step(0)), 2.0 * kDt, 1e-15);  // the limiting joint exactly at its limit
  EXPECT_NEAR(dq(0), 2.0, 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(dq(i)), limits(false).v_max_rad_s(i) * (1 + 1e-12));
}

TEST(LimitEnforcer, VelocityJustBeyondTheLimitIsScaled) {
  LimitEnforcer<3> e(limits(false), kDt);
  e.reset(V3::Zero());
  V3 q, dq;
  const EnforcerReport r = e.apply(V3(0.0, 1.0 * kDt * (1.0 + 1e-9), 0.0), q, dq);
  EXPECT_TRUE(r.velocity_scaled);
  EXPECT_LE(std::abs(dq(1)), 1.0 * (1.0 + 1e-12));
}

TEST(LimitEnforcer, AccelerationLimitScalesTheVelocityChangeKeepingDirection) {
  LimitEnforcer<3> e(limits(true), kDt);
  e.reset(V3::Zero());
  V3 q, dq;
  const V3 desired_step(2.0 * kDt, 0.5 * kDt, 0.0);  // from rest to v = (2, 0.5, 0)
  const EnforcerReport r = e.apply(desired_step, q, dq);
  EXPECT_TRUE(r.acceleration_scaled);
  EXPECT_FALSE(r.velocity_scaled);
  // Joint 0 limits: dv = 10 rad/s^2 * 1 ms = 0.01 rad/s, a ratio of 200.
  EXPECT_NEAR(dq(0), 0.01, 1e-12);
  EXPECT_NEAR(dq(1), 0.0025, 1e-12);
  EXPECT_NEAR(dq.normalized().dot(desired_step.normalized()), 1.0, 1e-12);
  // Next tick: again at most a_max dt more.
  V3 dq_prev = dq;
  e.apply(desired_step * 2.0, q, dq);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(dq(i) - dq_prev(i)), (*limits(true).a_max_rad_s2)(i) * kDt * (1 + 1e-9));
}

TEST(LimitEnforcer, AccelerationExactlyAtTheLimitPasses) {
  LimitEnforcer<3> e(limits(true), kDt);
  e.reset(V3::Zero());
  V3 q, dq;
  const V3 step = V3(10.0, 20.0, 40.0) * kDt * kDt;  // dv = a_max dt on every joint
  const EnforcerReport r = e.apply(step, q, dq);
  EXPECT_FALSE(r.acceleration_scaled);
  EXPECT_NEAR((q - step).norm(), 0.0, 1e-18);
}

TEST(LimitEnforcer, PositionWinsOverAcceleration) {
  LimitEnforcer<3> e(limits(true), kDt);
  e.reset(V3(0.999, 0.0, 0.0));
  V3 q, dq;
  // Build up speed toward the upper limit of joint 0.
  for (int k = 0; k < 50; ++k) e.apply(V3(1.5, 0.0, 0.0), q, dq);
  for (int k = 0; k < 500; ++k) {
    e.apply(V3(1.5, 0.0, 0.0), q, dq);
    EXPECT_LE(q(0), 1.0);
  }
  EXPECT_EQ(q(0), 1.0);
}

TEST(LimitEnforcer, NonFiniteDesiredHoldsAndReports) {
  LimitEnforcer<3> e(limits(false), kDt);
  e.reset(V3(0.1, 0.1, 0.1));
  V3 q, dq;
  const EnforcerReport r = e.apply(V3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0), q, dq);
  EXPECT_TRUE(r.non_finite);
  EXPECT_EQ(q, V3(0.1, 0.1, 0.1));
  EXPECT_EQ(dq, V3::Zero());
  EXPECT_TRUE(e.apply(V3(0.1, std::numeric_limits<double>::infinity(), 0.1), q, dq).non_finite);
}

TEST(LimitEnforcer, StartOutsideTheBandMayOnlyMoveInward) {
  LimitEnforcer<3> e(limits(false), kDt);
  e.reset(V3(1.01, 0.0, 0.0));  // beyond q_max(0) = 1.0 (margin band), e.g. switched on there
  V3 q, dq;
  e.apply(V3(1.5, 0.0, 0.0), q, dq);  // outward: refused
  EXPECT_EQ(q(0), 1.01);
  e.apply(V3(0.0, 0.0, 0.0), q, dq);  // inward: at the velocity limit
  EXPECT_NEAR(q(0), 1.01 - 2.0 * kDt, 1e-15);
}

}  // namespace
}  // namespace helix::runtime
