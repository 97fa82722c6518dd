// JerkBrake's synchronised brake (move_point's fallback and arrival): every joint at rest at the
// slowest one's time, inside its velocity, acceleration and jerk limits all the way, and from a
// start at zero acceleration with velocities that stay proportional (the tool tip keeps its
// tangent). The checks differentiate the sampled positions numerically, independently of the
// phases the brake is made of.
#include "controller/jerk_brake.hpp"

#include <gtest/gtest.h>

#include <random>

namespace helix::runtime {
namespace {

constexpr int kN = 7;

OtgLimits<kN> fr3_like_limits() {
  OtgLimits<kN> l;
  l.v_max << 2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26;
  l.a_max = JointVector<kN>::Constant(10.0);
  l.j_max = JointVector<kN>::Constant(5000.0);
  return l;
}

const JointVector<kN> kWide = JointVector<kN>::Constant(100.0);

// Central differences of the brake's position at t (h small against the phases).
struct Derivatives {
  JointVector<kN> v, a, j;
};
Derivatives differentiate(const JerkBrake<kN>& b, double t, double h) {
  const JointVector<kN> m2 = b.q_at(t - 2 * h), m1 = b.q_at(t - h), p0 = b.q_at(t), p1 = b.q_at(t + h),
                        p2 = b.q_at(t + 2 * h);
  Derivatives d;
  d.v = (p1 - m1) / (2 * h);
  d.a = (p1 - 2 * p0 + m1) / (h * h);
  d.j = (p2 - 2 * p1 + 2 * m1 - m2) / (2 * h * h * h);
  return d;
}

OtgState<kN> random_state(std::mt19937& rng, const OtgLimits<kN>& l, bool with_acceleration) {
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  OtgState<kN> s;
  for (int i = 0; i < kN; ++i) {
    s.q(i) = u(rng);
    s.dq(i) = u(rng) * l.v_max(i);
    s.ddq(i) = with_acceleration ? u(rng) * l.a_max(i) : 0.0;
  }
  return s;
}

TEST(JerkBrake, SynchronisedBrakeStopsEveryJointAtTheSlowestOnesTimeWithinTheLimits) {
  const OtgLimits<kN> l = fr3_like_limits();
  std::mt19937 rng(12);
  for (int n = 0; n < 300; ++n) {
    const OtgState<kN> s = random_state(rng, l, n % 2 == 1);
    JerkBrake<kN> own, synced;
    own.plan(s, l);
    synced.plan_synchronised(s, l, -kWide, kWide);
    const double T = own.duration_s();
    ASSERT_GT(T, 0.0);
    EXPECT_EQ(synced.duration_s(), T) << n;
    // At rest from T on; from a start at zero acceleration still moving shortly before T, every
    // joint (the own-time brake has most joints at rest well before). A joint that is already
    // braking harder than a stretched brake allows keeps its own, shorter, brake.
    const Derivatives end = differentiate(synced, T + 1e-3, 1e-5);
    EXPECT_LE(end.v.cwiseAbs().maxCoeff(), 1e-12) << n;
    for (int i = 0; i < kN && n % 2 == 0; ++i) {
      const double moved = std::abs(synced.q_at(T)(i) - synced.q_at(0.98 * T)(i));
      EXPECT_GT(moved, 1e-12) << "state " << n << " joint " << i << " stopped before " << T << " s";
    }
    // Inside the limits at every 0.1 ms (the jerk difference averages over 4 h across a switch).
    const double h = 1e-5;
    for (double t = 2 * h; t < T - 2 * h; t += 1e-4) {
      const Derivatives d = differentiate(synced, t, h);
      for (int i = 0; i < kN; ++i) {
        ASSERT_LE(std::abs(d.v(i)), l.v_max(i) * (1 + 1e-6)) << n << " joint " << i << " t " << t;
        ASSERT_LE(std::abs(d.a(i)), l.a_max(i) * (1 + 1e-4) + 1e-3) << n << " joint " << i << " t " << t;
        ASSERT_LE(std::abs(d.j(i)), l.j_max(i) * (1 + 1e-3) + 1.0) << n << " joint " << i << " t " << t;
      }
    }
  }
}

TEST(JerkBrake, SynchronisedBrakeFromZeroAccelerationKeepsTheVelocitiesProportional) {
  // Equal acceleration and jerk limits on every joint: the stretched brakes are the slowest
  // joint's velocity profile scaled, so v_i(t) / v_i(0) is one function of t for all joints.
  const OtgLimits<kN> l = fr3_like_limits();
  std::mt19937 rng(7);
  for (int n = 0; n < 100; ++n) {
    const OtgState<kN> s = random_state(rng, l, false);
    JerkBrake<kN> b;
    b.plan_synchronised(s, l, -kWide, kWide);
    const double T = b.duration_s();
    for (const double f : {0.2, 0.4, 0.6, 0.8}) {
      const JointVector<kN> ratio = differentiate(b, f * T, 1e-6).v.cwiseQuotient(s.dq);
      EXPECT_LE(ratio.maxCoeff() - ratio.minCoeff(), 1e-5) << "state " << n << " at " << f << " T: " << ratio.transpose();
    }
  }
}

TEST(JerkBrake, SynchronisedBrakeKeepsAJointsOwnBrakeWhereTheStretchedOneLeavesItsRange) {
  const OtgLimits<kN> l = fr3_like_limits();
  OtgState<kN> s;
  s.dq << 2.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1;  // joint 0 is the slowest to stop
  JerkBrake<kN> own, synced;
  own.plan(s, l);
  JointVector<kN> q_max = kWide;
  q_max(1) = own.end_q()(1) + 1e-6;  // joint 1's own brake just fits, a longer one does not
  synced.plan_synchronised(s, l, -kWide, q_max);
  EXPECT_EQ(synced.end_q()(1), own.end_q()(1));
  EXPECT_GT(synced.end_q()(2), own.end_q()(2));  // joint 2 is stretched: it travels further
}

}  // namespace
}  // namespace helix::runtime
