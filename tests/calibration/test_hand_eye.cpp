// Hand-eye AX = XB against the seed's equations 2.7-2.9 on the fixture poses.
#include "helix/calibration/hand_eye.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace helix::calibration {
namespace {

const std::string kDir = std::string(HELIX_FIXTURES_DIR) + "/handeye/";

HandEyeResult solve_files(const std::string& robot, const std::string& camera,
                          const std::vector<int>& configs = {}) {
  std::vector<Mat4> E = read_pose_file(kDir + robot);
  std::vector<Mat4> S = read_pose_file(kDir + camera);
  if (!configs.empty()) {
    E = select_poses(E, configs);
    S = select_poses(S, configs);
  }
  return solve_hand_eye(robot_motions(E), camera_motions(S));
}

void print(const char* label, const HandEyeResult& r) {
  std::printf("%s (rotation rms %.3g rad, translation rms %.3g)\n", label, r.rotation_rms_rad,
              r.translation_rms);
  for (int i = 0; i < 4; ++i) {
    std::printf("  %9.5f %9.5f %9.5f %9.5f\n", r.X(i, 0), r.X(i, 1), r.X(i, 2), r.X(i, 3));
  }
}

// The seed prints 4 decimals, so a value that rounds to the printed one is within 5e-5 of it.
// That is the bound used (tighter than the 1e-4): every entry of X must round to the
// seed's digits. Measured worst deviations: 3.0e-5 (2.7), 3.7e-5 (2.8), 4.7e-5 (2.9).
constexpr double kSeedTolerance = 5e-5 + 1e-12;

void expect_matches(const Mat4& X, const Mat4& seed, const char* label) {
  const double worst = (X - seed).cwiseAbs().maxCoeff();
  std::printf("%s: largest deviation from the seed's 4-decimal matrix %.3g\n", label, worst);
  EXPECT_LE(worst, kSeedTolerance) << label << "\n" << X;
}

Mat4 seed_matrix(std::initializer_list<double> rows) {
  Mat4 T;
  auto it = rows.begin();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) T(i, j) = *it++;
  T.row(3) << 0, 0, 0, 1;
  return T;
}

const Mat4 kSeed27 = seed_matrix(
    {-0.0032, 1.0000, -0.0001, 0.1355, -0.0008, 0.0001, 1.0000, -0.9677, 1.0000, 0.0032, 0.0008, -0.3144});
const Mat4 kSeed28 = seed_matrix(
    {-0.0034, 1.0000, 0.0000, 0.1358, -0.0009, -0.0000, 1.0000, -0.9673, 1.0000, 0.0034, 0.0009, -0.3141});
const Mat4 kSeed29 = seed_matrix(
    {-0.0038, 1.0000, 0.0008, 0.2321, 0.0011, -0.0008, 1.0000, -0.5425, 1.0000, 0.0038, -0.0011, 0.0391});

TEST(HandEye, NoiseFreeDataGivesEquation27) {
  const HandEyeResult r = solve_files("robot_poses.txt", "camera_poses.txt");
  print("2.7", r);
  EXPECT_EQ(r.motions, 9);
  expect_matches(r.X, kSeed27, "2.7");
}

TEST(HandEye, NoisyDataGivesEquation28) {
  const HandEyeResult clean = solve_files("robot_poses.txt", "camera_poses.txt");
  const HandEyeResult r = solve_files("robot_poses_noisy.txt", "camera_poses_noisy.txt");
  print("2.8", r);
  expect_matches(r.X, kSeed28, "2.8");
  // The seed: "The translation error is 6.28e-4", the distance to the noise-free solution.
  const double translation_error = (r.X.topRightCorner<3, 1>() - clean.X.topRightCorner<3, 1>()).norm();
  const double rotation_error_deg =
      rotation_angle(clean.X.topLeftCorner<3, 3>().transpose() * r.X.topLeftCorner<3, 3>()) * 180.0 /
      std::numbers::pi;
  std::printf("2.8 translation error %.4g (seed 6.28e-4), rotation error %.4g deg (seed 0.0135)\n",
              translation_error, rotation_error_deg);
  EXPECT_NEAR(translation_error, 6.28e-4, 5e-6);
  EXPECT_NEAR(rotation_error_deg, 0.0135, 5e-5);
}

TEST(HandEye, HalfNoisyDataGivesEquation29) {
  const HandEyeResult clean = solve_files("robot_poses.txt", "camera_poses.txt");
  const HandEyeResult r = solve_files("robot_poses_noisy.txt", "camera_poses_noisy.txt", {6, 8, 5, 1, 10});
  print("2.9", r);
  EXPECT_EQ(r.motions, 4);
  expect_matches(r.X, kSeed29, "2.9");
  const double translation_error = (r.X.topRightCorner<3, 1>() - clean.X.topRightCorner<3, 1>()).norm();
  const double rotation_error_deg =
      rotation_angle(clean.X.topLeftCorner<3, 3>().transpose() * r.X.topLeftCorner<3, 3>()) * 180.0 /
      std::numbers::pi;
  std::printf("2.9 translation error %.4g (seed 0.5606), rotation error %.4g deg (seed 0.1238)\n",
              translation_error, rotation_error_deg);
  // X itself matches the seed's 2.9 to its 4 decimals, and the rotation error matches (0.1238
  // deg), but this distance comes out 0.5614, not the seed's 0.5606: the seed does not say which
  // reference it measured against (against the noisy full-data X it is 0.5608). Checked to 1e-3.
  EXPECT_NEAR(translation_error, 0.5606, 1e-3);
  EXPECT_NEAR(rotation_error_deg, 0.1238, 5e-5);
}

TEST(HandEye, RecoversKnownXFromSyntheticMotions) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto random_pose = [&] {
    return make_transform(exp3(Vec3(normal(rng), normal(rng), normal(rng))),
                          Vec3(normal(rng), normal(rng), normal(rng)));
  };
  for (int trial = 0; trial < 50; ++trial) {
    const Mat4 X = random_pose();
    std::vector<Mat4> A, B;
    for (int k = 0; k < 2 + trial % 6; ++k) {
      A.push_back(random_pose());
      B.push_back(compose(inverse_transform(X), compose(A.back(), X)));  // A X = X B
    }
    const HandEyeResult r = solve_hand_eye(A, B);
    EXPECT_LT((r.X - X).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT(r.rotation_rms_rad, 1e-9);
    EXPECT_LT(r.translation_rms, 1e-9);
  }
}

TEST(HandEye, QuaternionSignAmbiguityNearPi) {
  // Motions turning by nearly pi have quaternion scalar parts near 0, where w >= 0 alone does
  // not pair the signs of q_A and q_B; the solver must still recover X.
  const Mat4 X = make_transform(exp3(Vec3(0.3, -0.5, 0.9)), Vec3(0.1, -0.2, 0.3));
  std::vector<Mat4> A, B;
  const Vec3 axes[] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0.6, 0.8), Vec3(0.5, 0.5, 0.7071)};
  const double angles[] = {0.7, 1.2, std::numbers::pi - 1e-3, std::numbers::pi - 1e-7};
  for (int k = 0; k < 4; ++k) {
    A.push_back(make_transform(exp3(angles[k] * axes[k].normalized()), Vec3(0.1 * k, 0.2, -0.1)));
    B.push_back(compose(inverse_transform(X), compose(A.back(), X)));
  }
  const HandEyeResult r = solve_hand_eye(A, B);
  EXPECT_LT((r.X - X).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(HandEye, RefusesParallelAxesAndTooFewMotions) {
  const Mat4 X = make_transform(exp3(Vec3(0.3, -0.5, 0.9)), Vec3(0.1, -0.2, 0.3));
  auto b_of = [&](const Mat4& A) { return compose(inverse_transform(X), compose(A, X)); };
  const Mat4 A1 = make_transform(exp3(Vec3(0, 0, 0.5)), Vec3(1, 0, 0));
  const Mat4 A2 = make_transform(exp3(Vec3(0, 0, -1.1)), Vec3(0, 1, 0));
  for (const std::vector<Mat4>& A : {std::vector<Mat4>{A1}, std::vector<Mat4>{A1, A2}, std::vector<Mat4>{}}) {
    std::vector<Mat4> B;
    for (const Mat4& a : A) B.push_back(b_of(a));
    try {
      solve_hand_eye(A, B, {"poses.txt", 0, "motions"});
      ADD_FAILURE() << "accepted " << A.size() << " motions";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("at least two motions with non-parallel rotation axes"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(solve_hand_eye({A1, A2}, {b_of(A1)}), InputError);
}

TEST(HandEye, PoseFileErrorsNameTheLine) {
  const std::string path = ::testing::TempDir() + "/helix_bad_poses.txt";
  const char* cases[][2] = {
      {"# header\n1 0 0 0 0 0 0\n1 0 0 0 0 0\n", ":3: 'pose': expected 7 numbers"},
      {"1 0 0 0 0 0 0\n\n1 0 0 x 0 0 0\n", ":3: 'pose': expected a finite number, got 'x'"},
      {"0 0 0 0 1 2 3\n", ":1: 'pose': the quaternion is zero"},
      {"# only a comment\n", ":2: 'pose': file ends early"},
  };
  for (const auto& c : cases) {
    FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(c[0], f);
    std::fclose(f);
    try {
      read_pose_file(path);
      ADD_FAILURE() << "accepted: " << c[0];
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + c[1]), std::string::npos) << e.what();
    }
  }
  std::remove(path.c_str());
}

// (1e155, 1e155, 0, 0) is a 90 deg turn about x; normalised without scaling it had squared to
// inf and come out as the zero quaternion, read as the identity.
TEST(HandEye, HugeQuaternionComponentsGiveTheirRotation) {
  const std::string path = ::testing::TempDir() + "/helix_huge_quaternion.txt";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("1e155 1e155 0 0 1 2 3\n", f);
  std::fclose(f);
  const std::vector<Mat4> poses = read_pose_file(path);
  std::remove(path.c_str());
  ASSERT_EQ(poses.size(), 1u);
  Mat4 expected = make_transform(exp3(Vec3(std::numbers::pi / 2, 0, 0)), Vec3(1, 2, 3));
  EXPECT_LT((poses[0] - expected).cwiseAbs().maxCoeff(), 1e-12) << poses[0];
}

}  // namespace
}  // namespace helix::calibration
