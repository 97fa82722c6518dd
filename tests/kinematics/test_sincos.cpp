// The batched sin/cos of the forward kinematics against glibc's std::sin / std::cos.
#include "helix/kinematics/sincos.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace helix {
namespace {

// Distance in units in the last place of the reference value (0 when equal).
double ulps(double value, double reference) {
  if (value == reference) return 0.0;
  const double ulp = std::nextafter(std::abs(reference), std::numeric_limits<double>::infinity()) - std::abs(reference);
  return std::abs(value - reference) / ulp;
}

struct ErrorStats {
  double worst_ulps = 0.0;
  double worst_absolute = 0.0;
  void add(double value, double reference) {
    worst_ulps = std::max(worst_ulps, ulps(value, reference));
    worst_absolute = std::max(worst_absolute, std::abs(value - reference));
  }
};

// Runs the batch of 7 over xs and collects errors for sin and cos.
void measure(const std::vector<double>& xs, ErrorStats& sin_error, ErrorStats& cos_error) {
  for (size_t k = 0; k + 7 <= xs.size(); k += 7) {
    double s[7];
    double c[7];
    sincos_batch<7>(xs.data() + k, s, c);
    for (size_t i = 0; i < 7; ++i) {
      sin_error.add(s[i], std::sin(xs[k + i]));
      cos_error.add(c[i], std::cos(xs[k + i]));
    }
  }
}

TEST(Sincos, WithinOneUlpOverJointRanges) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0 * std::numbers::pi, 2.0 * std::numbers::pi);
  std::vector<double> xs(7 * 200000);
  for (double& x : xs) x = u(rng);
  ErrorStats sin_error;
  ErrorStats cos_error;
  measure(xs, sin_error, cos_error);
  std::printf("|x| <= 2 pi, 1.4e6 angles: sin worst %.3f ulp (abs %.2e), cos worst %.3f ulp (abs %.2e)\n",
              sin_error.worst_ulps, sin_error.worst_absolute, cos_error.worst_ulps, cos_error.worst_absolute);
  EXPECT_LE(sin_error.worst_ulps, 1.0);
  EXPECT_LE(cos_error.worst_ulps, 1.0);
}

TEST(Sincos, AccurateNearMultiplesOfHalfPiAndForTinyAngles) {
  // Where the reduced argument r is tiny the result is relative to a tiny value: the three-part
  // reduction has to keep the low bits of pi/2.
  std::vector<double> xs;
  for (int k = -64; k <= 64; ++k) {
    const double center = k * (std::numbers::pi / 2.0);
    double x = center;
    for (int step = 0; step < 4; ++step) x = std::nextafter(x, -1e300);
    for (int step = 0; step < 9; ++step, x = std::nextafter(x, 1e300)) xs.push_back(x);
  }
  for (double tiny : {1e-300, 1e-200, 1e-20, 1e-10, 1e-5, 4.9e-324}) {
    xs.push_back(tiny);
    xs.push_back(-tiny);
  }
  while (xs.size() % 7 != 0) xs.push_back(0.5);
  ErrorStats sin_error;
  ErrorStats cos_error;
  measure(xs, sin_error, cos_error);
  std::printf("near k pi/2 and tiny: sin worst %.3f ulp, cos worst %.3f ulp\n", sin_error.worst_ulps,
              cos_error.worst_ulps);
  EXPECT_LE(sin_error.worst_ulps, 2.0);
  EXPECT_LE(cos_error.worst_ulps, 2.0);
}

TEST(Sincos, LargeAnglesStayAccurate) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-kSincosReducedRange, kSincosReducedRange);
  std::vector<double> xs(7 * 50000);
  for (double& x : xs) x = u(rng);
  ErrorStats sin_error;
  ErrorStats cos_error;
  measure(xs, sin_error, cos_error);
  std::printf("|x| <= 1e5: sin worst abs %.2e, cos worst abs %.2e\n", sin_error.worst_absolute, cos_error.worst_absolute);
  EXPECT_LE(sin_error.worst_absolute, 4e-16);
  EXPECT_LE(cos_error.worst_absolute, 4e-16);
}

TEST(Sincos, OutOfRangeAndNonFiniteFallBackToLibm) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double x[7] = {1e6, -3e9, 1e300, inf, -inf, nan, 0.25};
  double s[7];
  double c[7];
  sincos_batch<7>(x, s, c);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s[i], std::sin(x[i])) << "x = " << x[i];
    EXPECT_EQ(c[i], std::cos(x[i])) << "x = " << x[i];
  }
  for (int i = 3; i < 6; ++i) {
    EXPECT_TRUE(std::isnan(s[i])) << "x = " << x[i];
    EXPECT_TRUE(std::isnan(c[i])) << "x = " << x[i];
  }
  EXPECT_LE(ulps(s[6], std::sin(0.25)), 1.0);  // the in-range lane is unaffected by the others
  EXPECT_LE(ulps(c[6], std::cos(0.25)), 1.0);
}

TEST(Sincos, SignedZeroAndExactValues) {
  const double x[3] = {0.0, -0.0, 0.0};
  double s[3];
  double c[3];
  sincos_batch<3>(x, s, c);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_FALSE(std::signbit(s[0]));
  EXPECT_TRUE(std::signbit(s[1]));  // sin(-0) = -0, as IEEE 754 and glibc give
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(c[1], 1.0);
}

}  // namespace
}  // namespace helix
