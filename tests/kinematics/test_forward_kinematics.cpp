#include "helix/kinematics/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include "panda_fixture.hpp"

namespace helix {
namespace {

using test::degrees;
using test::panda;

Mat4 rows(std::initializer_list<double> v) {
  Mat4 T;
  auto it = v.begin();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = *it++;
  return T;
}

// Seed 1.2 a: FK cases 1 to 3, printed to 4 decimals.
TEST(ForwardKinematics, SeedCase1HomeIsM) {
  const Mat4 T = fk_space_poe(panda(), test::Q7(test::Q7::Zero()));
  EXPECT_LT((T - rows({0, 1, 0, 0.088, 1, 0, 0, 0, 0, 0, -1, 0.926, 0, 0, 0, 1})).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ForwardKinematics, SeedCase2) {
  const Mat4 expected = rows({0, 0.9397, 0.3420, 0.312, 1, 0, 0, 0, 0, 0.3420, -0.9397, 0.7665, 0, 0, 0, 1});
  const test::Q7 q = degrees(0, -40, 0, -110, 0, 90, 0);
  EXPECT_LT((fk_space_poe(panda(), q) - expected).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((fk_body_poe(panda(), q) - expected).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(ForwardKinematics, SeedCase3) {
  const Mat4 expected = rows({-0.3041, 0.6951, 0.6515, 0.1803, 0.7230, 0.6137, -0.3173, 0.3012, -0.6204,
                              0.3745, -0.6891, 0.7456, 0, 0, 0, 1});
  const test::Q7 q = degrees(20, -40, 30, -110, -25, 90, 10);
  EXPECT_LT((fk_space_poe(panda(), q) - expected).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((fk_body_poe(panda(), q) - expected).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(ForwardKinematics, BodyScrewsMatchTheSeedTable) {
  // Seed 1.2 c lists B; we derive it as Ad(M^-1) S.
  Eigen::Matrix<double, 6, 7> B;
  B.col(0) << 0, 0, -1, 0.088, 0, 0;
  B.col(1) << 1, 0, 0, 0, 0.593, 0.088;
  B.col(2) << 0, 0, -1, 0.088, 0, 0;
  B.col(3) << -1, 0, 0, 0, -0.277, -0.0055;
  B.col(4) << 0, 0, -1, 0.088, 0, 0;
  B.col(5) << -1, 0, 0, 0, 0.1070, -0.088;
  B.col(6) << 0, 0, 1, 0, 0, 0;
  EXPECT_LT((panda().B_body - B).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ForwardKinematics, BodyFormEqualsSpaceFormOnRandomConfigurations) {
  std::mt19937_64 rng(11);
  for (const char* tool : {"flange", "cylinder"}) {
    for (int i = 0; i < test::kRandomConfigurations; ++i) {
      const test::Q7 q = test::random_configuration(rng, panda(tool));
      const Mat4 Ts = fk_space_poe(panda(tool), q);
      ASSERT_LT((Ts - fk_body_poe(panda(tool), q)).cwiseAbs().maxCoeff(), 1e-13);
      ASSERT_TRUE(is_rigid_transform(Ts, 1e-13));
    }
  }
}

TEST(ForwardKinematics, MatchesGenericExp6Product) {
  // The joint-specialised exponential against the general exp6: same pose.
  std::mt19937_64 rng(12);
  for (int i = 0; i < 1000; ++i) {
    const test::Q7 q = test::random_configuration(rng, panda());
    Mat4 T = Mat4::Identity();
    for (int j = 0; j < 7; ++j) T = T * exp6(Twist(panda().S_space.col(j)) * q(j));
    T = T * panda().M_home;
    ASSERT_LT((fk_space_poe(panda(), q) - T).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(ForwardKinematics, CylinderToolHomeIsSeedEquation31) {
  const Mat4 expected = rows({0.7071, 0.7071, 0, 0.088, 0.7071, -0.7071, 0, 0, 0, 0, -1, 0.826, 0, 0, 0, 1});
  EXPECT_LT((fk_space_poe(panda("cylinder"), test::Q7(test::Q7::Zero())) - expected).cwiseAbs().maxCoeff(), 1e-4);
}

}  // namespace
}  // namespace helix
