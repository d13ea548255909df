// LatencyHistogram: bucket arithmetic, percentiles and merging.
#include "rt/latency_histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace ssl::rt {

int LatencyHistogram::bucketIndex(std::int64_t value_ns) noexcept {
  if (value_ns < kSubBuckets) return value_ns <= 0 ? 0 : static_cast<int>(value_ns);
  const auto v = static_cast<std::uint64_t>(value_ns);
  const int exponent = static_cast<int>(std::bit_width(v)) - 1;  // >= kSubBucketBits
  if (exponent >= kMaxExponent) return kBuckets - 1;
  const int sub = static_cast<int>((v >> (exponent - kSubBucketBits)) & (kSubBuckets - 1));
  return kSubBuckets + (exponent - kSubBucketBits) * kSubBuckets + sub;
}

std::int64_t LatencyHistogram::bucketLowerNs(int index) noexcept {
  if (index < kSubBuckets) return index;
  const int exponent = kSubBucketBits + (index - kSubBuckets) / kSubBuckets;
  const int sub = (index - kSubBuckets) % kSubBuckets;
  return (std::int64_t{1} << exponent) +
         (static_cast<std::int64_t>(sub) << (exponent - kSubBucketBits));
}

std::int64_t LatencyHistogram::bucketUpperNs(int index) noexcept {
  if (index < kSubBuckets) return index;
  const int exponent = kSubBucketBits + (index - kSubBuckets) / kSubBuckets;
  return bucketLowerNs(index) + (std::int64_t{1} << (exponent - kSubBucketBits)) - 1;
}

void LatencyHistogram::record(std::int64_t value_ns) noexcept {
  const std::int64_t v = std::max<std::int64_t>(value_ns, 0);
  ++counts_[bucketIndex(v)];
  if (v >= (std::int64_t{1} << kMaxExponent)) ++clamped_;
  min_ns_ = count_ == 0 ? v : std::min(min_ns_, v);
  max_ns_ = std::max(max_ns_, v);
  sum_ns_ += static_cast<double>(v);
  ++count_;
}

void LatencyHistogram::merge(const LatencyHistogram& other) noexcept {
  if (other.count_ == 0) return;
  for (int i = 0; i < kBuckets; ++i) counts_[i] += other.counts_[i];
  min_ns_ = count_ == 0 ? other.min_ns_ : std::min(min_ns_, other.min_ns_);
  max_ns_ = std::max(max_ns_, other.max_ns_);
  count_ += other.count_;
  clamped_ += other.clamped_;
  sum_ns_ += other.sum_ns_;
}

void LatencyHistogram::reset() noexcept { *this = LatencyHistogram{}; }

double LatencyHistogram::meanNs() const noexcept {
  return count_ == 0 ? 0.0 : sum_ns_ / static_cast<double>(count_);
}

std::int64_t LatencyHistogram::percentileNs(double q) const noexcept {
  if (count_ == 0) return 0;
  if (!(q > 0.0)) return min_ns_;  // also NaN
  q = std::min(q, 1.0);
  // The small bias keeps q * count from rounding up past an integer (0.99 * 100).
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_) - 1e-9)));
  std::uint64_t seen = 0;
  for (int i = 0; i < kBuckets; ++i) {
    seen += counts_[i];
    if (seen >= rank) {
      // The last bucket also holds the clamped samples: its edge says nothing about them.
      if (i == kBuckets - 1 && clamped_ > 0) return max_ns_;
      return std::min(bucketUpperNs(i), max_ns_);
    }
  }
  return max_ns_;
}

}  // namespace ssl::rt
