// Point-set registration: the three methods of the seed's 2.1.1 against each other and Eigen::umeyama.
#include "helix/calibration/registration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

namespace helix::calibration {
namespace {

constexpr RegistrationMethod kMethods[] = {RegistrationMethod::kSvd, RegistrationMethod::kQuaternion,
                                           RegistrationMethod::kEigen};

Mat4 random_motion(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> angle(0.0, 3.1);  // up to nearly pi
  const Vec3 axis = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
  return make_transform(exp3(angle(rng) * axis), Vec3(normal(rng), normal(rng), normal(rng)) * 100.0);
}

Points random_points(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  Points P(3, n);
  for (int i = 0; i < n; ++i) P.col(i) = Vec3(u(rng), u(rng), u(rng));
  return P;
}

Points apply(const Mat4& F, const Points& P) {
  return (F.topLeftCorner<3, 3>() * P).colwise() + F.topRightCorner<3, 1>();
}

double max_diff(const Mat4& a, const Mat4& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(Registration, NoiseFreeMethodsAndUmeyamaAgreeTo1e9) {
  std::mt19937_64 rng(20251212);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 3 + trial % 20;
    const Mat4 F_true = random_motion(rng);
    const Points from = random_points(rng, n);
    const Points to = apply(F_true, from);
    const Mat4 F_umeyama = Eigen::umeyama(from, to, false);
    for (RegistrationMethod m : kMethods) {
      const Registration r = register_points(from, to, m);
      EXPECT_LT(max_diff(r.F, F_true), 1e-9) << to_string(m) << " trial " << trial;
      EXPECT_LT(max_diff(r.F, F_umeyama), 1e-9) << to_string(m) << " trial " << trial;
      EXPECT_LT(r.rms_residual, 1e-9);
      EXPECT_TRUE(is_rigid_transform(r.F, 1e-12));
    }
  }
}

TEST(Registration, NoisyMethodsAgreeWithEachOtherAndUmeyama) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 4 + trial % 30;
    const Points from = random_points(rng, n);
    Points to = apply(random_motion(rng), from);
    for (Eigen::Index i = 0; i < to.size(); ++i) to.data()[i] += noise(rng);
    const Registration svd = register_points(from, to, RegistrationMethod::kSvd);
    const Registration quat = register_points(from, to, RegistrationMethod::kQuaternion);
    const Registration eig = register_points(from, to, RegistrationMethod::kEigen);
    // All three minimise the same cost exactly, so noise moves them together: they differ
    // only by eigen/SVD solver round-off.
    EXPECT_LT(max_diff(svd.F, quat.F), 1e-9) << trial;
    EXPECT_LT(max_diff(svd.F, eig.F), 1e-9) << trial;
    EXPECT_LT(max_diff(svd.F, Eigen::umeyama(from, to, false)), 1e-9) << trial;
    EXPECT_NEAR(svd.rms_residual, quat.rms_residual, 1e-9);
    EXPECT_NEAR(svd.rms_residual, eig.rms_residual, 1e-9);
    EXPECT_GT(svd.rms_residual, 0.1);
  }
}

TEST(Registration, PlanarPointsUseReflectionFix) {
  // Four coplanar points: H has rank 2 and the plain V U^T can be a reflection.
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    Points from(3, 4);
    from << 0, 100, 0, 100, 0, 0, 50, 50, 0, 0, 0, 0;
    const Mat4 F_true = random_motion(rng);
    const Registration r = register_points(from, apply(F_true, from), RegistrationMethod::kSvd);
    EXPECT_NEAR((r.F.topLeftCorner<3, 3>().determinant()), 1.0, 1e-12);
    EXPECT_LT(max_diff(r.F, F_true), 1e-9);
  }
}

void expect_error(const Points& from, const Points& to, const std::string& text) {
  for (RegistrationMethod m : kMethods) {
    try {
      register_points(from, to, m, {"frames.txt", 12, "frame 3 D"});
      ADD_FAILURE() << "no error for: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("frames.txt:12: 'frame 3 D'"), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), 12);
    }
  }
}

TEST(Registration, DegenerateInputsSayWhich) {
  std::mt19937_64 rng(11);
  const Points P = random_points(rng, 5);
  expect_error(P.leftCols(2), P.leftCols(2), "fewer than 3 points (got 2)");
  expect_error(P, P.leftCols(4), "mismatched point counts: 5 source points, 4 target points");
  Points with_nan = P;
  with_nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  expect_error(with_nan, P, "NaN or infinite");
  expect_error(P, with_nan, "NaN or infinite");
  Points collinear(3, 4);
  collinear << 0, 1, 2, 3, 0, 2, 4, 6, 0, 3, 6, 9;
  expect_error(collinear, P.leftCols(4), "source points are collinear");
  expect_error(P.leftCols(4), collinear, "target points are collinear");
  const Points same = Vec3(1, 2, 3).replicate(1, 4);
  expect_error(same, P.leftCols(4), "source points all coincide");
}

// Coordinates of 1e155 square to 1e310 in H and M_i: unscaled, the SVD returned an all-zero
// "rotation" and the eigen method NaN, both printed as a result.
TEST(Registration, HugeCoordinatesRegisterToARigidFrame) {
  std::mt19937_64 rng(11);
  for (const double size : {1e155, 1e300}) {
    const Mat4 F_unit = random_motion(rng);
    const Points from = random_points(rng, 6) * size;
    Mat4 F_true = F_unit;
    F_true.topRightCorner<3, 1>() *= size;
    const Points to = apply(F_true, from);
    for (RegistrationMethod m : kMethods) {
      const Registration r = register_points(from, to, m);
      EXPECT_TRUE(is_rigid_transform(r.F, 1e-12)) << to_string(m) << " size " << size << "\n" << r.F;
      EXPECT_LT((r.F.topLeftCorner<3, 3>() - F_true.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 1e-9)
          << to_string(m) << " size " << size;
      // stableNorm: a plain norm of 1e302-sized entries overflows in the test itself.
      EXPECT_LT((r.F.topRightCorner<3, 1>() - F_true.topRightCorner<3, 1>()).stableNorm(), 1e-9 * size * 100.0);
      EXPECT_TRUE(std::isfinite(r.rms_residual)) << to_string(m);
      EXPECT_LT(r.rms_residual, 1e-9 * size * 100.0) << to_string(m);
    }
  }
}

// Near the largest double the means overflow: an error, never a NaN frame.
TEST(Registration, CoordinatesTooLargeToComputeWithAreRefused) {
  Points from(3, 4);  // the sums of the means overflow to inf
  from << 1.7e308, 1.7e308, 1.0e308, 1.7e308, 1.7e308, 1.0e308, 1.7e308, 1.7e308, 1.7e308, 1.7e308, 1.7e308, 1.0e308;
  for (RegistrationMethod m : kMethods) {
    try {
      register_points(from, from, m, {"big.txt", 0, "points"});
      ADD_FAILURE() << to_string(m) << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("big.txt: 'points': coordinates too large to compute with"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(Registration, MethodNames) {
  EXPECT_EQ(parse_registration_method("svd"), RegistrationMethod::kSvd);
  EXPECT_EQ(parse_registration_method("quaternion"), RegistrationMethod::kQuaternion);
  EXPECT_EQ(parse_registration_method("eigen"), RegistrationMethod::kEigen);
  EXPECT_THROW(parse_registration_method("icp"), InputError);
}

TEST(Registration, QuaternionRoundTrip) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const Mat3 R = random_motion(rng).topLeftCorner<3, 3>();
    const Eigen::Vector4d q = quaternion_from_rotation(R);
    EXPECT_GE(q(0), 0.0);
    EXPECT_LT((rotation_from_quaternion(q) - R).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((rotation_from_quaternion(-3.0 * q) - R).cwiseAbs().maxCoeff(), 1e-12);
  }
}

}  // namespace
}  // namespace helix::calibration
