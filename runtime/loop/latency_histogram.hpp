// Durations in nanoseconds counted in fixed log-linear bins (exact below 128 ns, then 64 bins
// per power of two: under 1.6 % relative error), so percentiles come out of a fixed array with
// no allocation and no sorting. Real-time safe: record() is O(1); percentile() first walks the
// per-octave totals (at most 37), then the bins of the one octave the rank falls in (at most
// 128): ~200 steps whatever the range, so the loop can afford the statistics of every status
// (a walk over every bin up to a millisecond maximum was ~1000 steps per percentile).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace helix::runtime {

class LatencyHistogram {
 public:
  static constexpr int kLinearBins = 128;
  static constexpr int kSubBins = 64;
  static constexpr int kMaxExponent = 42;  // ~73 minutes: anything longer lands in the last bin
  static constexpr int kBins = kLinearBins + (kMaxExponent - 7 + 1) * kSubBins;
  static constexpr int kGroups = 1 + (kMaxExponent - 7 + 1);  // the linear bins, then one per octave

  void record(int64_t value_ns) {
    const uint64_t v = value_ns < 0 ? 0 : static_cast<uint64_t>(value_ns);
    const int bin = bin_of(v);
    ++counts_[static_cast<size_t>(bin)];
    ++group_counts_[static_cast<size_t>(group_of(bin))];
    if (bin > top_bin_) top_bin_ = bin;
    ++total_;
    if (value_ns > max_ns_) max_ns_ = value_ns;
  }

  void clear() {
    counts_.fill(0);
    group_counts_.fill(0);
    total_ = 0;
    max_ns_ = 0;
    top_bin_ = 0;
  }

  uint64_t total() const { return total_; }
  int64_t max_ns() const { return max_ns_; }

  // Value at or below which a fraction p of the samples fall (the upper edge of that bin,
  // capped by the exact maximum); 0 when empty.
  int64_t percentile_ns(double p) const {
    if (total_ == 0) return 0;
    uint64_t rank = static_cast<uint64_t>(p * static_cast<double>(total_) + 0.5);
    if (rank < 1) rank = 1;
    if (rank > total_) rank = total_;
    uint64_t seen = 0;
    int g = 0;
    for (; g < group_of(top_bin_); ++g) {  // whole octaves below the rank
      const uint64_t in_group = group_counts_[static_cast<size_t>(g)];
      if (seen + in_group >= rank) break;
      seen += in_group;
    }
    const int last = std::min(top_bin_, group_end(g) - 1);
    for (int b = group_begin(g); b <= last; ++b) {
      seen += counts_[static_cast<size_t>(b)];
      if (seen >= rank) {
        if (b == kBins - 1) return max_ns_;  // the overflow bin has no upper edge
        const int64_t upper = upper_edge(b);
        return upper < max_ns_ ? upper : max_ns_;
      }
    }
    return max_ns_;
  }

 private:
  static int bin_of(uint64_t v) {
    if (v < kLinearBins) return static_cast<int>(v);
    int e = 63 - std::countl_zero(v);  // v in [2^e, 2^(e+1)), e >= 7
    if (e > kMaxExponent) return kBins - 1;
    const int sub = static_cast<int>((v >> (e - 6)) - kSubBins);
    return kLinearBins + (e - 7) * kSubBins + sub;
  }
  static int group_of(int bin) { return bin < kLinearBins ? 0 : 1 + (bin - kLinearBins) / kSubBins; }
  static int group_begin(int g) { return g == 0 ? 0 : kLinearBins + (g - 1) * kSubBins; }
  static int group_end(int g) { return g == 0 ? kLinearBins : kLinearBins + g * kSubBins; }
  static int64_t upper_edge(int b) {
    if (b < kLinearBins) return b;
    const int e = (b - kLinearBins) / kSubBins + 7;
    const int sub = (b - kLinearBins) % kSubBins;
    return static_cast<int64_t>((static_cast<uint64_t>(kSubBins + sub + 1) << (e - 6)) - 1);
  }

  std::array<uint32_t, kBins> counts_{};
  std::array<uint64_t, kGroups> group_counts_{};
  uint64_t total_ = 0;
  int64_t max_ns_ = 0;
  int top_bin_ = 0;
};

}  // namespace helix::runtime
