// Franka's signal checks on commanded position streams whose backward differences are worked
// out by hand here, and on the generator's own streams (which must pass).
#include "helix/planners/franka_signal_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "helix/model/robot_model_loader.hpp"
#include "helix/planners/generator_limits.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"

namespace helix {
namespace {

using Vec1 = JointVector<1>;
using Vec7 = JointVector<7>;
constexpr double kDt = 1e-3;

// v_max 2 rad/s, a_max 10 rad/s^2, j_max as given.
FrankaSignalCheck<1> one_joint(double j_max = 5000.0) {
  return FrankaSignalCheck<1>(Vec1::Constant(2.0), Vec1::Constant(10.0), Vec1::Constant(j_max), kDt);
}

TEST(FrankaSignalCheck, AStreamAtRestPasses) {
  FrankaSignalCheck<1> c = one_joint();
  c.reset(Vec1::Constant(0.3));
  c.begin_motion();
  for (int k = 0; k < 100; ++k) c.push(Vec1::Constant(0.3));
  c.end_motion();
  EXPECT_EQ(c.counts().total(), 0);
}

// From rest, straight to 1 rad/s: tick 1 has ddq = 1 / dt = 1000 rad/s^2 and dddq = 1e6 rad/s^3,
// tick 2 ddq = 0 and dddq = -1e6; from tick 3 on everything is 0. Stopping there (velocity 1
// to 0 in one tick) breaks the end condition.
TEST(FrankaSignalCheck, AVelocityStepIsAnAccelerationAndTwoJerkViolations) {
  FrankaSignalCheck<1> c = one_joint();
  c.reset(Vec1::Zero());
  c.begin_motion();
  for (int k = 1; k <= 10; ++k) c.push(Vec1::Constant(1.0 * k * kDt));
  EXPECT_EQ(c.counts().velocity, 0);
  EXPECT_EQ(c.counts().acceleration, 1);
  EXPECT_EQ(c.counts().jerk, 2);
  EXPECT_EQ(c.counts().start, 0);
  EXPECT_NEAR(c.peaks().velocity, 0.5, 1e-9);
  EXPECT_NEAR(c.peaks().acceleration, 100.0, 1e-6);
  EXPECT_NEAR(c.peaks().jerk, 200.0, 1e-3);
  c.end_motion();
  EXPECT_EQ(c.counts().end, 1);
}

// Already moving at 2.5 rad/s (above 2): every tick is a velocity violation, nothing else; the
// motion did not begin at rest.
TEST(FrankaSignalCheck, TooFastIsAVelocityViolationEveryTick) {
  FrankaSignalCheck<1> c = one_joint();
  c.reset(Vec1::Zero(), Vec1::Constant(2.5));
  c.begin_motion();
  for (int k = 1; k <= 20; ++k) c.push(Vec1::Constant(2.5 * k * kDt));
  EXPECT_EQ(c.counts().velocity, 20);
  EXPECT_EQ(c.counts().acceleration, 0);
  EXPECT_EQ(c.counts().jerk, 0);
  EXPECT_EQ(c.counts().start, 1);
}

// The trapezoid the jerk check stops: accelerating at 10 rad/s^2 from rest, then cruising. The
// step in acceleration shows as a/(2 dt) = 5000 rad/s^3 on two ticks, at the start and at the
// switch: with j_max 4000 four jerk violations, none of the acceleration (exactly at 10).
TEST(FrankaSignalCheck, ATrapezoidBreaksTheJerkCheck) {
  FrankaSignalCheck<1> c = one_joint(4000.0);
  c.reset(Vec1::Zero());
  c.begin_motion();
  const double a = 10.0, t_switch = 0.1;
  for (int k = 1; k <= 300; ++k) {
    const double t = k * kDt;
    const double q = t <= t_switch ? 0.5 * a * t * t : 0.5 * a * t_switch * t_switch + a * t_switch * (t - t_switch);
    c.push(Vec1::Constant(q));
  }
  EXPECT_EQ(c.counts().velocity, 0);
  EXPECT_EQ(c.counts().acceleration, 0);
  EXPECT_EQ(c.counts().jerk, 4);
  EXPECT_NEAR(c.peaks().jerk, 5000.0 / 4000.0, 1e-6);
}

// A stream continuing a motion at constant acceleration from the state reset() was given: no
// jump in the backward differences.
TEST(FrankaSignalCheck, ResetTakesTheMotionsVelocityAndAcceleration) {
  FrankaSignalCheck<1> c = one_joint(1.0);  // a tight jerk limit: any mismatch would show
  const double q0 = 0.2, v0 = 1.2, a0 = -8.0;
  c.reset(Vec1::Constant(q0), Vec1::Constant(v0), Vec1::Constant(a0));
  for (int k = 1; k <= 50; ++k) {
    const double t = k * kDt;
    c.push(Vec1::Constant(q0 + v0 * t + 0.5 * a0 * t * t));
  }
  EXPECT_EQ(c.counts().total(), 0) << "jerk peak " << c.peaks().jerk;
}

// A value at its limit is inside it however small the limit: at --speed 0.01 the jerk limit is
// 0.005 rad/s^3 (the speed cubed), and the third backward difference of positions near 2.9 rad
// rounds by more than 1e-9 of it. The rounding is allowed (DifferenceRounding), nothing more:
// twice the limit is still counted.
TEST(FrankaSignalCheck, ATinyLimitReachedExactlyPassesTwiceItDoesNot) {
  for (const double times : {1.0, 2.0}) {
    const double j_max = 0.005;
    FrankaSignalCheck<1> c(Vec1::Constant(1.0), Vec1::Constant(1.0), Vec1::Constant(j_max), kDt);
    const double q0 = 2.9;
    c.reset(Vec1::Constant(q0));
    c.begin_motion();
    // Constant jerk from rest: q(t) = q0 + j t^3 / 6, for 0.2 s.
    for (int k = 1; k <= 200; ++k) {
      const double t = k * kDt;
      c.push(Vec1::Constant(q0 + times * j_max * t * t * t / 6.0));
    }
    if (times == 1.0) {
      EXPECT_EQ(c.counts().jerk, 0) << "peak " << c.peaks().jerk;
    } else {
      EXPECT_GT(c.counts().jerk, 100) << "peak " << c.peaks().jerk;
    }
  }
  const DifferenceRounding rounding(kDt);
  EXPECT_DOUBLE_EQ(rounding.of(3, 2.9), 8.0 * std::numeric_limits<double>::epsilon() * 8.0 * 2.9 / 1e-9);
  EXPECT_DOUBLE_EQ(rounding.of(0, 0.1), 8.0 * std::numeric_limits<double>::epsilon());  // |q| taken as at least 1
}

TEST(FrankaSignalCheck, ANonFiniteCommandIsAViolation) {
  FrankaSignalCheck<1> c = one_joint();
  c.reset(Vec1::Zero());
  c.push(Vec1::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(c.counts().velocity, 1);
  EXPECT_EQ(c.counts().acceleration, 1);
  EXPECT_EQ(c.counts().jerk, 1);
}

// The generator's motions at 1 kHz pass every check, start and end included, on both of
// Franka's limit profiles; the same positions with one sample shifted by a jerk's worth do not.
TEST(FrankaSignalCheck, TheGeneratorsMotionsPass) {
  for (const char* file : {"panda-fci.yaml", "fr3.yaml"}) {
    const ArmModel<7> model = make_arm_model<7>(config::load_robot_model(std::string(HELIX_SOURCE_DIR) + "/config/" + file));
    OtgLimits<7> l = generator_limits(model, file);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int n = 0; n < 200; ++n) {
      OtgState<7> s;
      Vec7 target;
      for (int i = 0; i < 7; ++i) {
        s.q(i) = model.q_min_rad(i) + (model.q_max_rad(i) - model.q_min_rad(i)) * unit(rng);
        target(i) = model.q_min_rad(i) + (model.q_max_rad(i) - model.q_min_rad(i)) * unit(rng);
      }
      JerkLimitedTrajectory<7> tr;
      ASSERT_EQ(tr.plan(s, target, l, model.q_min_rad, model.q_max_rad), OtgStatus::kOk);
      FrankaSignalCheck<7> c(l.v_max, l.a_max, l.j_max, kDt);
      c.reset(s.q);
      c.begin_motion();
      const long ticks = static_cast<long>(std::ceil(tr.duration() / kDt));
      for (long k = 1; k <= ticks; ++k) c.push(tr.at(k * kDt).q);
      c.end_motion();
      ASSERT_EQ(c.counts().total(), 0) << file << " problem " << n << ": velocity " << c.counts().velocity
                                       << " acceleration " << c.counts().acceleration << " jerk " << c.counts().jerk
                                       << " end " << c.counts().end << " peaks " << c.peaks().velocity << " "
                                       << c.peaks().acceleration << " " << c.peaks().jerk;
      EXPECT_LE(c.peaks().jerk, 1.0 + 1e-9);
      if (n == 0) {
        // One sample off by j_max dt^3 in the middle: its jerk shows on the checks.
        FrankaSignalCheck<7> broken(l.v_max, l.a_max, l.j_max, kDt);
        broken.reset(s.q);
        for (long k = 1; k <= ticks; ++k) {
          Vec7 q = tr.at(k * kDt).q;
          if (k == ticks / 2) q(0) += l.j_max(0) * kDt * kDt * kDt;
          broken.push(q);
        }
        EXPECT_GT(broken.counts().jerk, 0) << file;
      }
    }
  }
}

}  // namespace
}  // namespace helix
