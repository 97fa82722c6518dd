#include "loop/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <random>

namespace helix::runtime {
namespace {

TEST(LatencyHistogram, EmptyGivesZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.percentile_ns(0.5), 0);
  EXPECT_EQ(h.max_ns(), 0);
  EXPECT_EQ(h.total(), 0u);
}

TEST(LatencyHistogram, ExactBelow128ns) {
  LatencyHistogram h;
  for (int v = 1; v <= 100; ++v) h.record(v);
  EXPECT_EQ(h.percentile_ns(0.50), 50);
  EXPECT_EQ(h.percentile_ns(0.99), 99);
  EXPECT_EQ(h.percentile_ns(1.0), 100);
  EXPECT_EQ(h.max_ns(), 100);
}

TEST(LatencyHistogram, PercentilesWithinBinResolution) {
  // Uniform 1 us .. 1 ms: the true p-quantile is p * 1 ms; bins are 1/64 of an octave wide.
  LatencyHistogram h;
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int64_t> d(1000, 1'000'000);
  for (int i = 0; i < 200000; ++i) h.record(d(rng));
  for (double p : {0.5, 0.9, 0.99, 0.999}) {
    const double expected = 1000.0 + p * 999000.0;
    EXPECT_NEAR(static_cast<double>(h.percentile_ns(p)), expected, expected * 0.02) << p;
  }
  EXPECT_LE(h.max_ns(), 1'000'000);
  EXPECT_GE(h.max_ns(), 999'000);
}

TEST(LatencyHistogram, NegativeCountsAsZeroAndHugeLandsInLastBin) {
  LatencyHistogram h;
  h.record(-5);
  h.record(int64_t{1} << 50);
  EXPECT_EQ(h.total(), 2u);
  EXPECT_EQ(h.percentile_ns(0.5), 0);
  EXPECT_EQ(h.max_ns(), int64_t{1} << 50);
  EXPECT_EQ(h.percentile_ns(1.0), int64_t{1} << 50);
}

}  // namespace
}  // namespace helix::runtime
