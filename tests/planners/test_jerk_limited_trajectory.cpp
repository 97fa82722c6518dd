// The jerk-limited trajectory generator: seeded random problems on Franka's limit profiles
// (target reached, limits kept in continuous time, joints finishing together, rest-to-rest
// durations against the double-S closed form written here), each profile case by its shape,
// brakes, position limits, bad input, replanning every tick, allocation.
//
// HELIX_OTG_PROBLEMS (default 200000) sets the random problem count; HELIX_OTG_SAMPLE_EVERY
// (default 400) which of them are also sampled every 0.1 ms through at() (1: all; each sampled
// problem costs about as much as a hundred that are not).
#include "helix/planners/generator_limits.hpp"
#include "helix/planners/jerk_limited_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "allocation_counter.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "helix/planners/franka_signal_check.hpp"

namespace helix {
namespace {

using Vec7 = JointVector<7>;
using Vec1 = JointVector<1>;

constexpr double kLimitSlack = 1.0 + 1e-9;  // rounding of a profile planned exactly at a limit

struct Profile {
  OtgLimits<7> limits;
  Vec7 q_min, q_max;
};

Profile load_profile(const std::string& file) {
  const ArmModel<7> model = make_arm_model<7>(config::load_robot_model(std::string(HELIX_SOURCE_DIR) + "/config/" + file));
  Profile p;
  p.limits = generator_limits(model, file);
  p.q_min = model.q_min_rad;
  p.q_max = model.q_max_rad;
  return p;
}

long env_count(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atol(v) : fallback;
}

// Biagiotti & Melchiorri, Trajectory Planning for Automatic Machines and Robots (Springer
// 2008), sec. 3.4, the double-S profile from rest to rest over h: with Tj the jerk phases, Ta
// the acceleration part, Tv the cruise; when v_max is not reached, Ta from (3.26a) with zero
// boundary velocities; when a_max is not reached either, Tj = (h / 2j)^(1/3).
double double_s_duration(double h, double v, double a, double j) {
  h = std::abs(h);
  if (h == 0.0) return 0.0;
  double Tj = 0.0, Ta = 0.0;
  if (v * j >= a * a) {
    Tj = a / j;
    Ta = Tj + v / a;
  } else {
    Tj = std::sqrt(v / j);
    Ta = 2.0 * Tj;
  }
  const double Tv = h / v - Ta;
  if (Tv > 0.0) return 2.0 * Ta + Tv;
  Tj = a / j;
  Ta = (a * a / j + std::sqrt(std::pow(a, 4) / (j * j) + 4.0 * a * a * h / a)) / (2.0 * a);
  if (Ta < 2.0 * Tj) {
    Tj = std::cbrt(h / (2.0 * j));
    Ta = 2.0 * Tj;
  }
  return 2.0 * Ta;
}

// The extreme positions and speeds of one segment [t0, t1): velocity is quadratic, so its
// extremum lies where the acceleration crosses 0; acceleration is linear.
struct SegmentExtremes {
  double v_abs = 0.0, a_abs = 0.0, p_lo = 0.0, p_hi = 0.0;
};

SegmentExtremes extremes(const otg::JerkSegment& s, double t1) {
  const double L = t1 - s.t0;
  const auto at = [&](double tau) {
    return std::array<double, 3>{s.p + tau * s.v + tau * tau * s.a / 2.0 + tau * tau * tau * s.j / 6.0,
                                 s.v + tau * s.a + tau * tau * s.j / 2.0, s.a + tau * s.j};
  };
  const auto e0 = at(0.0), e1 = at(L);
  SegmentExtremes x;
  x.v_abs = std::max(std::abs(e0[1]), std::abs(e1[1]));
  x.a_abs = std::max(std::abs(e0[2]), std::abs(e1[2]));
  x.p_lo = std::min(e0[0], e1[0]);
  x.p_hi = std::max(e0[0], e1[0]);
  if (s.j != 0.0) {
    const double tau = -s.a / s.j;
    if (tau > 0.0 && tau < L) x.v_abs = std::max(x.v_abs, std::abs(at(tau)[1]));
  }
  // Position extrema where v = 0.
  const double A = s.j / 2.0, B = s.a, C = s.v;
  std::array<double, 2> roots{-1.0, -1.0};
  if (A != 0.0) {
    const double disc = B * B - 4.0 * A * C;
    if (disc >= 0.0) {
      roots[0] = (-B - std::sqrt(disc)) / (2.0 * A);
      roots[1] = (-B + std::sqrt(disc)) / (2.0 * A);
    }
  } else if (B != 0.0) {
    roots[0] = -C / B;
  }
  for (double tau : roots) {
    if (tau > 0.0 && tau < L) {
      x.p_lo = std::min(x.p_lo, at(tau)[0]);
      x.p_hi = std::max(x.p_hi, at(tau)[0]);
    }
  }
  return x;
}

// Everything a planned motion must satisfy. `from_brake` joints are checked only after their
// brake (the brake itself leaves the limits, by definition of a start that needs one).
template <int N>
void expect_valid_motion(const JerkLimitedTrajectory<N>& tr, const OtgState<N>& start,
                         const JointVector<N>& q_target, const JointVector<N>& dq_target, const OtgLimits<N>& l,
                         const std::string& what, bool sample) {
  const double T = tr.duration();
  ASSERT_TRUE(std::isfinite(T) && T >= 0.0) << what;
  for (int i = 0; i < N; ++i) {
    const auto segs = tr.segments(i);
    const double brake = tr.brake_duration(i);
    if (segs.empty()) {
      EXPECT_EQ(start.q(i), q_target(i)) << what << " joint " << i;
      continue;
    }
    EXPECT_EQ(segs.front().t0, 0.0) << what;
    EXPECT_EQ(segs.front().p, start.q(i)) << what;
    EXPECT_NEAR(segs.front().v, start.dq(i), 1e-12 * l.v_max(i)) << what;  // exact, or the scaled limiting joint's
    EXPECT_NEAR(segs.front().a, start.ddq(i), 1e-12 * l.a_max(i)) << what;
    for (size_t m = 0; m < segs.size(); ++m) {
      const double t1 = m + 1 < segs.size() ? segs[m + 1].t0 : T;
      ASSERT_LE(segs[m].t0, t1) << what;
      if (segs[m].t0 < brake - 1e-12) continue;
      const SegmentExtremes x = extremes(segs[m], t1);
      ASSERT_LE(std::abs(segs[m].j), l.j_max(i) * kLimitSlack) << what << " joint " << i << " segment " << m;
      ASSERT_LE(x.a_abs, l.a_max(i) * kLimitSlack) << what << " joint " << i << " segment " << m;
      ASSERT_LE(x.v_abs, l.v_max(i) * kLimitSlack) << what << " joint " << i << " segment " << m;
      // Segments join: each starts where the previous ended.
      if (m + 1 < segs.size()) {
        const otg::AxisState e = otg::state_at(segs[m], t1);
        ASSERT_NEAR(e.p, segs[m + 1].p, 1e-12) << what;
        ASSERT_NEAR(e.v, segs[m + 1].v, 1e-12) << what;
        ASSERT_NEAR(e.a, segs[m + 1].a, 1e-9) << what;
      }
    }
    // The target at the reported duration, reached by the segments themselves.
    const otg::AxisState end = otg::state_at(segs.back(), T);
    ASSERT_NEAR(end.p, q_target(i), 1e-9) << what << " joint " << i;
    ASSERT_NEAR(end.v, dq_target(i), 1e-9) << what << " joint " << i;
    ASSERT_NEAR(end.a, 0.0, 1e-6) << what << " joint " << i;
    // Finishing together: a joint that moves is still moving 0.1 ms (or a tenth of the motion)
    // before the end.
    const OtgSample<N> late = tr.at(T - std::min(1e-4, 0.1 * T));
    EXPECT_TRUE(late.dq(i) != dq_target(i) || late.ddq(i) != 0.0) << what << " joint " << i << " finished early";
  }
  const OtgSample<N> after = tr.at(T);
  for (int i = 0; i < N; ++i) {
    ASSERT_EQ(after.q(i), q_target(i)) << what;
    ASSERT_EQ(after.dq(i), dq_target(i)) << what;
    ASSERT_EQ(after.ddq(i), 0.0) << what;
  }
  if (!sample) return;
  for (double t = 0.0; t < T; t += 1e-4) {
    const OtgSample<N> x = tr.at(t);
    for (int i = 0; i < N; ++i) {
      if (t < tr.brake_duration(i)) continue;
      ASSERT_LE(std::abs(x.dq(i)), l.v_max(i) * kLimitSlack) << what << " t " << t;
      ASSERT_LE(std::abs(x.ddq(i)), l.a_max(i) * kLimitSlack) << what << " t " << t;
      ASSERT_LE(std::abs(x.jerk(i)), l.j_max(i) * kLimitSlack) << what << " t " << t;
    }
  }
}

// A state from which the limits can be kept (ramping a to 0 does not carry v past v_max).
bool can_stay_inside(double v, double a, double v_max, double a_max, double j_max) {
  return std::abs(a) <= a_max && std::abs(v) <= v_max && std::abs(v + a * std::abs(a) / (2.0 * j_max)) <= v_max;
}

TEST(JerkLimitedTrajectory, SeededRandomProblems) {
  const long problems = env_count("HELIX_OTG_PROBLEMS", 200000);
  const long sample_every = std::max(1L, env_count("HELIX_OTG_SAMPLE_EVERY", 400));
  const std::array<Profile, 2> profiles{load_profile("panda-fci.yaml"), load_profile("fr3.yaml")};
  std::mt19937_64 rng(20240612);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  JerkLimitedTrajectory<7> tr;
  long rest = 0, moving = 0, tiny = 0, large = 0, refused = 0, phase = 0;
  double worst_duration_error = 0.0;
  for (long n = 0; n < problems; ++n) {
    const Profile& p = profiles[static_cast<size_t>(n % 2)];
    const OtgLimits<7>& l = p.limits;
    const int kind = static_cast<int>((n / 2) % 4);  // 0 rest, 1 moving, 2 moves of 1e-6 rad, 3 moves of 3 rad
    OtgState<7> s;
    Vec7 target;
    for (int i = 0; i < 7; ++i) {
      const double lo = p.q_min(i), hi = p.q_max(i);
      s.q(i) = lo + (hi - lo) * unit(rng);
      target(i) = lo + (hi - lo) * unit(rng);
      if (kind == 1) {
        do {
          s.dq(i) = l.v_max(i) * (2.0 * unit(rng) - 1.0);
          s.ddq(i) = l.a_max(i) * (2.0 * unit(rng) - 1.0);
        } while (!can_stay_inside(s.dq(i), s.ddq(i), l.v_max(i), l.a_max(i), l.j_max(i)));
      } else if (kind == 2) {
        target(i) = std::clamp(s.q(i) + 1e-6 * (2.0 * unit(rng) - 1.0), lo, hi);
      } else if (kind == 3) {
        const double d = std::min(3.0, hi - lo);
        s.q(i) = unit(rng) < 0.5 ? lo + (hi - lo - d) * unit(rng) : hi - (hi - lo - d) * unit(rng);
        target(i) = s.q(i) + (s.q(i) + d <= hi ? d : -d);
      }
    }
    const std::string what = "problem " + std::to_string(n);
    const OtgStatus status = tr.plan(s, target, l, p.q_min, p.q_max);
    if (status == OtgStatus::kPositionLimitExceeded && kind == 1) {
      // Justified only if the same motion without the range really leaves it.
      ++refused;
      ASSERT_EQ(tr.plan(s, target, l), OtgStatus::kOk) << what;
      bool leaves = false;
      for (int i = 0; i < 7; ++i) {
        const auto segs = tr.segments(i);
        for (size_t m = 0; m < segs.size(); ++m) {
          const SegmentExtremes x = extremes(segs[m], m + 1 < segs.size() ? segs[m + 1].t0 : tr.duration());
          leaves = leaves || x.p_lo < p.q_min(i) || x.p_hi > p.q_max(i);
        }
      }
      ASSERT_TRUE(leaves) << what << " refused, but stays inside the range";
      continue;
    }
    ASSERT_EQ(status, OtgStatus::kOk) << what << ": " << to_string(status);
    if (tr.synchronization() == OtgSynchronization::kPhase) ++phase;
    expect_valid_motion<7>(tr, s, target, Vec7::Zero(), l, what, n % sample_every == 0);
    if (kind == 1) {
      ++moving;
      continue;
    }
    (kind == 0 ? rest : kind == 2 ? tiny : large) += 1;
    double expected = 0.0;
    for (int i = 0; i < 7; ++i) {
      expected = std::max(expected, double_s_duration(target(i) - s.q(i), l.v_max(i), l.a_max(i), l.j_max(i)));
    }
    const double rel = std::abs(tr.duration() - expected) / expected;
    worst_duration_error = std::max(worst_duration_error, rel);
    ASSERT_LE(rel, 1e-9) << what << " duration " << tr.duration() << " closed form " << expected;
  }
  std::printf("%ld problems: %ld rest-to-rest, %ld moving (%ld refused at the position limits, checked), %ld of "
              "1e-6 rad, %ld of 3 rad; %ld phase-synchronised; worst rest-to-rest duration error %.2g\n",
              problems, rest, moving + refused, refused, tiny, large, phase, worst_duration_error);
}

TEST(JerkLimitedTrajectory, TargetVelocityProblems) {
  const Profile p = load_profile("panda-fci.yaml");
  const OtgLimits<7>& l = p.limits;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  JerkLimitedTrajectory<7> tr;
  const long problems = std::max(1L, env_count("HELIX_OTG_PROBLEMS", 200000) / 20);
  for (long n = 0; n < problems; ++n) {
    OtgState<7> s;
    Vec7 target, vf;
    for (int i = 0; i < 7; ++i) {
      s.q(i) = p.q_min(i) + (p.q_max(i) - p.q_min(i)) * unit(rng);
      target(i) = p.q_min(i) + (p.q_max(i) - p.q_min(i)) * unit(rng);
      vf(i) = l.v_max(i) * (2.0 * unit(rng) - 1.0);
      if (n % 2) {
        do {
          s.dq(i) = l.v_max(i) * (2.0 * unit(rng) - 1.0);
          s.ddq(i) = l.a_max(i) * (2.0 * unit(rng) - 1.0);
        } while (!can_stay_inside(s.dq(i), s.ddq(i), l.v_max(i), l.a_max(i), l.j_max(i)));
      }
    }
    // Without the range: a joint arriving at speed may pass the range end just after the target.
    ASSERT_EQ(tr.plan(s, target, l, Vec7::Constant(-1e9), Vec7::Constant(1e9), vf), OtgStatus::kOk) << n;
    expect_valid_motion<7>(tr, s, target, vf, l, "target velocity problem " + std::to_string(n), n % 200 == 0);
    // Never shorter than a joint's own shortest motion.
    for (int i = 0; i < 7; ++i) {
      double own = 0.0;
      ASSERT_TRUE(otg::shortest_duration(s.dq(i), s.ddq(i), target(i) - s.q(i), vf(i),
                                         {l.v_max(i), l.a_max(i), l.j_max(i)}, own));
      ASSERT_GE(tr.duration(), own * (1.0 - 1e-12)) << n;
    }
  }
}

// --- Each profile case by its shape (one joint; B&M's phase durations) ---

OtgLimits<1> one_joint(double v, double a, double j) {
  OtgLimits<1> l;
  l.v_max << v;
  l.a_max << a;
  l.j_max << j;
  return l;
}

OtgState<1> at_rest(double q) {
  OtgState<1> s;
  s.q << q;
  return s;
}

void expect_phases(const JerkLimitedTrajectory<1>& tr, const std::vector<double>& starts,
                   const std::vector<double>& jerks) {
  const auto segs = tr.segments(0);
  ASSERT_EQ(segs.size(), starts.size());
  for (size_t m = 0; m < segs.size(); ++m) {
    EXPECT_NEAR(segs[m].t0, starts[m], 1e-12) << "segment " << m;
    EXPECT_EQ(segs[m].j, jerks[m]) << "segment " << m;
  }
}

TEST(JerkLimitedTrajectory, SevenPhases) {
  const double V = 1.0, A = 2.0, J = 10.0, h = 3.0;
  JerkLimitedTrajectory<1> tr;
  ASSERT_EQ(tr.plan(at_rest(0.0), Vec1::Constant(h), one_joint(V, A, J)), OtgStatus::kOk);
  const double Tj = A / J, Ta = Tj + V / A, Tv = h / V - Ta;
  EXPECT_NEAR(tr.duration(), 2.0 * Ta + Tv, 1e-12);
  expect_phases(tr, {0.0, Tj, Ta - Tj, Ta, Ta + Tv, Ta + Tv + Tj, 2.0 * Ta + Tv - Tj}, {J, 0.0, -J, 0.0, -J, 0.0, J});
  EXPECT_NEAR(tr.at(Ta + 0.5 * Tv).dq(0), V, 1e-12);  // the cruise at the limit
  EXPECT_NEAR(tr.at(0.5 * Ta).ddq(0), A, 1e-12);      // the hold at the limit
}

TEST(JerkLimitedTrajectory, NoCruise) {
  const double V = 1.0, A = 2.0, J = 10.0, h = 0.5;  // v_max not reached, a_max reached
  JerkLimitedTrajectory<1> tr;
  ASSERT_EQ(tr.plan(at_rest(0.0), Vec1::Constant(h), one_joint(V, A, J)), OtgStatus::kOk);
  const double Tj = A / J;
  const double Ta = (A * A / J + std::sqrt(std::pow(A, 4) / (J * J) + 4.0 * A * h)) / (2.0 * A);
  ASSERT_GT(Ta, 2.0 * Tj);
  EXPECT_NEAR(tr.duration(), 2.0 * Ta, 1e-12);
  // +j, hold, one descent from +a_max to -a_max, hold, +j.
  expect_phases(tr, {0.0, Tj, Ta - Tj, Ta + Tj, 2.0 * Ta - Tj}, {J, 0.0, -J, 0.0, J});
  double v_peak = 0.0;
  for (double t = 0.0; t < tr.duration(); t += 1e-4) v_peak = std::max(v_peak, tr.at(t).dq(0));
  EXPECT_LT(v_peak, V * 0.99);
}

TEST(JerkLimitedTrajectory, NoConstantAcceleration) {
  const double V = 1.0, A = 2.0, J = 10.0, h = 0.05;  // neither v_max nor a_max reached
  JerkLimitedTrajectory<1> tr;
  ASSERT_EQ(tr.plan(at_rest(0.0), Vec1::Constant(h), one_joint(V, A, J)), OtgStatus::kOk);
  const double Tj = std::cbrt(h / (2.0 * J));
  EXPECT_NEAR(tr.duration(), 4.0 * Tj, 1e-12);
  expect_phases(tr, {0.0, Tj, 3.0 * Tj}, {J, -J, J});
  EXPECT_LT(std::abs(tr.at(Tj).ddq(0)), A);
}

TEST(JerkLimitedTrajectory, VerySmallMoves) {
  const Profile p = load_profile("panda-fci.yaml");
  for (double h : {1e-6, 1e-9, 1e-12}) {
    OtgState<7> s;
    s.q << 0.1, 0.2, 0.3, -1.5, 0.0, 1.5, 0.5;
    const Vec7 target = s.q + Vec7::Constant(h);
    JerkLimitedTrajectory<7> tr;
    ASSERT_EQ(tr.plan(s, target, p.limits, p.q_min, p.q_max), OtgStatus::kOk) << h;
    double expected = 0.0;  // from the moves as stored (q + h rounds h to q's spacing)
    for (int i = 0; i < 7; ++i) expected = std::max(expected, 4.0 * std::cbrt((target(i) - s.q(i)) / (2.0 * p.limits.j_max(i))));
    EXPECT_NEAR(tr.duration(), expected, 1e-9 * expected) << h;
    EXPECT_EQ(tr.synchronization(), OtgSynchronization::kPhase) << h;
    expect_valid_motion<7>(tr, s, target, Vec7::Zero(), p.limits, "move of " + std::to_string(h), true);
  }
  // No move at all: no motion, the start is the target.
  OtgState<7> s;
  s.q << 0.1, 0.2, 0.3, -1.5, 0.0, 1.5, 0.5;
  JerkLimitedTrajectory<7> tr;
  ASSERT_EQ(tr.plan(s, s.q, p.limits), OtgStatus::kOk);
  EXPECT_EQ(tr.duration(), 0.0);
  EXPECT_EQ(tr.synchronization(), OtgSynchronization::kNone);
  EXPECT_EQ(tr.at(0.0).q, s.q);
}

TEST(JerkLimitedTrajectory, StartMovingAwayFromTheTarget) {
  const OtgLimits<1> l = one_joint(1.0, 2.0, 10.0);
  OtgState<1> s = at_rest(0.0);
  s.dq << -0.8;
  s.ddq << -1.0;
  JerkLimitedTrajectory<1> tr;
  ASSERT_EQ(tr.plan(s, Vec1::Constant(0.5), l), OtgStatus::kOk);
  EXPECT_EQ(tr.brake_duration(0), 0.0);
  double lowest = 0.0;
  for (double t = 0.0; t < tr.duration(); t += 1e-4) lowest = std::min(lowest, tr.at(t).q(0));
  EXPECT_LT(lowest, -0.1);  // it keeps going away until it has turned
  expect_valid_motion<1>(tr, s, Vec1::Constant(0.5), Vec1::Zero(), l, "moving away", true);
  // No shorter duration reaches the target: replanning a little later on the motion finds the rest.
  const double T = tr.duration();
  const OtgSample<1> mid = tr.at(0.3 * T);
  OtgState<1> s2;
  s2.q = mid.q;
  s2.dq = mid.dq;
  s2.ddq = mid.ddq;
  JerkLimitedTrajectory<1> rest;
  ASSERT_EQ(rest.plan(s2, Vec1::Constant(0.5), l), OtgStatus::kOk);
  EXPECT_NEAR(rest.duration(), 0.7 * T, 1e-9);
}

TEST(JerkLimitedTrajectory, StartAtTheVelocityLimit) {
  const OtgLimits<1> l = one_joint(1.0, 2.0, 10.0);
  OtgState<1> s = at_rest(0.0);
  s.dq << 1.0;  // exactly at the limit, no acceleration: inside, no brake
  JerkLimitedTrajectory<1> tr;
  ASSERT_EQ(tr.plan(s, Vec1::Constant(2.0), l), OtgStatus::kOk);
  EXPECT_EQ(tr.brake_duration(0), 0.0);
  expect_valid_motion<1>(tr, s, Vec1::Constant(2.0), Vec1::Zero(), l, "at the velocity limit", true);
  // Cruise on, then the shortest stop: 2 - (stop distance) at 1 rad/s, plus the stop.
  const double Tj = 2.0 / 10.0, Ta = Tj + 1.0 / 2.0;
  EXPECT_NEAR(tr.duration(), (2.0 - Ta * 0.5) / 1.0 + Ta, 1e-12);
}

// A start outside the limits brakes into them first: the violation only shrinks, and from the
// brake's end on everything is inside.
void expect_brake(double v0, double a0, double target) {
  const OtgLimits<1> l = one_joint(1.0, 2.0, 10.0);
  OtgState<1> s = at_rest(0.0);
  s.dq << v0;
  s.ddq << a0;
  JerkLimitedTrajectory<1> tr;
  ASSERT_EQ(tr.plan(s, Vec1::Constant(target), l), OtgStatus::kOk);
  const double brake = tr.brake_duration(0);
  EXPECT_GT(brake, 0.0);
  double a_over = std::max(0.0, std::abs(a0) - 2.0 + 1e-12);
  // A velocity that must still rise (a0 > 0) may peak once before it turns; bound it by the
  // velocity reached ramping a0 to 0 at full jerk.
  const double v_bound = std::max(std::abs(v0), std::abs(v0 + a0 * std::abs(a0) / 20.0)) + 1e-12;
  for (double t = 0.0; t < brake; t += 1e-5) {
    const OtgSample<1> x = tr.at(t);
    EXPECT_LE(std::abs(x.dq(0)), v_bound) << t;
    EXPECT_LE(std::abs(x.ddq(0)) - 2.0, a_over) << t;  // the acceleration excess never grows
    a_over = std::max(0.0, std::abs(x.ddq(0)) - 2.0 + 1e-12);
    EXPECT_LE(std::abs(x.jerk(0)), 10.0);
  }
  expect_valid_motion<1>(tr, s, Vec1::Constant(target), Vec1::Zero(), l, "brake", true);
}

TEST(JerkLimitedTrajectory, StartAboveTheVelocityLimitBrakes) { expect_brake(1.5, 0.0, 3.0); }
TEST(JerkLimitedTrajectory, StartAboveTheAccelerationLimitBrakes) { expect_brake(0.2, 3.0, 3.0); }
TEST(JerkLimitedTrajectory, StartThatWouldPassTheVelocityLimitBrakes) { expect_brake(0.9, 2.0, -1.0); }
TEST(JerkLimitedTrajectory, StartAboveBothLimitsBrakes) { expect_brake(-1.4, -3.5, 2.0); }

TEST(JerkLimitedTrajectory, RefusesAMotionThatLeavesTheRange) {
  const OtgLimits<1> l = one_joint(1.0, 2.0, 10.0);
  OtgState<1> s = at_rest(0.9);
  s.dq << 0.9;  // fast toward q_max = 1: it cannot stop before
  JerkLimitedTrajectory<1> tr;
  EXPECT_EQ(tr.plan(s, Vec1::Constant(0.95), l, Vec1::Constant(-1.0), Vec1::Constant(1.0)),
            OtgStatus::kPositionLimitExceeded);
  EXPECT_EQ(tr.duration(), 0.0);
  EXPECT_EQ(tr.at(0.1).q(0), 0.9);  // refused: no motion
  ASSERT_EQ(tr.plan(s, Vec1::Constant(0.95), l), OtgStatus::kOk);
  double highest = 0.0;
  for (double t = 0.0; t < tr.duration(); t += 1e-4) highest = std::max(highest, tr.at(t).q(0));
  EXPECT_GT(highest, 1.0);
  // Slower, it stops in time and is accepted.
  s.dq << 0.3;
  EXPECT_EQ(tr.plan(s, Vec1::Constant(0.95), l, Vec1::Constant(-1.0), Vec1::Constant(1.0)), OtgStatus::kOk);
}

TEST(JerkLimitedTrajectory, BadInputIsAStatus) {
  const OtgLimits<1> l = one_joint(1.0, 2.0, 10.0);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  JerkLimitedTrajectory<1> tr;
  OtgState<1> s = at_rest(0.0);
  EXPECT_EQ(tr.plan(s, Vec1::Constant(nan), l), OtgStatus::kNonFiniteInput);
  EXPECT_EQ(tr.plan(s, Vec1::Constant(inf), l), OtgStatus::kNonFiniteInput);
  s.dq << nan;
  EXPECT_EQ(tr.plan(s, Vec1::Constant(1.0), l), OtgStatus::kNonFiniteInput);
  s = at_rest(0.0);
  EXPECT_EQ(tr.plan(s, Vec1::Constant(1.0), l, Vec1::Constant(nan), Vec1::Constant(1.0)), OtgStatus::kNonFiniteInput);
  // An infinite bound is no bound (a continuous joint): the same motion as without a range.
  EXPECT_EQ(tr.plan(s, Vec1::Constant(1.0), l, Vec1::Constant(-inf), Vec1::Constant(inf)), OtgStatus::kOk);
  const double unbounded = tr.duration();
  EXPECT_EQ(tr.plan(s, Vec1::Constant(1.0), l), OtgStatus::kOk);
  EXPECT_EQ(tr.duration(), unbounded);
  for (double bad : {0.0, -1.0, nan, inf}) {
    EXPECT_EQ(tr.plan(s, Vec1::Constant(1.0), one_joint(bad, 2.0, 10.0)), OtgStatus::kInvalidLimits) << bad;
    EXPECT_EQ(tr.plan(s, Vec1::Constant(1.0), one_joint(1.0, bad, 10.0)), OtgStatus::kInvalidLimits) << bad;
    EXPECT_EQ(tr.plan(s, Vec1::Constant(1.0), one_joint(1.0, 2.0, bad)), OtgStatus::kInvalidLimits) << bad;
  }
  EXPECT_EQ(tr.plan(s, Vec1::Constant(1.5), l, Vec1::Constant(-1.0), Vec1::Constant(1.0)), OtgStatus::kTargetOutsideRange);
  EXPECT_EQ(tr.plan(s, Vec1::Constant(0.5), l, Vec1::Constant(1.0), Vec1::Constant(-1.0)), OtgStatus::kTargetOutsideRange);
  EXPECT_EQ(tr.plan(s, Vec1::Constant(0.5), l, Vec1::Constant(-1.0), Vec1::Constant(1.0), Vec1::Constant(1.5)),
            OtgStatus::kTargetVelocityOutsideLimits);
  EXPECT_STREQ(to_string(OtgStatus::kPositionLimitExceeded), "position_limit_exceeded");
  // A refusal leaves no motion: at() holds the start.
  EXPECT_EQ(tr.status(), OtgStatus::kTargetVelocityOutsideLimits);
  EXPECT_EQ(tr.duration(), 0.0);
  EXPECT_EQ(tr.at(1.0).q(0), 0.0);
}

TEST(JerkLimitedTrajectory, SamplesAtAndAfterTheEndAreTheTarget) {
  const Profile p = load_profile("fr3.yaml");
  OtgState<7> s;
  s.q << 0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.4;
  Vec7 target;
  target << -1.0, 0.7, 1.1, -0.5, 2.0, 3.9, -2.5;
  JerkLimitedTrajectory<7> tr;
  ASSERT_EQ(tr.plan(s, target, p.limits, p.q_min, p.q_max), OtgStatus::kOk);
  for (double t : {tr.duration(), tr.duration() + 1e-9, tr.duration() + 10.0}) {
    const OtgSample<7> x = tr.at(t);
    EXPECT_EQ(x.q, target);
    EXPECT_EQ(x.dq, Vec7::Zero());
    EXPECT_EQ(x.ddq, Vec7::Zero());
    EXPECT_EQ(x.jerk, Vec7::Zero());
  }
  EXPECT_EQ(tr.at(-1.0).q, s.q);
}

TEST(JerkLimitedTrajectory, PhaseSynchronisedMotionIsAStraightLine) {
  const Profile p = load_profile("panda-fci.yaml");
  OtgState<7> s;
  s.q << 0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0;
  // A2 has the lowest limits of every kind and moves twice as far as any other joint: the
  // others, scaled by at most 1/2, stay inside theirs.
  Vec7 d;
  d << 0.2, 0.6, -0.2, 0.3, 0.2, -0.2, 0.3;
  JerkLimitedTrajectory<7> tr;
  ASSERT_EQ(tr.plan(s, s.q + d, p.limits, p.q_min, p.q_max), OtgStatus::kOk);
  ASSERT_EQ(tr.synchronization(), OtgSynchronization::kPhase);
  EXPECT_EQ(tr.limiting_joint(), 1);
  for (double t = 0.0; t < tr.duration(); t += 1e-3) {
    const Vec7 step = tr.at(t).q - s.q;
    const double along = step.dot(d) / d.squaredNorm();
    EXPECT_LE((step - along * d).norm(), 1e-12) << t;
  }
  // A start moving across the line cannot be on it: every joint gets its own profile.
  s.dq << 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0;
  ASSERT_EQ(tr.plan(s, s.q + d, p.limits, p.q_min, p.q_max), OtgStatus::kOk);
  EXPECT_EQ(tr.synchronization(), OtgSynchronization::kTime);
  expect_valid_motion<7>(tr, s, s.q + d, Vec7::Zero(), p.limits, "time-synchronised", true);
}

// Replanning every tick from the last command continues the same motion: the limiting joint's
// remaining time drops by one tick each time, and the stream passes Franka's checks.
TEST(JerkLimitedTrajectory, ReplanningEveryTick) {
  const std::array<Profile, 2> profiles{load_profile("panda-fci.yaml"), load_profile("fr3.yaml")};
  const double dt = 1e-3;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 0; n < 100; ++n) {
    const Profile& p = profiles[static_cast<size_t>(n % 2)];
    OtgState<7> s;
    Vec7 target;
    for (int i = 0; i < 7; ++i) {
      s.q(i) = p.q_min(i) + 0.2 + (p.q_max(i) - p.q_min(i) - 0.4) * unit(rng);
      target(i) = p.q_min(i) + (p.q_max(i) - p.q_min(i)) * unit(rng);
      if (n % 4 >= 2) {
        do {
          s.dq(i) = 0.5 * p.limits.v_max(i) * (2.0 * unit(rng) - 1.0);
          s.ddq(i) = p.limits.a_max(i) * (2.0 * unit(rng) - 1.0);
        } while (!can_stay_inside(s.dq(i), s.ddq(i), p.limits.v_max(i), p.limits.a_max(i), p.limits.j_max(i)));
      }
    }
    FrankaSignalCheck<7> check(p.limits.v_max, p.limits.a_max, p.limits.j_max, dt);
    check.reset(s.q, s.dq, s.ddq);
    JerkLimitedTrajectory<7> tr;
    ASSERT_EQ(tr.plan(s, target, p.limits), OtgStatus::kOk) << n;
    const long ticks = static_cast<long>(std::ceil(tr.duration() / dt));
    double remaining = tr.duration();
    for (long k = 0; k < ticks; ++k) {
      const OtgSample<7> x = tr.at(dt);
      check.push(x.q);
      s.q = x.q;
      s.dq = x.dq;
      s.ddq = x.ddq;
      ASSERT_EQ(tr.plan(s, target, p.limits), OtgStatus::kOk) << n << " tick " << k;
      if (remaining > dt) {
        ASSERT_NEAR(tr.duration(), remaining - dt, 1e-9) << n << " tick " << k;
      } else {
        ASSERT_EQ(tr.duration(), 0.0);
      }
      remaining = tr.duration();
    }
    EXPECT_EQ(s.q, target) << n;
    check.end_motion();
    EXPECT_EQ(check.counts().total(), 0) << n << ": velocity " << check.counts().velocity << " acceleration "
                                         << check.counts().acceleration << " jerk " << check.counts().jerk << " end "
                                         << check.counts().end;
  }
}

TEST(JerkLimitedTrajectory, PlanAndSampleAllocateNothing) {
  const Profile p = load_profile("panda-fci.yaml");
  OtgState<7> s;
  s.q << 0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.4;
  s.dq << 0.5, -0.2, 0.1, 0.0, 0.3, -0.4, 0.2;
  Vec7 target;
  target << -1.0, 0.7, 1.1, -0.5, 2.0, 3.0, -2.5;
  JerkLimitedTrajectory<7> tr;
  double sum = 0.0;
  testing::AllocationGuard guard;
  for (int n = 0; n < 50; ++n) {
    sum += static_cast<double>(tr.plan(s, target, p.limits, p.q_min, p.q_max));
    sum += static_cast<double>(tr.plan(s, target, p.limits, p.q_min, p.q_max, Vec7::Constant(0.1)));
    for (double t = 0.0; t < tr.duration(); t += 0.01) sum += tr.at(t).q.sum();
  }
  EXPECT_EQ(guard.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace helix
