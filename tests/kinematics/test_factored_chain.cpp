// The fast kinematics (fk, jacobian_space, jacobian_body on the factored chain) against the
// seed's Product of Exponentials written out (fk_space_poe, fk_body_poe and the two Jacobian
// recursions), which the seed-number tests pin down.
#include "helix/kinematics/factored_chain.hpp"

#include <gtest/gtest.h>

#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/kinematics/robot_description.hpp"
#include "panda_fixture.hpp"

namespace helix {
namespace {

using test::Q7;

template <int N>
void expect_fast_equals_poe(const ArmModel<N>& model, const JointVector<N>& q, double tolerance) {
  const Mat4 T = fk(model, q);
  ASSERT_LT((T - fk_space_poe(model, q)).cwiseAbs().maxCoeff(), tolerance) << "q = " << q.transpose();
  ASSERT_LT((T - fk_body_poe(model, q)).cwiseAbs().maxCoeff(), tolerance) << "q = " << q.transpose();
  ASSERT_LT((jacobian_space(model, q) - jacobian_space_poe(model, q)).cwiseAbs().maxCoeff(), tolerance)
      << "q = " << q.transpose();
  ASSERT_LT((jacobian_body(model, q) - jacobian_body_poe(model, q)).cwiseAbs().maxCoeff(), tolerance)
      << "q = " << q.transpose();
  ASSERT_EQ(T.row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(FactoredChain, PandaEqualsPoeInsideTheLimitsForEveryTool) {
  for (const char* tool : {"flange", "hand", "cylinder"}) {
    const ArmModel<7> model = make_arm_model<7>(test::panda_description(), tool);
    std::mt19937_64 rng(61);
    for (int i = 0; i < test::kRandomConfigurations; ++i) {
      expect_fast_equals_poe(model, test::random_configuration(rng, model), 1e-14);
    }
  }
}

TEST(FactoredChain, PandaEqualsPoeFarOutsideTheLimits) {
  // The kinematics itself has no limits; angles of many turns exercise the sin/cos reduction.
  std::mt19937_64 rng(62);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (int i = 0; i < test::kRandomConfigurations; ++i) {
    Q7 q;
    for (int j = 0; j < 7; ++j) q(j) = u(rng);
    expect_fast_equals_poe(test::panda(), q, 1e-13);
  }
}

TEST(FactoredChain, HomeIsM) {
  EXPECT_LT((fk(test::panda("cylinder"), Q7(Q7::Zero())) - test::panda("cylinder").M_home).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(FactoredChain, PrismaticAndGeneralAxesEqualPoe) {
  const ArmModel<4> model = make_arm_model<4>(test::mixed_arm());
  EXPECT_TRUE(model.chain.prismatic[1]);
  EXPECT_FALSE(model.chain.prismatic[0]);
  std::mt19937_64 rng(63);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < test::kRandomConfigurations; ++i) {
    JointVector<4> q;
    for (int j = 0; j < 4; ++j) q(j) = u(rng);
    expect_fast_equals_poe(model, q, 1e-13);
  }
}

}  // namespace
}  // namespace helix
