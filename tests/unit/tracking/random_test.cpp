// Rng: reproducible streams, uniform range, and the ziggurat's normal distribution.
#include "tracking/random.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>

namespace ssl::tracking {
namespace {

TEST(Rng, SameSeedSameStreamOtherSeedOtherStream) {
  Rng a(42);
  Rng b(42);
  Rng c(43);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differ += x != c.normal() ? 1 : 0;
  }
  EXPECT_GT(differ, 990);
  a.reseed(42);
  Rng d(42);
  EXPECT_EQ(a.next(), d.next());
}

TEST(Rng, DrawsFromBasesEngine) {
  Rng r(5);
  Xoshiro256 e(5);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(r.next(), e.next());
}

TEST(Rng, ZeroSeedIsUsable) {
  Rng r(0);
  std::uint64_t acc = 0;
  for (int i = 0; i < 64; ++i) acc |= r.next();
  EXPECT_EQ(acc, ~std::uint64_t{0});  // every bit set at least once: the state is mixed
}

TEST(Rng, UniformInUnitInterval) {
  Rng r(7);
  double sum = 0.0;
  double lo = 1.0;
  double hi = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_NEAR(sum / kN, 0.5, 0.005);  // sigma of the mean: 0.29 / sqrt(N) = 0.00065
  EXPECT_LT(lo, 1e-4);
  EXPECT_GT(hi, 1.0 - 1e-4);
}

// Moments and the probabilities of |x| > 1, 2, 3 and of the tail beyond the ziggurat's base
// (r = 3.4426, where the slow path takes over) against the normal distribution.
TEST(Rng, NormalMatchesTheGaussian) {
  Rng r(12345);
  constexpr int kN = 2000000;
  double m1 = 0.0;
  double m2 = 0.0;
  double m3 = 0.0;
  double m4 = 0.0;
  std::array<int, 4> beyond{};
  constexpr std::array<double, 4> kLimits{1.0, 2.0, 3.0, 3.442619855899};
  for (int i = 0; i < kN; ++i) {
    const double x = r.normal();
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
    for (std::size_t k = 0; k < kLimits.size(); ++k) beyond[k] += std::abs(x) > kLimits[k] ? 1 : 0;
  }
  EXPECT_NEAR(m1 / kN, 0.0, 0.003);
  EXPECT_NEAR(m2 / kN, 1.0, 0.005);
  EXPECT_NEAR(m3 / kN, 0.0, 0.01);
  EXPECT_NEAR(m4 / kN, 3.0, 0.03);
  for (std::size_t k = 0; k < kLimits.size(); ++k) {
    const double expected = std::erfc(kLimits[k] / std::sqrt(2.0));
    const double sigma = std::sqrt(expected * (1.0 - expected) / kN);
    EXPECT_NEAR(static_cast<double>(beyond[k]) / kN, expected, 5.0 * sigma)
        << "|x| > " << kLimits[k];
  }
}

// A chi-square over 40 equiprobable-width bins on [-4, 4]: catches a wrong layer table.
TEST(Rng, NormalHistogram) {
  Rng r(99);
  constexpr int kN = 1000000;
  constexpr int kBins = 40;
  std::array<int, kBins> count{};
  for (int i = 0; i < kN; ++i) {
    const double x = r.normal();
    const int b = static_cast<int>(std::floor((x + 4.0) / 8.0 * kBins));
    if (b >= 0 && b < kBins) ++count[static_cast<std::size_t>(b)];
  }
  double chi2 = 0.0;
  for (int b = 0; b < kBins; ++b) {
    const double lo = -4.0 + 8.0 * b / kBins;
    const double hi = lo + 8.0 / kBins;
    const double p = 0.5 * (std::erfc(lo / std::sqrt(2.0)) - std::erfc(hi / std::sqrt(2.0)));
    const double e = p * kN;
    if (e < 5.0) continue;
    const double d = count[static_cast<std::size_t>(b)] - e;
    chi2 += d * d / e;
  }
  // ~37 degrees of freedom: the 99.9% quantile is ~70.
  EXPECT_LT(chi2, 70.0);
}

}  // namespace
}  // namespace ssl::tracking
