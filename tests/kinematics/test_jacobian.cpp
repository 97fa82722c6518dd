#include "helix/kinematics/jacobian.hpp"

#include <gtest/gtest.h>

#include "helix/kinematics/singularity.hpp"
#include "panda_fixture.hpp"

namespace helix {
namespace {

using test::degrees;
using test::panda;
using test::Q7;

TEST(Jacobian, SpaceEqualsAdjointOfBody) {
  std::mt19937_64 rng(21);
  for (int i = 0; i < test::kRandomConfigurations; ++i) {
    const Q7 q = test::random_configuration(rng, panda());
    const Mat4 T = fk_space_poe(panda(), q);
    // The seed's two recursions, each on its own screws: the identity checks both.
    ASSERT_LT((jacobian_space_poe(panda(), q) - adjoint(T) * jacobian_body_poe(panda(), q)).cwiseAbs().maxCoeff(), 1e-13);
    const Jacobian<7> J_s = jacobian_space(panda(), q);
    const Jacobian<7> J_b = jacobian_body(panda(), q);
    ASSERT_LT((J_s - adjoint(T) * J_b).cwiseAbs().maxCoeff(), 1e-13);
    Mat4 T2;
    Jacobian<7> J_s2;
    fk_jacobian_space(panda(), q, T2, J_s2);
    ASSERT_EQ(T2, fk(panda(), q));
    ASSERT_EQ(J_s2, J_s);
    Mat4 T3;
    Jacobian<7> J_b3;
    fk_jacobian_body(panda(), q, T3, J_b3);
    ASSERT_EQ(T3, T2);
    ASSERT_EQ(J_b3, J_b);
  }
}

// Each column against central differences of the pose: [J_si] = dT/dq_i T^-1 (space) and
// T^-1 dT/dq_i (body), read off through log6 of the perturbed poses.
TEST(Jacobian, ColumnsMatchCentralFiniteDifferences) {
  std::mt19937_64 rng(22);
  const double h = 1e-6;
  for (int i = 0; i < test::kRandomConfigurations; ++i) {
    const Q7 q = test::random_configuration(rng, panda());
    const Mat4 T_inv = inverse_transform(fk_space_poe(panda(), q));
    const Jacobian<7> J_s = jacobian_space(panda(), q);
    const Jacobian<7> J_b = jacobian_body(panda(), q);
    for (int j = 0; j < 7; ++j) {
      Q7 qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      const Mat4 Tp = fk_space_poe(panda(), qp), Tm = fk_space_poe(panda(), qm);
      const Twist ds = (log6(compose(Tp, T_inv)) - log6(compose(Tm, T_inv))) / (2 * h);
      const Twist db = (log6(compose(T_inv, Tp)) - log6(compose(T_inv, Tm))) / (2 * h);
      ASSERT_LT((ds - J_s.col(j)).cwiseAbs().maxCoeff(), 1e-8) << "joint " << j;
      ASSERT_LT((db - J_b.col(j)).cwiseAbs().maxCoeff(), 1e-8) << "joint " << j;
    }
  }
}

// Seed 1.2 e, Case 4: theta = case 2, delta = pi/200 on every joint.
// (1.4) log(T(theta + delta) T(theta)^-1) and (1.5) J_s delta, printed to 4 decimals.
TEST(Jacobian, SeedCase4FiniteStep) {
  const Q7 q = degrees(0, -40, 0, -110, 0, 90, 0);
  const Q7 delta = Q7::Constant(std::numbers::pi / 200.0);
  const Mat4 T = fk_space_poe(panda(), q);
  const Twist actual = log6(compose(fk_space_poe(panda(), Q7(q + delta)), inverse_transform(T)));
  const Twist linear = jacobian_space(panda(), q) * delta;
  Twist seed_14, seed_15;
  seed_14 << 0.0106, -0.0154, 0.0185, 0.0175, 0.0172, -0.0009;
  seed_15 << 0.0100, -0.0157, 0.0184, 0.0178, 0.0167, -0.0008;
  EXPECT_LT((linear - seed_15).cwiseAbs().maxCoeff(), 0.6e-4) << linear.transpose();
  // The seed's (1.4) is a finite step: it agrees with ours to the size of the second-order
  // term, and the two sides of the seed's comparison are that far apart too.
  EXPECT_LT((actual - linear).norm(), 2.0 * (seed_14 - seed_15).norm()) << actual.transpose();
  EXPECT_LT((actual - seed_14).cwiseAbs().maxCoeff(), 1.5e-3) << actual.transpose();
}

TEST(Singularity, SeedReportAtZero) {
  const SingularityReport<7> s = analyze_singularity(jacobian_space(panda(), Q7(Q7::Zero())));
  EXPECT_EQ(s.rank, 5);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(s.dependent[j], j == 2 || j == 4) << "q" << j + 1;
  }
  for (int j : {2, 4}) {
    for (int k = 0; k < 7; ++k) EXPECT_EQ(s.depends_on[j][k], k == 0) << "q" << j + 1 << " on q" << k + 1;
    EXPECT_NEAR(s.coefficients[j][0], 1.0, 1e-12);
  }
  // The body Jacobian has the same rank and dependencies.
  const SingularityReport<7> b = analyze_singularity(jacobian_body(panda(), Q7(Q7::Zero())));
  EXPECT_EQ(b.rank, 5);
  EXPECT_TRUE(b.dependent[2] && b.dependent[4]);
}

TEST(Singularity, FullRankAwayFromSingularity) {
  const SingularityReport<7> s = analyze_singularity(jacobian_space(panda(), degrees(0, -40, 0, -110, 0, 90, 0)));
  EXPECT_EQ(s.rank, 6);
  // 7 columns in 6-D: the last column is necessarily a combination of the six before it.
  int dependent = 0;
  for (bool d : s.dependent) dependent += d ? 1 : 0;
  EXPECT_EQ(dependent, 1);
  EXPECT_TRUE(s.dependent[6]);
}

}  // namespace
}  // namespace helix
