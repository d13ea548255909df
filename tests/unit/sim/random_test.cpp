// sim::Rng: base's engine underneath, independent seed streams, and its two Gaussian draws.
#include "sim/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "base/xoshiro256.hpp"

namespace ssl::sim {
namespace {

TEST(SimRng, DrawsFromBasesEngine) {
  Rng r(11);
  Xoshiro256 e(11);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(r.next(), e.next());
}

TEST(SimRng, EachStreamHasItsOwnSeed) {
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(1, 1));
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(2, 0));
  EXPECT_EQ(deriveSeed(3, 4), deriveSeed(3, 4));
}

TEST(SimRng, GaussiansHaveUnitVarianceAndFastOnesAreBounded) {
  Rng r(2);
  double sum = 0.0;
  double sum2 = 0.0;
  double fast2 = 0.0;
  float fast_max = 0.0F;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double g = r.gaussian();
    sum += g;
    sum2 += g * g;
    const float f = r.gaussianFast();
    fast2 += double{f} * double{f};
    fast_max = std::max(fast_max, std::abs(f));
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
  EXPECT_NEAR(sum2 / kN, 1.0, 0.02);
  EXPECT_NEAR(fast2 / kN, 1.0, 0.02);
  EXPECT_LE(fast_max, 3.47F);  // Irwin-Hall of four: at most sqrt(12) sigma
}

}  // namespace
}  // namespace ssl::sim
