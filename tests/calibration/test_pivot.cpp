// Pivot calibration (seed 2.1.2) on synthetic frames with a known tip and post.
#include "helix/calibration/pivot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace helix::calibration {
namespace {

TEST(Pivot, RecoversTipAndPost) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Vec3 b_tip(10.0, -20.0, 150.0);
  const Vec3 b_post(200.0, 180.0, 210.0);
  std::vector<Mat4> frames;
  for (int k = 0; k < 12; ++k) {
    const Mat3 R = exp3(0.5 * Vec3(normal(rng), normal(rng), normal(rng)));
    frames.push_back(make_transform(R, b_post - R * b_tip));
  }
  const PivotResult r = pivot_calibration(frames);
  EXPECT_LT((r.b_tip - b_tip).norm(), 1e-9);
  EXPECT_LT((r.b_post - b_post).norm(), 1e-9);
  EXPECT_LT(r.rms_residual, 1e-9);
}

// Positions of 1e155: a plain sum of squares of the residual overflowed to inf.
TEST(Pivot, HugePositionsGiveAFiniteSolutionAndResidual) {
  std::mt19937_64 rng(98);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Vec3 b_tip = Vec3(10.0, -20.0, 150.0) * 1e155;
  const Vec3 b_post = Vec3(200.0, 180.0, 210.0) * 1e155;
  std::vector<Mat4> frames;
  for (int k = 0; k < 12; ++k) {
    const Mat3 R = exp3(0.5 * Vec3(normal(rng), normal(rng), normal(rng)));
    frames.push_back(make_transform(R, b_post - R * b_tip));
  }
  const PivotResult r = pivot_calibration(frames);
  EXPECT_LT((r.b_tip - b_tip).norm(), 1e-9 * b_tip.norm());
  EXPECT_LT((r.b_post - b_post).norm(), 1e-9 * b_post.norm());
  EXPECT_TRUE(std::isfinite(r.rms_residual));
  EXPECT_LT(r.rms_residual, 1e-9 * b_post.norm());
}

TEST(Pivot, PositionsTooLargeToComputeWithAreRefused) {
  std::vector<Mat4> frames;
  for (int k = 0; k < 4; ++k) {
    const Mat3 R = exp3(Vec3(0.3 * k, 0.2, -0.1 * k));
    frames.push_back(make_transform(R, Vec3(1.7e308, -1.7e308, 1.7e308)));
  }
  EXPECT_THROW(pivot_calibration(frames), InputError);
}

TEST(Pivot, FromMarkersMatchesPoses) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  Points g(3, 6);
  for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = 30.0 * normal(rng);
  const Vec3 b_post(1.0, 2.0, 3.0), b_tip(0.0, 0.0, 100.0);
  std::vector<Points> frames;
  for (int k = 0; k < 10; ++k) {
    const Mat3 R = exp3(0.4 * Vec3(normal(rng), normal(rng), normal(rng)));
    const Vec3 p = b_post - R * b_tip;
    frames.push_back((R * g).colwise() + p);
  }
  const PivotResult r = pivot_from_markers(frames);
  // The tip is in the first frame's centroid frame; the post is in tracker coordinates.
  EXPECT_LT((r.b_post - b_post).norm(), 1e-8);
  EXPECT_LT(r.rms_residual, 1e-8);
}

TEST(Pivot, RefusesRotationsAboutOneAxis) {
  std::vector<Mat4> frames;
  for (int k = 0; k < 5; ++k) frames.push_back(make_transform(exp3(Vec3(0, 0, 0.2 * k)), Vec3(k, 0, 0)));
  try {
    pivot_calibration(frames, {"em.txt", 2, "G"});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("em.txt:2: 'G': the pivot rotations do not determine the tip"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(pivot_calibration({Mat4::Identity()}), InputError);
}

}  // namespace
}  // namespace helix::calibration
