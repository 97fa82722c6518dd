// The straight line of the tool: the ends, the path sampled at 1 kHz on the segment and the
// geodesic (checked here from the rotation's axis and angle, not through the path's own
// formula), s(t) within its limits and the Cartesian ones, the duration against the double-S
// closed form written here, the speed scale, bad input, allocation.
#include "helix/planners/linear_path.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "allocation_counter.hpp"

namespace helix {
namespace {

Mat4 random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  return make_transform(q.toRotationMatrix(), Vec3(0.6 * u(rng), 0.6 * u(rng), 0.3 + 0.4 * u(rng)));
}

// Biagiotti & Melchiorri, Trajectory Planning for Automatic Machines and Robots (Springer
// 2008), sec. 3.4: the double-S motion over h from rest to rest. Cruise when v is reached;
// otherwise the acceleration part from the quadratic in Ta (a reached), or the pure jerk
// case Tj = (h / 2j)^(1/3) when a is not reached either.
double double_s(double h, double v, double a, double j) {
  const bool a_reached_at_v = v * j >= a * a;
  const double Tj = a_reached_at_v ? a / j : std::sqrt(v / j);
  const double Ta = a_reached_at_v ? Tj + v / a : 2.0 * Tj;
  if (h / v >= Ta) return Ta + h / v;  // 2 Ta + Tv with Tv = h / v - Ta
  const double Tj2 = a / j;
  const double Ta2 = 0.5 * (Tj2 + std::sqrt(Tj2 * Tj2 + 4.0 * h / a));
  if (Ta2 >= 2.0 * Tj2) return 2.0 * Ta2;
  return 4.0 * std::cbrt(h / (2.0 * j));
}

TEST(LinearPath, EndsAreTheGivenPoses) {
  std::mt19937_64 rng(11);
  LinearPath path;
  for (int n = 0; n < 1000; ++n) {
    const Mat4 T0 = random_pose(rng), T1 = random_pose(rng);
    ASSERT_EQ(path.plan(T0, T1, CartesianLimits::franka()), LinearPathStatus::kOk);
    EXPECT_LE((path.pose_at(0.0) - T0).cwiseAbs().maxCoeff(), 1e-12) << n;
    EXPECT_LE((path.pose_at(1.0) - T1).cwiseAbs().maxCoeff(), 1e-12) << n << " angle " << path.angle_rad();
    EXPECT_LE((path.pose_at(path.s_at(path.duration()).s) - T1).cwiseAbs().maxCoeff(), 1e-12) << n;
  }
}

TEST(LinearPath, SampledAtOneKilohertzOnTheLineAndTheGeodesic) {
  std::mt19937_64 rng(22);
  LinearPath path;
  double worst_line = 0.0, worst_rotation = 0.0;
  for (int n = 0; n < 50; ++n) {
    const Mat4 T0 = random_pose(rng), T1 = random_pose(rng);
    ASSERT_EQ(path.plan(T0, T1, CartesianLimits::franka(), 0.25 + 0.75 * (n % 4) / 3.0), LinearPathStatus::kOk);
    const Vec3 p0 = T0.topRightCorner<3, 1>(), p1 = T1.topRightCorner<3, 1>();
    const Mat3 R0 = T0.topLeftCorner<3, 3>();
    const Eigen::AngleAxisd total(R0.transpose() * T1.topLeftCorner<3, 3>());
    double s_prev = 0.0;
    for (double t = 0.0; t <= path.duration() + 1e-3; t += 1e-3) {
      const double s = path.s_at(t).s;
      ASSERT_GE(s, s_prev - 1e-15) << "s goes back";
      s_prev = s;
      const Mat4 T = path.pose_at(s);
      const Vec3 p = T.topRightCorner<3, 1>();
      // On the line: no component across p1 - p0, and between the ends.
      const double across = (p - p0).cross(p1 - p0).norm() / (p1 - p0).norm();
      worst_line = std::max(worst_line, across);
      ASSERT_LE(across, 1e-12);
      ASSERT_NEAR((p - p0).norm() + (p1 - p).norm(), (p1 - p0).norm(), 1e-12);
      // On the geodesic: R0^T R(s) turns about the whole motion's axis by s times its angle.
      const Eigen::AngleAxisd part(R0.transpose() * T.topLeftCorner<3, 3>());
      const Vec3 expected = s * total.angle() * total.axis();
      const double rotation_error = (part.angle() * part.axis() - expected).norm();
      worst_rotation = std::max(worst_rotation, rotation_error);
      ASSERT_LE(rotation_error, 1e-12) << "s " << s << " angle " << total.angle();
      const PathDeviation d = path.deviation(T, s);
      ASSERT_LE(d.line_m, 1e-12);
      ASSERT_LE(d.position_m, 1e-12);
      ASSERT_LE(d.rotation_rad, 1e-12);
    }
    EXPECT_EQ(s_prev, 1.0);
  }
  std::printf("worst distance from the line %.3g m, from the geodesic %.3g rad\n", worst_line, worst_rotation);
}

TEST(LinearPath, DeviationMeasuresAnOffset) {
  std::mt19937_64 rng(33);
  LinearPath path;
  const Mat4 T0 = random_pose(rng), T1 = random_pose(rng);
  ASSERT_EQ(path.plan(T0, T1, CartesianLimits::franka()), LinearPathStatus::kOk);
  const Mat4 T = path.pose_at(0.4);
  const Vec3 d = T1.topRightCorner<3, 1>() - T0.topRightCorner<3, 1>();
  const Vec3 side = d.unitOrthogonal();
  Mat4 off = T;
  off.topRightCorner<3, 1>() += 0.002 * side;
  off.topLeftCorner<3, 3>() = T.topLeftCorner<3, 3>() * Eigen::AngleAxisd(0.003, Vec3::UnitX()).toRotationMatrix();
  const PathDeviation e = path.deviation(off, 0.4);
  EXPECT_NEAR(e.line_m, 0.002, 1e-12);
  EXPECT_NEAR(e.position_m, 0.002, 1e-12);
  EXPECT_NEAR(e.rotation_rad, 0.003, 1e-12);
  // Ahead along the line: on it, but not where the path is at s.
  Mat4 ahead = T;
  ahead.topRightCorner<3, 1>() += 0.1 * d;
  const PathDeviation f = path.deviation(ahead, 0.4);
  EXPECT_LE(f.line_m, 1e-12);
  EXPECT_NEAR(f.position_m, 0.1 * d.norm(), 1e-12);
}

TEST(LinearPath, ProfileKeepsItsLimitsAndIsTheOptimum) {
  std::mt19937_64 rng(44);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const CartesianLimits c = CartesianLimits::franka();
  LinearPath path;
  int translation_bound = 0, rotation_bound = 0;
  for (int n = 0; n < 400; ++n) {
    Mat4 T0 = random_pose(rng), T1 = random_pose(rng);
    // Short and long moves: from 1 mm to a metre, rotations from 1 mrad to pi.
    const double scale = std::pow(10.0, -3.0 * u(rng));
    T1.topRightCorner<3, 1>() = T0.topRightCorner<3, 1>() + scale * (T1.topRightCorner<3, 1>() - T0.topRightCorner<3, 1>());
    const Eigen::AngleAxisd turn(Mat3(T0.topLeftCorner<3, 3>().transpose() * T1.topLeftCorner<3, 3>()));
    T1.topLeftCorner<3, 3>() = T0.topLeftCorner<3, 3>() *
                               Eigen::AngleAxisd(turn.angle() * std::pow(10.0, -3.0 * u(rng)), turn.axis()).toRotationMatrix();
    const double k = n % 2 == 0 ? 1.0 : 0.1 + 0.9 * u(rng);
    ASSERT_EQ(path.plan(T0, T1, c, k), LinearPathStatus::kOk);
    const double L = path.length_m(), theta = path.angle_rad();
    // The tighter of the two kinds, each at the limit.
    const double v = k * std::min(c.v_m_s / L, c.w_rad_s / theta);
    const double a = k * k * std::min(c.a_m_s2 / L, c.dw_rad_s2 / theta);
    const double j = k * k * k * std::min(c.j_m_s3 / L, c.ddw_rad_s3 / theta);
    (c.v_m_s / L < c.w_rad_s / theta ? translation_bound : rotation_bound) += 1;
    const double optimum = double_s(1.0, v, a, j);
    ASSERT_NEAR(path.duration(), optimum, 1e-9 * optimum) << n;
    double peak_j = 0.0;
    for (double t = 0.0; t < path.duration(); t += path.duration() / 2000.0) {
      const PathSample x = path.s_at(t);
      peak_j = std::max(peak_j, std::abs(x.s_dddot));
      ASSERT_LE(x.s_dot * L, k * c.v_m_s * (1.0 + 1e-9));
      ASSERT_LE(x.s_dot * theta, k * c.w_rad_s * (1.0 + 1e-9));
      ASSERT_LE(std::abs(x.s_ddot) * L, k * k * c.a_m_s2 * (1.0 + 1e-9));
      ASSERT_LE(std::abs(x.s_ddot) * theta, k * k * c.dw_rad_s2 * (1.0 + 1e-9));
      ASSERT_LE(std::abs(x.s_dddot) * L, k * k * k * c.j_m_s3 * (1.0 + 1e-9));
      ASSERT_LE(std::abs(x.s_dddot) * theta, k * k * k * c.ddw_rad_s3 * (1.0 + 1e-9));
    }
    // Time-optimal: the jerk limit is used.
    EXPECT_NEAR(peak_j, j, 1e-9 * j) << n;
  }
  EXPECT_GT(translation_bound, 20);
  EXPECT_GT(rotation_bound, 20);
}

TEST(LinearPath, SpeedScaleStretchesTime) {
  std::mt19937_64 rng(55);
  LinearPath full, half;
  const Mat4 T0 = random_pose(rng), T1 = random_pose(rng);
  ASSERT_EQ(full.plan(T0, T1, CartesianLimits::franka(), 1.0), LinearPathStatus::kOk);
  ASSERT_EQ(half.plan(T0, T1, CartesianLimits::franka(), 0.5), LinearPathStatus::kOk);
  EXPECT_NEAR(half.duration(), 2.0 * full.duration(), 1e-12);
  for (double f = 0.0; f <= 1.0; f += 0.05) {
    EXPECT_NEAR(half.s_at(2.0 * f * full.duration()).s, full.s_at(f * full.duration()).s, 1e-9);
  }
}

TEST(LinearPath, BadInputAndNoMotion) {
  std::mt19937_64 rng(66);
  LinearPath path;
  const Mat4 T0 = random_pose(rng), T1 = random_pose(rng);
  Mat4 skewed = T1;
  skewed(0, 0) += 0.1;
  EXPECT_EQ(path.plan(T0, skewed, CartesianLimits::franka()), LinearPathStatus::kNotRigid);
  Mat4 nan = T1;
  nan(1, 3) = std::nan("");
  EXPECT_EQ(path.plan(T0, nan, CartesianLimits::franka()), LinearPathStatus::kNonFiniteInput);
  CartesianLimits zero = CartesianLimits::franka();
  zero.dw_rad_s2 = 0.0;
  EXPECT_EQ(path.plan(T0, T1, zero), LinearPathStatus::kInvalidLimits);
  EXPECT_EQ(path.plan(T0, T1, CartesianLimits::franka(), 0.0), LinearPathStatus::kInvalidSpeedScale);
  EXPECT_EQ(path.plan(T0, T1, CartesianLimits::franka(), 1.5), LinearPathStatus::kInvalidSpeedScale);
  EXPECT_EQ(path.s_at(1.0).s, 0.0);  // a refused plan does not move
  ASSERT_EQ(path.plan(T0, T0, CartesianLimits::franka()), LinearPathStatus::kOk);
  EXPECT_EQ(path.duration(), 0.0);
  // A pure rotation: the rotation limits alone.
  Mat4 turned = T0;
  turned.topLeftCorner<3, 3>() = T0.topLeftCorner<3, 3>() * Eigen::AngleAxisd(1.0, Vec3::UnitZ()).toRotationMatrix();
  ASSERT_EQ(path.plan(T0, turned, CartesianLimits::franka()), LinearPathStatus::kOk);
  EXPECT_NEAR(path.duration(), double_s(1.0, 2.5, 25.0, 12500.0), 1e-12);
}

TEST(LinearPath, SamplingAllocatesNothing) {
  std::mt19937_64 rng(77);
  LinearPath path;
  const Mat4 T0 = random_pose(rng), T1 = random_pose(rng);
  double sum = 0.0;
  testing::AllocationGuard guard;
  sum += static_cast<double>(path.plan(T0, T1, CartesianLimits::franka()));
  for (double t = 0.0; t < path.duration(); t += 1e-3) {
    const double s = path.s_at(t).s;
    sum += path.pose_at(s)(0, 3) + path.deviation(T1, s).rotation_rad;
  }
  EXPECT_EQ(guard.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace helix
