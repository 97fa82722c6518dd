#include "loop/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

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

// The octave-first walk gives what a walk over every bin gives: the upper edge of the bin that
// holds the rank-th sample (capped by the maximum), checked against the sorted samples.
TEST(LatencyHistogram, PercentileIsTheBinOfTheRankedSample) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> d(9.0, 2.0);  // ~8 us median, tails into milliseconds
  LatencyHistogram h;
  std::vector<int64_t> samples;
  for (int i = 0; i < 50000; ++i) {
    samples.push_back(static_cast<int64_t>(d(rng)));
    h.record(samples.back());
  }
  std::sort(samples.begin(), samples.end());
  for (double p : {0.0, 0.001, 0.25, 0.5, 0.9, 0.99, 0.999, 0.9999, 1.0}) {
    size_t rank = static_cast<size_t>(p * static_cast<double>(samples.size()) + 0.5);
    rank = std::clamp<size_t>(rank, 1, samples.size());
    const int64_t v = samples[rank - 1];
    const int64_t got = h.percentile_ns(p);
    EXPECT_GE(got, v) << p;
    EXPECT_LE(got, std::max<int64_t>(v + v / 64 + 1, v)) << p;  // within the bin (1/64 octave)
    EXPECT_LE(got, h.max_ns()) << p;
  }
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
