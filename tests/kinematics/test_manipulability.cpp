#include "helix/kinematics/manipulability.hpp"

#include <gtest/gtest.h>

#include "helix/kinematics/jacobian.hpp"
#include "panda_fixture.hpp"

namespace helix {
namespace {

using test::degrees;
using test::panda;
using test::Q7;

// Seed Table 1.1.
TEST(Manipulability, SeedTableCase2) {
  const Q7 q = degrees(0, -40, 0, -110, 0, 90, 0);
  const Manipulability s = manipulability(jacobian_space(panda(), q));
  const Manipulability b = manipulability(jacobian_body(panda(), q));
  EXPECT_NEAR(s.full.isotropy, 10.90, 0.005);
  EXPECT_NEAR(b.full.isotropy, 9.75, 0.005);
  EXPECT_NEAR(s.full.condition_number, 118, 1.0);  // printed without decimals
  EXPECT_NEAR(b.full.condition_number, 95, 0.5);
  EXPECT_NEAR(s.full.volume, 0.0929, 0.00005);
  EXPECT_NEAR(b.full.volume, 0.0929, 0.00005);
  EXPECT_FALSE(s.full.singular);
  // isotropy^2 == condition number, by definition.
  EXPECT_NEAR(s.full.isotropy * s.full.isotropy, s.full.condition_number, 1e-9);
}

TEST(Manipulability, SeedTableCase1SingularAtZero) {
  for (const Jacobian<7>& J : {jacobian_space(panda(), Q7(Q7::Zero())), jacobian_body(panda(), Q7(Q7::Zero()))}) {
    const Manipulability m = manipulability(J);
    EXPECT_TRUE(m.full.singular);
    EXPECT_TRUE(std::isinf(m.full.isotropy));
    EXPECT_TRUE(std::isinf(m.full.condition_number));
    EXPECT_EQ(m.full.volume, 0.0);
    // The angular ellipsoid is the one that collapses (seed Figure 1.4: a plane).
    EXPECT_TRUE(m.angular.singular);
    EXPECT_FALSE(m.linear.singular);
  }
}

TEST(Manipulability, EllipsoidAxesAreEigenvectors) {
  std::mt19937_64 rng(31);
  for (int i = 0; i < 1000; ++i) {
    const Jacobian<7> J = jacobian_space(panda(), test::random_configuration(rng, panda()));
    const Manipulability m = manipulability(J);
    const Mat6 A = J * J.transpose();
    for (int k = 0; k < 6; ++k) {
      const double lambda = m.full.semi_axis_lengths(k) * m.full.semi_axis_lengths(k);
      ASSERT_LT((A * m.full.axes.col(k) - lambda * m.full.axes.col(k)).norm(), 1e-12);
    }
    ASSERT_FALSE(std::isnan(m.full.isotropy) || std::isnan(m.angular.isotropy) || std::isnan(m.linear.isotropy));
    ASSERT_NEAR(m.full.volume, manipulability_volume(J), 1e-12);
  }
}

TEST(Manipulability, NeverNaNAtExactZeroJacobian) {
  const Manipulability m = manipulability(Jacobian<7>(Jacobian<7>::Zero()));
  EXPECT_TRUE(std::isinf(m.full.isotropy));
  EXPECT_TRUE(std::isinf(m.linear.condition_number));
  EXPECT_EQ(m.angular.volume, 0.0);
}

}  // namespace
}  // namespace helix
