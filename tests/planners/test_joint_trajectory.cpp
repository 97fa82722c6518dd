// Joint trajectories from waypoints: the interpolation against polynomials solved here
// independently, positions-only segments stretched inside the limits, seeded random timed
// trajectories accepted or refused exactly as an independent sampling through Franka's checks
// says, untimed ones timed through every waypoint with no Franka violation, bad input,
// allocation; untimed ones blended: every waypoint passed within the tolerance on the command
// ticks, faster than through every waypoint exactly.
#include "helix/planners/generator_limits.hpp"
#include "helix/planners/joint_trajectory.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "helix/model/robot_model_loader.hpp"
#include "helix/planners/franka_signal_check.hpp"
#include "helix/planners/trajectory_blend.hpp"

namespace helix {
namespace {

using Vec7 = JointVector<7>;
using Trajectory = JointTrajectory<7>;

struct Profile {
  OtgLimits<7> limits;
  Vec7 q_min, q_max;
};

Profile panda_fci() {
  const ArmModel<7> model =
      make_arm_model<7>(config::load_robot_model(std::string(HELIX_SOURCE_DIR) + "/config/panda-fci.yaml"));
  Profile p;
  p.limits = generator_limits(model, "panda-fci.yaml");
  p.q_min = model.q_min_rad;
  p.q_max = model.q_max_rad;
  return p;
}

// 256 waypoints of 7 joints do not belong on a test's stack.
std::unique_ptr<Trajectory> make_trajectory() { return std::make_unique<Trajectory>(); }

JointWaypoint<7> point(const Vec7& q, std::optional<double> t, std::optional<Vec7> dq = std::nullopt,
                       std::optional<Vec7> ddq = std::nullopt) {
  JointWaypoint<7> w;
  w.q = q;
  w.dq = dq;
  w.ddq = ddq;
  w.time_from_start_s = t;
  return w;
}

// The polynomial through the boundary conditions by solving the linear system of its
// coefficients (value, slope, curvature at both ends): independent of the closed forms.
Eigen::VectorXd solve_polynomial(double p0, double v0, double a0, double p1, double v1, double a1, double T,
                                 bool quintic) {
  const int n = quintic ? 6 : 4;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b(n);
  const auto row = [&](int r, double tau, int derivative) {
    for (int c = derivative; c < n; ++c) {
      double f = 1.0;
      for (int k = 0; k < derivative; ++k) f *= c - k;
      M(r, c) = f * std::pow(tau, c - derivative);
    }
  };
  if (quintic) {
    row(0, 0.0, 0), row(1, 0.0, 1), row(2, 0.0, 2), row(3, T, 0), row(4, T, 1), row(5, T, 2);
    b << p0, v0, a0, p1, v1, a1;
  } else {
    row(0, 0.0, 0), row(1, 0.0, 1), row(2, T, 0), row(3, T, 1);
    b << p0, v0, p1, v1;
  }
  return M.fullPivLu().solve(b);
}

double evaluate(const Eigen::VectorXd& c, double tau, int derivative) {
  double sum = 0.0;
  for (int k = derivative; k < c.size(); ++k) {
    double f = 1.0;
    for (int m = 0; m < derivative; ++m) f *= k - m;
    sum += f * c(k) * std::pow(tau, k - derivative);
  }
  return sum;
}

void check_polynomials(bool quintic) {
  const Profile p = panda_fci();
  std::mt19937_64 rng(quintic ? 5151 : 3131);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto tr = make_trajectory();
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    tr->clear();
    OtgState<7> start;
    for (int i = 0; i < 7; ++i) {
      start.q(i) = 0.5 * (p.q_min(i) + p.q_max(i)) + 0.3 * u(rng);
      start.dq(i) = 0.5 * u(rng);
      start.ddq(i) = 2.0 * u(rng);
    }
    double t = 0.0;
    const int points = 2 + trial % 6;
    for (int k = 0; k < points; ++k) {
      t += 0.2 + 0.8 * std::abs(u(rng));
      Vec7 q, dq, ddq;
      for (int i = 0; i < 7; ++i) {
        q(i) = 0.5 * (p.q_min(i) + p.q_max(i)) + 0.5 * u(rng);
        dq(i) = 0.5 * u(rng);
        ddq(i) = 2.0 * u(rng);
      }
      ASSERT_EQ(tr->push_back(point(q, t, dq, quintic ? std::optional<Vec7>(ddq) : std::nullopt)), TrajectoryStatus::kOk);
    }
    ASSERT_TRUE(tr->plan(start, p.limits, p.q_min, p.q_max).ok());
    ASSERT_EQ(tr->interpolation(), quintic ? TrajectoryInterpolation::kQuintic : TrajectoryInterpolation::kCubic);
    double t0 = 0.0;
    for (int k = 0; k < points; ++k) {
      const JointWaypoint<7>& b = tr->waypoint(k);
      const double t1 = *b.time_from_start_s;
      for (int i = 0; i < 7; ++i) {
        double p0 = start.q(i), v0 = start.dq(i), a0 = start.ddq(i);
        if (k > 0) {
          const JointWaypoint<7>& a = tr->waypoint(k - 1);
          p0 = a.q(i);
          v0 = (*a.dq)(i);
          a0 = quintic ? (*a.ddq)(i) : 0.0;
        }
        const Eigen::VectorXd c =
            solve_polynomial(p0, v0, a0, b.q(i), (*b.dq)(i), quintic ? (*b.ddq)(i) : 0.0, t1 - t0, quintic);
        for (int m = 0; m < 7; ++m) {
          const double tau = (t1 - t0) * m / 7.0 + 1e-3;
          const OtgSample<7> x = tr->at(t0 + tau);
          for (int d = 0; d < 3; ++d) {
            const double expected = evaluate(c, tau, d);
            const double got = d == 0 ? x.q(i) : d == 1 ? x.dq(i) : x.ddq(i);
            worst = std::max(worst, std::abs(got - expected));
            ASSERT_NEAR(got, expected, 1e-12 * std::max(1.0, std::abs(expected)))
                << "segment " << k << " joint " << i << " derivative " << d;
          }
        }
      }
      t0 = t1;
    }
  }
  std::printf("worst difference from the solved polynomials %.3g\n", worst);
}

TEST(JointTrajectory, QuinticSegmentsAreTheSolvedPolynomials) { check_polynomials(true); }
TEST(JointTrajectory, CubicSegmentsAreTheSolvedPolynomials) { check_polynomials(false); }

// The continuous-time extremes of constant-jerk motion sampled finely enough: every 0.1 ms.
void expect_inside_limits(const Trajectory& tr, const Profile& p, const std::string& what) {
  for (double t = 0.0; t <= tr.duration(); t += 1e-4) {
    const OtgSample<7> x = tr.at(t);
    for (int i = 0; i < 7; ++i) {
      ASSERT_LE(std::abs(x.dq(i)), p.limits.v_max(i) * (1.0 + 1e-9)) << what << " t " << t << " joint " << i;
      ASSERT_LE(std::abs(x.ddq(i)), p.limits.a_max(i) * (1.0 + 1e-9)) << what << " t " << t << " joint " << i;
      ASSERT_LE(std::abs(x.jerk(i)), p.limits.j_max(i) * (1.0 + 1e-9)) << what << " t " << t << " joint " << i;
    }
  }
}

TEST(JointTrajectory, PositionsOnlySegmentsStretchTheGeneratorsMotion) {
  const Profile p = panda_fci();
  auto tr = make_trajectory();
  OtgState<7> start;
  start.q = 0.5 * (p.q_min + p.q_max);
  start.dq.setConstant(0.3);
  start.ddq.setConstant(-1.0);
  const Vec7 a = start.q + Vec7::Constant(0.4);
  const Vec7 b = start.q - Vec7::Constant(0.2);
  // Each segment's time: twice the generator's own shortest motion.
  JerkLimitedTrajectory<7> otg;
  ASSERT_EQ(otg.plan(start, a, p.limits), OtgStatus::kOk);
  const double t1 = 2.0 * otg.duration();
  OtgState<7> at_a;
  at_a.q = a;
  ASSERT_EQ(otg.plan(at_a, b, p.limits), OtgStatus::kOk);
  const double t2 = t1 + 2.0 * otg.duration();
  tr->push_back(point(a, t1));
  tr->push_back(point(b, t2));
  const TrajectoryResult r = tr->plan(start, p.limits, p.q_min, p.q_max);
  ASSERT_TRUE(r.ok()) << to_string(r.status);
  EXPECT_EQ(tr->duration(), t2);
  // At each waypoint (to rounding) at its time, at rest; the start state continues.
  for (const auto& [t, q] : {std::pair{t1, a}, std::pair{t2, b}}) {
    const OtgSample<7> just_before = tr->at(t - 1e-9);
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(just_before.q(i), q(i), 1e-9);
      EXPECT_NEAR(just_before.dq(i), 0.0, 1e-6);
      EXPECT_NEAR(tr->at(t).q(i), q(i), 1e-9);
    }
  }
  const OtgSample<7> x0 = tr->at(1e-12);
  EXPECT_NEAR(x0.dq(0), 0.3, 1e-9);
  EXPECT_NEAR(x0.ddq(0), -1.0, 1e-6);
  expect_inside_limits(*tr, p, "stretched");
  EXPECT_TRUE(tr->check(p.limits, p.q_min, p.q_max, 0.001).ok());

  // Shorter than the generator's shortest motion: refused, naming the segment.
  tr->clear();
  tr->push_back(point(a, t1));
  tr->push_back(point(b, t1 + 0.4 * (t2 - t1)));
  const TrajectoryResult short_one = tr->plan(start, p.limits, p.q_min, p.q_max);
  EXPECT_EQ(short_one.status, TrajectoryStatus::kSegmentTooShort);
  EXPECT_EQ(short_one.segment, 1);
  EXPECT_GT(short_one.value, short_one.limit);
  // The first waypoint too soon: not reachable from the current state.
  tr->clear();
  tr->push_back(point(a, 0.4 * t1));
  EXPECT_EQ(tr->plan(start, p.limits, p.q_min, p.q_max).status, TrajectoryStatus::kFirstWaypointUnreachable);
}

// The time of the first tick at which an independent sampling (the trajectory through
// FrankaSignalCheck and the position range) fails, or -1.
double first_failure(const Trajectory& tr, const OtgState<7>& start, const Profile& p, double dt) {
  FrankaSignalCheck<7> franka(p.limits.v_max, p.limits.a_max, p.limits.j_max, dt);
  franka.reset(start.q, start.dq, start.ddq);
  const DifferenceRounding rounding(dt);  // a waypoint on the range's end is inside it
  const long ticks = std::lround(std::ceil(tr.duration() / dt - 1e-9));
  for (long m = 1; m <= ticks; ++m) {
    const Vec7 q = tr.at(m * dt).q;
    franka.push(q);
    bool outside = false;
    for (int i = 0; i < 7; ++i) {
      outside = outside || q(i) < p.q_min(i) - rounding.of(0, q(i)) || q(i) > p.q_max(i) + rounding.of(0, q(i));
    }
    if (outside || franka.counts().total() > 0) return m * dt;
  }
  franka.end_motion();
  return franka.counts().total() > 0 ? (ticks + 1) * dt : -1.0;
}

TEST(JointTrajectory, SeededRandomTimedTrajectoriesAcceptedOrRefusedAsTheLimitsSay) {
  const Profile p = panda_fci();
  constexpr double dt = 0.001;
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto tr = make_trajectory();
  int accepted = 0, refused = 0;
  std::array<int, 3> by_kind{};
  for (int trial = 0; trial < 300; ++trial) {
    tr->clear();
    const int kind = trial % 3;  // 0 quintic, 1 cubic, 2 positions only
    OtgState<7> start;
    start.q = 0.5 * (p.q_min + p.q_max);
    // Slow smooth waypoints (mostly fine) or fast ones near the limits (often not).
    const double pace = std::abs(u(rng)) < 0.5 ? 0.3 : 3.0;
    double t = 0.0;
    Vec7 q = start.q;
    const int points = 1 + trial % 5;
    for (int k = 0; k < points; ++k) {
      const double T = 0.3 + 0.5 * std::abs(u(rng));
      t += T;
      Vec7 dq, ddq;
      for (int i = 0; i < 7; ++i) {
        q(i) = std::clamp(q(i) + pace * T * 0.5 * u(rng), p.q_min(i), p.q_max(i));
        dq(i) = k + 1 == points ? 0.0 : pace * 0.2 * u(rng);
        ddq(i) = k + 1 == points ? 0.0 : pace * u(rng);
      }
      tr->push_back(point(q, t, kind < 2 ? std::optional<Vec7>(dq) : std::nullopt,
                          kind == 0 ? std::optional<Vec7>(ddq) : std::nullopt));
    }
    const std::string what = "trial " + std::to_string(trial);
    TrajectoryResult r = tr->plan(start, p.limits, p.q_min, p.q_max);
    if (r.status == TrajectoryStatus::kSegmentTooShort || r.status == TrajectoryStatus::kFirstWaypointUnreachable) {
      ASSERT_EQ(kind, 2) << what;
      ++refused;
      continue;
    }
    ASSERT_TRUE(r.ok()) << what << " " << to_string(r.status);
    r = tr->check(p.limits, p.q_min, p.q_max, dt);
    const double failure = first_failure(*tr, start, p, dt);
    if (failure < 0.0) {
      EXPECT_TRUE(r.ok()) << what << " refused (" << to_string(r.status) << " segment " << r.segment << " joint "
                          << r.joint << " t " << r.t_s << ") but within the limits";
      ++accepted;
      ++by_kind[static_cast<size_t>(kind)];
    } else {
      ASSERT_FALSE(r.ok()) << what << " accepted, but fails at t " << failure;
      const double last_tick = std::ceil(tr->duration() / dt - 1e-9) * dt;
      if (failure > last_tick + 0.5 * dt) {
        EXPECT_EQ(r.status, TrajectoryStatus::kEndNotAtRest) << what;
      } else {
        EXPECT_NEAR(r.t_s, failure, 1e-9) << what;
      }
      ASSERT_GE(r.joint, 0) << what;
      // The segment named is the one the failing tick lies in (or the last, past the end).
      int segment = 0;
      while (segment + 1 < tr->size() && *tr->waypoint(segment).time_from_start_s < r.t_s - 1e-12) ++segment;
      EXPECT_EQ(r.segment, segment) << what;
      ++refused;
    }
  }
  std::printf("accepted %d (quintic %d, cubic %d, positions only %d), refused %d\n", accepted, by_kind[0],
              by_kind[1], by_kind[2], refused);
  EXPECT_GE(accepted, 30);
  EXPECT_GE(refused, 30);
  for (int n : by_kind) EXPECT_GE(n, 5);
}

TEST(JointTrajectory, CheckNamesTheSegmentAndJoint) {
  const Profile p = panda_fci();
  auto tr = make_trajectory();
  OtgState<7> start;
  start.q = 0.5 * (p.q_min + p.q_max);
  Vec7 q1 = start.q, q2 = start.q;
  q1(2) += 0.1;
  q2(2) += 0.2;
  q2(5) += 1.5;  // joint 6 by 1.5 rad in 0.5 s on a cubic: above its velocity limit
  tr->push_back(point(q1, 1.0, Vec7::Zero()));
  tr->push_back(point(q2, 1.5, Vec7::Zero()));
  ASSERT_TRUE(tr->plan(start, p.limits, p.q_min, p.q_max).ok());
  const TrajectoryResult r = tr->check(p.limits, p.q_min, p.q_max, 0.001);
  EXPECT_EQ(r.segment, 1);
  EXPECT_EQ(r.joint, 5);
  EXPECT_NE(r.status, TrajectoryStatus::kOk);
}

// A value at its limit is inside it. At --speed 0.01 the jerk limit is 0.005 rad/s^3, and the
// backward differences' rounding alone once exceeded 1e-9 of it (config/wave.csv, and any
// one-row file, refused at every speed from 0.001 to 0.02); a waypoint on the range's end was
// refused by the sampled path at -1.9e-14 against 0.
TEST(JointTrajectory, LimitsReachedExactlyAreInsideAtEverySpeed) {
  const ArmModel<7> model =
      make_arm_model<7>(config::load_robot_model(std::string(HELIX_SOURCE_DIR) + "/config/panda.yaml"));
  const OtgLimits<7> full = generator_limits(model, "panda.yaml");
  OtgState<7> start;
  start.q << 0, 0, 0, -1.5707963267948966, 0, 1.5707963267948966, 0.7853981633974483;
  const std::vector<Vec7> wave = {
      (Vec7() << 0.2, -0.2, 0.1, -1.8, 0, 1.6, 0.3).finished(),
      (Vec7() << -0.2, 0.1, -0.1, -1.4, 0, 1.8, 0.6).finished(),
      start.q,
  };
  auto tr = make_trajectory();
  for (const double speed : {0.001, 0.005, 0.01, 0.02, 1.0}) {
    const OtgLimits<7> limits{full.v_max * speed, full.a_max * (speed * speed), full.j_max * (speed * speed * speed)};
    for (const size_t rows : {size_t{1}, wave.size()}) {
      tr->clear();
      for (size_t k = 0; k < rows; ++k) ASSERT_EQ(tr->push_back(point(wave[k], std::nullopt)), TrajectoryStatus::kOk);
      const std::string what = "speed " + std::to_string(speed) + ", " + std::to_string(rows) + " rows";
      ASSERT_TRUE(tr->plan(start, limits, model.q_min_rad, model.q_max_rad).ok()) << what;
      const TrajectoryResult r = tr->check(limits, model.q_min_rad, model.q_max_rad, 0.001);
      EXPECT_TRUE(r.ok()) << what << ": " << to_string(r.status) << " segment " << r.segment << " joint " << r.joint
                          << " (" << r.value << " against " << r.limit << ")";
    }
  }
  // A waypoint on the end of joint 6's range, as validation allows it.
  Vec7 at_end = start.q;
  at_end(5) = model.q_min_rad(5);
  tr->clear();
  ASSERT_EQ(tr->push_back(point(at_end, std::nullopt)), TrajectoryStatus::kOk);
  ASSERT_EQ(tr->push_back(point(start.q, std::nullopt)), TrajectoryStatus::kOk);
  ASSERT_TRUE(tr->plan(start, full, model.q_min_rad, model.q_max_rad).ok());
  const TrajectoryResult r = tr->check(full, model.q_min_rad, model.q_max_rad, 0.001);
  EXPECT_TRUE(r.ok()) << to_string(r.status) << " joint " << r.joint << " (" << r.value << " against " << r.limit << ")";
}

TEST(JointTrajectory, UntimedPassesEveryWaypointWithoutFrankaViolations) {
  const Profile p = panda_fci();
  constexpr double dt = 0.001;
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto tr = make_trajectory();
  int with_speed = 0;
  for (int trial = 0; trial < 40; ++trial) {
    tr->clear();
    OtgState<7> start;
    for (int i = 0; i < 7; ++i) start.q(i) = p.q_min(i) + (p.q_max(i) - p.q_min(i)) * (0.2 + 0.6 * u(rng));
    // Every other trajectory replaces a running motion: it starts moving.
    const bool moving = trial % 2 == 1;
    if (moving) {
      for (int i = 0; i < 7; ++i) {
        start.dq(i) = 0.3 * p.limits.v_max(i) * (2.0 * u(rng) - 1.0);
        start.ddq(i) = 0.3 * p.limits.a_max(i) * (2.0 * u(rng) - 1.0);
      }
    }
    const int points = trial == 0 ? 256 : 2 + trial % 12;
    Vec7 q = start.q;
    // A drifting walk: consecutive steps often share a direction (the waypoints are passed
    // moving) and sometimes turn around.
    Vec7 drift;
    for (int i = 0; i < 7; ++i) drift(i) = 0.2 * (u(rng) - 0.5);
    for (int k = 0; k < points; ++k) {
      for (int i = 0; i < 7; ++i) {
        const double lo = p.q_min(i) + 0.05, hi = p.q_max(i) - 0.05;
        q(i) = std::clamp(q(i) + drift(i) + 0.1 * (u(rng) - 0.5), lo, hi);
      }
      ASSERT_EQ(tr->push_back(point(q, std::nullopt)), TrajectoryStatus::kOk);
    }
    const std::string what = "trial " + std::to_string(trial);
    const TrajectoryResult r = tr->plan(start, p.limits, p.q_min, p.q_max);
    ASSERT_TRUE(r.ok()) << what << " " << to_string(r.status) << " segment " << r.segment;
    ASSERT_GT(tr->duration(), 0.0) << what;
    const OtgSample<7> first = tr->at(1e-12);
    for (int i = 0; i < 7; ++i) {
      ASSERT_NEAR(first.dq(i), start.dq(i), 1e-9) << what << " does not continue the start";
      ASSERT_NEAR(first.ddq(i), start.ddq(i), 1e-6) << what << " does not continue the start";
    }
    for (int k = 0; k < points; ++k) {
      const Vec7 x = tr->at(tr->waypoint_time(k)).q;
      const Vec7 before = tr->at(std::nextafter(tr->waypoint_time(k), 0.0)).q;
      for (int i = 0; i < 7; ++i) {
        ASSERT_NEAR(x(i), tr->waypoint(k).q(i), 1e-9) << what << " waypoint " << k;
        ASSERT_NEAR(before(i), tr->waypoint(k).q(i), 1e-9) << what << " waypoint " << k;
      }
      if (k + 1 < points && !tr->waypoint_velocity(k).isZero()) ++with_speed;
    }
    FrankaSignalCheck<7> franka(p.limits.v_max, p.limits.a_max, p.limits.j_max, dt);
    franka.reset(start.q, start.dq, start.ddq);
    if (!moving) franka.begin_motion();
    const long ticks = std::lround(std::ceil(tr->duration() / dt));
    for (long m = 1; m <= ticks; ++m) franka.push(tr->at(m * dt).q);
    franka.end_motion();
    const auto& c = franka.counts();
    const TrajectoryResult checked = tr->check(p.limits, p.q_min, p.q_max, dt);
    ASSERT_EQ(c.total(), 0) << what << ": velocity " << c.velocity << " acceleration " << c.acceleration << " jerk "
                            << c.jerk << " end " << c.end << "; check: " << to_string(checked.status) << " segment "
                            << checked.segment << " joint " << checked.joint << " t " << checked.t_s << " value "
                            << checked.value << " limit " << checked.limit;
    EXPECT_TRUE(tr->check(p.limits, p.q_min, p.q_max, dt).ok()) << what;
    if (trial < 3) expect_inside_limits(*tr, p, what);
  }
  // The heuristic passes waypoints moving, not only at rest.
  EXPECT_GT(with_speed, 40);
}

TEST(JointTrajectory, UntimedIsFasterThanStoppingAtEveryWaypoint) {
  const Profile p = panda_fci();
  auto tr = make_trajectory();
  OtgState<7> start;
  start.q = 0.5 * (p.q_min + p.q_max);
  Vec7 q = start.q;
  double stop_and_go = 0.0;
  JerkLimitedTrajectory<7> otg;
  for (int k = 0; k < 10; ++k) {
    OtgState<7> from;
    from.q = q;
    q += Vec7::Constant(0.05);
    ASSERT_EQ(otg.plan(from, q, p.limits), OtgStatus::kOk);
    stop_and_go += otg.duration();
    tr->push_back(point(q, std::nullopt));
  }
  ASSERT_TRUE(tr->plan(start, p.limits, p.q_min, p.q_max).ok());
  std::printf("untimed %.4f s, stopping at every waypoint %.4f s\n", tr->duration(), stop_and_go);
  EXPECT_LT(tr->duration(), 0.8 * stop_and_go);
}

TEST(JointTrajectory, BadInput) {
  const Profile p = panda_fci();
  auto tr = make_trajectory();
  OtgState<7> start;
  start.q = 0.5 * (p.q_min + p.q_max);
  EXPECT_EQ(tr->plan(start, p.limits, p.q_min, p.q_max).status, TrajectoryStatus::kEmpty);
  const Vec7 q = start.q + Vec7::Constant(0.1);
  tr->push_back(point(q, 1.0));
  tr->push_back(point(q, std::nullopt));
  TrajectoryResult r = tr->plan(start, p.limits, p.q_min, p.q_max);
  EXPECT_EQ(r.status, TrajectoryStatus::kInconsistentWaypoints);
  EXPECT_EQ(r.segment, 1);
  tr->clear();
  tr->push_back(point(q, 1.0));
  tr->push_back(point(q, 1.0));
  r = tr->plan(start, p.limits, p.q_min, p.q_max);
  EXPECT_EQ(r.status, TrajectoryStatus::kNonIncreasingTime);
  EXPECT_EQ(r.segment, 1);
  tr->clear();
  Vec7 outside = q;
  outside(3) = p.q_max(3) + 0.01;
  tr->push_back(point(q, 1.0));
  tr->push_back(point(outside, 2.0));
  r = tr->plan(start, p.limits, p.q_min, p.q_max);
  EXPECT_EQ(r.status, TrajectoryStatus::kWaypointOutsideRange);
  EXPECT_EQ(r.segment, 1);
  EXPECT_EQ(r.joint, 3);
  tr->clear();
  tr->push_back(point(q, 0.0));  // at time 0, but not where the arm is
  r = tr->plan(start, p.limits, p.q_min, p.q_max);
  EXPECT_EQ(r.status, TrajectoryStatus::kFirstWaypointUnreachable);
  tr->clear();
  Vec7 nan = q;
  nan(1) = std::nan("");
  tr->push_back(point(nan, 1.0));
  EXPECT_EQ(tr->plan(start, p.limits, p.q_min, p.q_max).status, TrajectoryStatus::kNonFiniteInput);
  EXPECT_EQ(tr->check(p.limits, p.q_min, p.q_max, 0.001).status, TrajectoryStatus::kNotPlanned);
  tr->clear();
  tr->push_back(point(q, 1e300));
  ASSERT_TRUE(tr->plan(start, p.limits, p.q_min, p.q_max).ok());
  EXPECT_EQ(tr->check(p.limits, p.q_min, p.q_max, 0.001).status, TrajectoryStatus::kTooLong);
  tr->clear();
  for (int k = 0; k < Trajectory::kMaxPoints; ++k) ASSERT_EQ(tr->push_back(point(q, 1.0 + k)), TrajectoryStatus::kOk);
  EXPECT_EQ(tr->push_back(point(q, 1000.0)), TrajectoryStatus::kTooManyWaypoints);
}

TEST(JointTrajectory, SamplingAllocatesNothing) {
  const Profile p = panda_fci();
  auto timed = make_trajectory();
  auto untimed = make_trajectory();
  OtgState<7> start;
  start.q = 0.5 * (p.q_min + p.q_max);
  for (int k = 1; k <= 20; ++k) {
    const Vec7 q = start.q + Vec7::Constant(0.02 * std::sin(k));
    timed->push_back(point(q, 0.5 * k, Vec7::Zero(), Vec7::Zero()));
    untimed->push_back(point(q, std::nullopt));
  }
  double sum = 0.0;
  testing::AllocationGuard guard;
  for (auto* tr : {timed.get(), untimed.get()}) {
    sum += tr->plan(start, p.limits, p.q_min, p.q_max).ok() ? 1.0 : 0.0;
    sum += tr->check(p.limits, p.q_min, p.q_max, 0.001).ok() ? 1.0 : 0.0;
    for (double t = 0.0; t < tr->duration(); t += 0.001) sum += tr->at(t).q.sum();
  }
  EXPECT_EQ(guard.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

// The largest joint's distance from w to the nearest command-tick sample of the whole
// trajectory: measured here over every tick, independently of plan_blended's windows.
double nearest_tick_distance(const Trajectory& tr, const Vec7& w, double dt) {
  double nearest = INFINITY;
  const long ticks = std::lround(std::ceil(tr.duration() / dt));
  for (long m = 0; m <= ticks; ++m) {
    nearest = std::min(nearest, (tr.at(std::min(m * dt, tr.duration())).q - w).cwiseAbs().maxCoeff());
  }
  return nearest;
}

struct BlendCase {
  std::array<JointWaypoint<7>, 256> waypoints{};
  int count = 0;
  OtgState<7> start;
};

// A dense sampled path: 200 waypoints about 0.01 rad apart on a smooth closed curve.
std::unique_ptr<BlendCase> dense_curve(const Profile& p) {
  auto c = std::make_unique<BlendCase>();
  c->start.q = 0.5 * (p.q_min + p.q_max);
  c->count = 200;
  for (int k = 0; k < c->count; ++k) {
    const double s = 2.0 * M_PI * (k + 1) / c->count;
    Vec7 q = c->start.q;
    for (int i = 0; i < 7; ++i) q(i) += 0.3 * std::sin(s + 0.7 * i) - 0.3 * std::sin(0.7 * i);
    c->waypoints[static_cast<size_t>(k)] = point(q, std::nullopt);
  }
  return c;
}

TEST(TrajectoryBlend, DensePathPassesEveryWaypointWithinTheToleranceAndFaster) {
  const Profile p = panda_fci();
  constexpr double dt = 0.001;
  const auto c = dense_curve(p);
  auto exact = make_trajectory();
  BlendReport none;
  ASSERT_TRUE(plan_blended(c->waypoints.data(), c->count, 0.0, c->start, p.limits, p.q_min, p.q_max, dt, *exact, none).ok());
  EXPECT_EQ(none.blended, 0);
  EXPECT_EQ(exact->size(), c->count);
  for (const double tolerance : {0.001, 0.005, 0.02}) {
    const std::string what = "tolerance " + std::to_string(tolerance);
    auto blended = make_trajectory();
    BlendReport report;
    const TrajectoryResult r =
        plan_blended(c->waypoints.data(), c->count, tolerance, c->start, p.limits, p.q_min, p.q_max, dt, *blended, report);
    ASSERT_TRUE(r.ok()) << what << " " << to_string(r.status);
    EXPECT_TRUE(blended->check(p.limits, p.q_min, p.q_max, dt).ok()) << what;
    EXPECT_EQ(blended->size() + report.blended, c->count) << what;
    EXPECT_GT(report.blended, c->count / 2) << what;
    EXPECT_LE(report.max_distance, tolerance) << what;
    double worst = 0.0;
    for (int k = 0; k < c->count; ++k) {
      worst = std::max(worst, nearest_tick_distance(*blended, c->waypoints[static_cast<size_t>(k)].q, dt));
    }
    EXPECT_LE(worst, tolerance) << what;
    EXPECT_NEAR(worst, report.max_distance, 1e-12) << what << ": the report is what was measured";
    const Vec7 end = blended->at(blended->duration()).q;
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(end(i), c->waypoints[199].q(i), 1e-9) << what << " ends exactly";
    std::printf("%s: %d of %d blended (nearest within %.4g rad), %d plans, %.4f s against %.4f s exactly\n",
                what.c_str(), report.blended, c->count, worst, report.rounds, blended->duration(), exact->duration());
    EXPECT_LT(blended->duration(), 0.8 * exact->duration()) << what;
  }
}

TEST(TrajectoryBlend, SeededRandomWalksStayWithinToleranceAndFrankasChecks) {
  const Profile p = panda_fci();
  constexpr double dt = 0.001;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto c = std::make_unique<BlendCase>();
  auto tr = make_trajectory();
  int blended_total = 0, slower = 0;
  for (int trial = 0; trial < 30; ++trial) {
    c->start = OtgState<7>{};
    for (int i = 0; i < 7; ++i) c->start.q(i) = p.q_min(i) + (p.q_max(i) - p.q_min(i)) * (0.3 + 0.4 * u(rng));
    c->count = 5 + trial * 5;
    Vec7 q = c->start.q, drift;
    for (int i = 0; i < 7; ++i) drift(i) = 0.04 * (u(rng) - 0.5);
    for (int k = 0; k < c->count; ++k) {
      for (int i = 0; i < 7; ++i) {
        q(i) = std::clamp(q(i) + drift(i) + 0.02 * (u(rng) - 0.5), p.q_min(i) + 0.05, p.q_max(i) - 0.05);
      }
      c->waypoints[static_cast<size_t>(k)] = point(q, std::nullopt);
    }
    const double tolerance = std::array{0.002, 0.01, 0.05}[static_cast<size_t>(trial % 3)];
    const std::string what = "trial " + std::to_string(trial) + " tolerance " + std::to_string(tolerance);
    BlendReport report;
    const TrajectoryResult r =
        plan_blended(c->waypoints.data(), c->count, tolerance, c->start, p.limits, p.q_min, p.q_max, dt, *tr, report);
    ASSERT_TRUE(r.ok()) << what << " " << to_string(r.status);
    ASSERT_TRUE(tr->check(p.limits, p.q_min, p.q_max, dt).ok()) << what;
    FrankaSignalCheck<7> franka(p.limits.v_max, p.limits.a_max, p.limits.j_max, dt);
    franka.reset(c->start.q, c->start.dq, c->start.ddq);
    franka.begin_motion();
    const long ticks = std::lround(std::ceil(tr->duration() / dt));
    for (long m = 1; m <= ticks; ++m) franka.push(tr->at(m * dt).q);
    franka.end_motion();
    EXPECT_EQ(franka.counts().total(), 0) << what;
    for (int k = 0; k < c->count; ++k) {
      ASSERT_LE(nearest_tick_distance(*tr, c->waypoints[static_cast<size_t>(k)].q, dt), tolerance)
          << what << " waypoint " << k;
    }
    blended_total += report.blended;
    const double blended_duration = tr->duration();
    BlendReport none;
    ASSERT_TRUE(plan_blended(c->waypoints.data(), c->count, 0.0, c->start, p.limits, p.q_min, p.q_max, dt, *tr, none).ok());
    if (blended_duration > tr->duration()) ++slower;
  }
  std::printf("%d waypoints blended in 30 walks; %d walks slower blended than exact\n", blended_total, slower);
  EXPECT_GT(blended_total, 100);
  EXPECT_EQ(slower, 0);
}

}  // namespace
}  // namespace helix
