// LatencyHistogram: fixed-memory log-linear histogram of durations (p50, p99, max), mergeable.
#pragma once

#include <array>
#include <cstdint>

namespace ssl::rt {

// Records durations in nanoseconds into buckets like HdrHistogram's: exact below 32 ns, then
// each power of two split into 32 equal sub-buckets, so a bucket is at most 1/32 (3.1%) of
// the values it holds wide, from 32 ns to 2^40 ns (~18 min). Values above are counted in the
// last bucket and in clamped(); negative values count as 0. Memory is fixed (1152 counters,
// ~9 KB, inside the object), record() is a few integer operations, no allocation.
//
// Percentiles are reported as the upper edge of the bucket that holds them (capped at the
// exact max()), so a reported p99 is never below the true one and at most 3.1% above it.
// min, max, count and mean are exact.
//
// Not thread-safe: each thread records into its own histogram; merge() them afterwards (at
// a report or at exit).
class LatencyHistogram {
 public:
  static constexpr int kSubBucketBits = 5;
  static constexpr int kSubBuckets = 1 << kSubBucketBits;  // 32
  static constexpr int kMaxExponent = 40;                  // values < 2^40 ns are bucketed
  static constexpr int kBuckets = kSubBuckets + (kMaxExponent - kSubBucketBits) * kSubBuckets;

  // Adds one sample.
  void record(std::int64_t value_ns) noexcept;

  // Adds `other`'s samples to this one (as if they had been recorded here).
  void merge(const LatencyHistogram& other) noexcept;

  // Forgets every sample.
  void reset() noexcept;

  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  // Smallest and largest sample (0 when empty).
  [[nodiscard]] std::int64_t minNs() const noexcept { return count_ == 0 ? 0 : min_ns_; }
  [[nodiscard]] std::int64_t maxNs() const noexcept { return max_ns_; }
  // Mean of the samples as recorded (after clamping negatives to 0); 0 when empty.
  [[nodiscard]] double meanNs() const noexcept;
  // Samples at or above 2^kMaxExponent ns (bucketed in the last bucket, max still exact).
  [[nodiscard]] std::uint64_t clamped() const noexcept { return clamped_; }

  // The value at quantile q (0.5 = median, 0.99 = p99; clamped to [0, 1]): the smallest
  // bucket upper edge v with at least ceil(q * count) samples <= v, capped at maxNs(); q = 0
  // gives minNs(). 0 when empty.
  [[nodiscard]] std::int64_t percentileNs(double q) const noexcept;

  // Bucket layout (public for tests and for exporters).
  [[nodiscard]] static int bucketIndex(std::int64_t value_ns) noexcept;
  [[nodiscard]] static std::int64_t bucketLowerNs(int index) noexcept;
  [[nodiscard]] static std::int64_t bucketUpperNs(int index) noexcept;  // inclusive
  [[nodiscard]] std::uint64_t bucketCount(int index) const noexcept { return counts_[index]; }

 private:
  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  std::uint64_t clamped_ = 0;
  std::int64_t min_ns_ = 0;
  std::int64_t max_ns_ = 0;
  double sum_ns_ = 0.0;  // double: no overflow; exact to 2^53 ns (104 days) in total
};

}  // namespace ssl::rt
