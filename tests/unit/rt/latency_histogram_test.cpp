// LatencyHistogram: bucket layout, percentile accuracy against sorted samples, merge, clamps.
#include "rt/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace ssl::rt {
namespace {

using H = LatencyHistogram;

TEST(LatencyHistogram, EmptyReportsZeros) {
  const H h;
  EXPECT_EQ(h.count(), 0U);
  EXPECT_EQ(h.percentileNs(0.5), 0);
  EXPECT_EQ(h.maxNs(), 0);
  EXPECT_EQ(h.minNs(), 0);
  EXPECT_EQ(h.meanNs(), 0.0);
}

// Buckets tile [0, 2^40) without gaps or overlaps, each at most 1/32 of its values wide.
TEST(LatencyHistogram, BucketsTileTheRangeWithBoundedRelativeWidth) {
  EXPECT_EQ(H::bucketLowerNs(0), 0);
  for (int i = 0; i < H::kBuckets; ++i) {
    const std::int64_t lo = H::bucketLowerNs(i);
    const std::int64_t hi = H::bucketUpperNs(i);
    ASSERT_LE(lo, hi) << i;
    ASSERT_EQ(H::bucketIndex(lo), i) << i;
    ASSERT_EQ(H::bucketIndex(hi), i) << i;
    if (i + 1 < H::kBuckets) {
      ASSERT_EQ(H::bucketLowerNs(i + 1), hi + 1) << i;
    }
    if (lo >= H::kSubBuckets) {
      ASSERT_LE(static_cast<double>(hi - lo + 1) / static_cast<double>(lo), 1.0 / 32 + 1e-12);
    }
  }
  EXPECT_EQ(H::bucketUpperNs(H::kBuckets - 1), (std::int64_t{1} << H::kMaxExponent) - 1);
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  H h;
  for (int v = 0; v < 32; ++v) h.record(v);
  EXPECT_EQ(h.count(), 32U);
  EXPECT_EQ(h.percentileNs(0.5), 15);  // rank 16 of 0..31
  EXPECT_EQ(h.percentileNs(1.0), 31);
  EXPECT_EQ(h.percentileNs(0.0), 0);
  EXPECT_DOUBLE_EQ(h.meanNs(), 15.5);
}

// Against the exact quantiles of sorted samples (log-normal latencies, 3 decades): the
// reported value is never below the true one and at most 1/32 above it.
TEST(LatencyHistogram, PercentilesWithinOneBucketOfTheExactOnes) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(std::log(200'000.0), 1.0);  // ~200 us median
  std::vector<std::int64_t> samples(100'000);
  H h;
  for (auto& s : samples) {
    s = static_cast<std::int64_t>(dist(rng));
    h.record(s);
  }
  std::sort(samples.begin(), samples.end());
  for (const double q : {0.01, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(samples.size())));
    const std::int64_t exact = samples[rank - 1];
    const std::int64_t got = h.percentileNs(q);
    EXPECT_GE(got, exact) << q;
    EXPECT_LE(static_cast<double>(got), static_cast<double>(exact) * (1.0 + 1.0 / 32)) << q;
  }
  EXPECT_EQ(h.maxNs(), samples.back());
  EXPECT_EQ(h.minNs(), samples.front());
  EXPECT_EQ(h.percentileNs(1.0), samples.back());
}

TEST(LatencyHistogram, MergeEqualsRecordingEverythingInOne) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::int64_t> small(0, 5'000);
  std::uniform_int_distribution<std::int64_t> large(1'000'000, 50'000'000);
  H a;
  H b;
  H all;
  for (int i = 0; i < 5000; ++i) {
    const std::int64_t x = small(rng);
    const std::int64_t y = large(rng);
    a.record(x);
    b.record(y);
    all.record(x);
    all.record(y);
  }
  H merged = a;
  merged.merge(b);
  EXPECT_EQ(merged.count(), all.count());
  EXPECT_EQ(merged.minNs(), all.minNs());
  EXPECT_EQ(merged.maxNs(), all.maxNs());
  EXPECT_DOUBLE_EQ(merged.meanNs(), all.meanNs());
  for (int i = 0; i < H::kBuckets; ++i) ASSERT_EQ(merged.bucketCount(i), all.bucketCount(i));
  EXPECT_EQ(merged.percentileNs(0.99), all.percentileNs(0.99));
  // Merging into an empty histogram takes the other's min (not 0).
  H empty;
  empty.merge(b);
  EXPECT_EQ(empty.minNs(), b.minNs());
}

TEST(LatencyHistogram, NegativeCountsAsZeroAndHugeIsClampedButMaxExact) {
  H h;
  h.record(-5);
  const std::int64_t huge = std::int64_t{1} << 45;
  h.record(huge);
  EXPECT_EQ(h.count(), 2U);
  EXPECT_EQ(h.minNs(), 0);
  EXPECT_EQ(h.maxNs(), huge);
  EXPECT_EQ(h.clamped(), 1U);
  EXPECT_EQ(h.percentileNs(1.0), huge);
  EXPECT_EQ(h.percentileNs(0.5), 0);
  h.reset();
  EXPECT_EQ(h.count(), 0U);
  EXPECT_EQ(h.clamped(), 0U);
}

}  // namespace
}  // namespace ssl::rt
