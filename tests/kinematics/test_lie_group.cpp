#include "helix/kinematics/lie_group.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>
#include <random>

namespace helix {
namespace {

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

// Reference rotation built without exp3: Eigen's AngleAxis.
Mat3 angle_axis(const Vec3& axis, double theta) { return Eigen::AngleAxisd(theta, axis).toRotationMatrix(); }

TEST(LieGroup, SkewIsCrossProduct) {
  const Vec3 a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_TRUE((skew(a) * b).isApprox(a.cross(b), 1e-15));
  EXPECT_TRUE(unskew(skew(a)).isApprox(a, 0.0));
}

TEST(LieGroup, Exp3MatchesAngleAxisOverAllAngles) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 w = random_unit(rng);
    const double theta = angle(rng);
    EXPECT_LT((exp3(w * theta) - angle_axis(w, theta)).cwiseAbs().maxCoeff(), 1e-15 * 4) << theta;
  }
}

// exp/log round trips in three regimes: generic angles, within 1e-6 of pi, and below 1e-9.
void expect_round_trip(const Vec3& w, double theta, double tolerance) {
  const Vec3 wt = w * theta;
  const Mat3 R = angle_axis(w, theta);
  const Vec3 back = log3(R);
  ASSERT_TRUE(back.allFinite()) << theta;
  // Near pi, +axis*pi and -axis*pi are the same rotation: compare rotations, and the angle.
  EXPECT_NEAR(back.norm(), theta, tolerance) << theta;
  EXPECT_LT((exp3(back) - R).cwiseAbs().maxCoeff(), tolerance) << theta;
  if (theta < std::numbers::pi - 1e-3) {
    EXPECT_LT((back - wt).cwiseAbs().maxCoeff(), tolerance) << theta;
  }
}

TEST(LieGroup, Log3RoundTripGeneric) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> angle(1e-9, std::numbers::pi - 1e-6);
  for (int i = 0; i < 10000; ++i) expect_round_trip(random_unit(rng), angle(rng), 1e-12);
}

TEST(LieGroup, Log3RoundTripNearPi) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> offset(0.0, 1e-6);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 w = random_unit(rng);
    const double theta = std::numbers::pi - offset(rng);
    expect_round_trip(w, theta, 1e-10);
    // The sign of the axis is recovered whenever the rotation is not exactly pi.
    const Vec3 back = log3(angle_axis(w, theta));
    if (std::numbers::pi - theta > 1e-8) {
      EXPECT_GT(back.normalized().dot(w), 0.999999) << theta;
    }
  }
  // Exactly pi about a coordinate axis and about a skew axis.
  for (const Vec3& w : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1).normalized()}) {
    expect_round_trip(w, std::numbers::pi, 1e-12);
  }
}

TEST(LieGroup, Log3RoundTripTinyAngles) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> exponent(-16.0, -9.0);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 w = random_unit(rng);
    const double theta = std::pow(10.0, exponent(rng));
    const Vec3 back = log3(exp3(w * theta));
    // Relative accuracy, not just absolute: the tiny angle itself must come back.
    EXPECT_LT((back - w * theta).norm(), 1e-9 * theta + 1e-300) << theta;
  }
  EXPECT_EQ(log3(Mat3::Identity()), Vec3::Zero());
}

TEST(LieGroup, Exp6Log6RoundTrip) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi - 1e-6);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  for (int i = 0; i < 10000; ++i) {
    Twist xi;
    const double theta = i % 10 == 0 ? 1e-10 * (i + 1) : angle(rng);
    xi << random_unit(rng) * theta, coord(rng), coord(rng), coord(rng);
    const Mat4 T = exp6(xi);
    ASSERT_TRUE(is_rigid_transform(T, 1e-12));
    EXPECT_LT((log6(T) - xi).cwiseAbs().maxCoeff(), 1e-11) << theta;
  }
  // Pure translation (prismatic motion).
  Twist pure;
  pure << 0, 0, 0, 0.1, -0.2, 0.3;
  const Vec3 p = exp6(pure).topRightCorner<3, 1>();
  EXPECT_TRUE(p.isApprox(pure.tail<3>(), 1e-15));
  EXPECT_TRUE(log6(exp6(pure)).isApprox(pure, 1e-15));
}

TEST(LieGroup, AdjointIsConjugation) {
  // exp([Ad_T xi]) = T exp([xi]) T^-1
  std::mt19937_64 rng(6);
  for (int i = 0; i < 1000; ++i) {
    Twist a, b;
    a << random_unit(rng) * 1.3, 0.2, -0.5, 0.9;
    b << random_unit(rng) * 0.7, -0.4, 0.1, 0.3;
    const Mat4 T = exp6(a);
    const Mat4 lhs = exp6(adjoint(T) * b);
    const Mat4 rhs = compose(compose(T, exp6(b)), inverse_transform(T));
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_TRUE(adjoint_apply(T, b).isApprox(adjoint(T) * b, 1e-14));
    const Mat6 Ad_inv = adjoint(inverse_transform(T));
    EXPECT_TRUE((Ad_inv * adjoint(T)).isApprox(Mat6::Identity(), 1e-12));
  }
}

TEST(LieGroup, RigidTransformCheck) {
  EXPECT_TRUE(is_rigid_transform(Mat4::Identity()));
  Mat4 T = Mat4::Identity();
  T(0, 0) = 1.01;
  EXPECT_FALSE(is_rigid_transform(T));
  T = Mat4::Identity();
  T(2, 2) = -1.0;  // reflection
  EXPECT_FALSE(is_rigid_transform(T));
  T = Mat4::Identity();
  T(3, 0) = 0.5;
  EXPECT_FALSE(is_rigid_transform(T));
  T = Mat4::Identity();
  T(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(is_rigid_transform(T));
}

}  // namespace
}  // namespace helix
