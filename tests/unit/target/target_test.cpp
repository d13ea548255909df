// TargetGeometry: the built-in targets validate, bad ones are refused by field, s_p is
// self-similar.
#include "target/target.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace ssl {
namespace {

// The message validateTarget gives for `t`, or "" when it accepts it.
std::string refusal(const TargetGeometry& t) { return validateTarget(t).value_or(""); }

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(Target, BuiltInTargetsValidate) {
  EXPECT_EQ(refusal(TargetGeometry::defaultA3()), "");
  EXPECT_EQ(refusal(TargetGeometry::longRangeA1()), "");
}

TEST(Target, DefaultA3MatchesThePaperGeometry) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  ASSERT_EQ(t.patterns.size(), 3U);
  ASSERT_NE(t.largePattern(), nullptr);
  EXPECT_DOUBLE_EQ(t.largePattern()->radius_m, 0.100);
  EXPECT_NEAR(t.smallToLargeRatio(), 0.5, 1e-12);
  // Equilateral triangle of side 0.180 m centred on the origin.
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR((t.patterns[i].centre_m - t.patterns[(i + 1) % 3].centre_m).norm(), 0.180, 1e-5);
  }
  const Eigen::Vector2d centroid =
      (t.patterns[0].centre_m + t.patterns[1].centre_m + t.patterns[2].centre_m) / 3.0;
  EXPECT_NEAR(centroid.norm(), 0.0, 1e-5);
  // longRangeA1 is the default scaled by 2.
  const TargetGeometry a1 = TargetGeometry::longRangeA1();
  ASSERT_EQ(a1.patterns.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(a1.patterns[i].radius_m, 2.0 * t.patterns[i].radius_m);
    EXPECT_TRUE(a1.patterns[i].centre_m.isApprox(2.0 * t.patterns[i].centre_m));
  }
}

TEST(Target, RefusesBadSelfSimilarityRatio) {
  for (const double p : {0.0, 1.0, 1.5, -0.5, std::nan("")}) {
    TargetGeometry t = TargetGeometry::defaultA3();
    t.p = p;
    const std::string msg = refusal(t);
    EXPECT_TRUE(contains(msg, "p:")) << "p = " << p << ": '" << msg << "'";
  }
}

TEST(Target, RefusesNonPositiveRadiusNamingThePattern) {
  TargetGeometry t = TargetGeometry::defaultA3();
  t.patterns[1].radius_m = -0.05;
  const std::string msg = refusal(t);
  EXPECT_TRUE(contains(msg, "patterns[1].radius_m")) << msg;
  t.patterns[1].radius_m = 0.0;
  EXPECT_TRUE(contains(refusal(t), "patterns[1].radius_m")) << refusal(t);
}

TEST(Target, RefusesOverlappingPatterns) {
  TargetGeometry t = TargetGeometry::defaultA3();
  // Move the second small pattern onto the first (0.06 m apart, radii sum 0.10 m).
  t.patterns[2].centre_m = t.patterns[1].centre_m + Eigen::Vector2d(0.06, 0.0);
  const std::string msg = refusal(t);
  EXPECT_TRUE(contains(msg, "overlaps")) << msg;
  EXPECT_TRUE(contains(msg, "patterns[2]")) << msg;
}

TEST(Target, RefusesPatternOffTheSheet) {
  TargetGeometry t = TargetGeometry::defaultA3();
  // Sheet is 0.297 m wide: a small pattern at x = 0.13 reaches 0.18 > 0.1485.
  t.patterns[2].centre_m.x() = 0.13;
  const std::string msg = refusal(t);
  EXPECT_TRUE(contains(msg, "off the sheet")) << msg;
  EXPECT_TRUE(contains(msg, "patterns[2]")) << msg;
}

TEST(Target, RefusesWrongRoleCounts) {
  TargetGeometry two_large = TargetGeometry::defaultA3();
  two_large.patterns[1].role = PatternRole::kLarge;
  EXPECT_TRUE(contains(refusal(two_large), "patterns:")) << refusal(two_large);

  TargetGeometry no_large = TargetGeometry::defaultA3();
  no_large.patterns[0].role = PatternRole::kSmall;
  EXPECT_TRUE(contains(refusal(no_large), "patterns:")) << refusal(no_large);

  TargetGeometry only_two = TargetGeometry::defaultA3();
  only_two.patterns.pop_back();
  EXPECT_TRUE(contains(refusal(only_two), "patterns:")) << refusal(only_two);

  TargetGeometry none = TargetGeometry::defaultA3();
  none.patterns.clear();
  EXPECT_TRUE(contains(refusal(none), "patterns:")) << refusal(none);
}

TEST(SelfSimilarWave, OuterBandIsInkThenAlternates) {
  for (const double p : {0.5, 0.3, 0.7}) {
    const double sp = std::sqrt(p);
    // Bands: (sqrt p, 1] ink, (p, sqrt p] paper, (p sqrt p, p] ink, ...
    EXPECT_EQ(selfSimilarWave(0.999, p), 0.0F) << p;
    EXPECT_EQ(selfSimilarWave(1.0, p), 0.0F) << p;
    EXPECT_EQ(selfSimilarWave(sp * 1.001, p), 0.0F) << p;
    EXPECT_EQ(selfSimilarWave(sp * 0.999, p), 1.0F) << p;
    EXPECT_EQ(selfSimilarWave(p * 1.001, p), 1.0F) << p;
    EXPECT_EQ(selfSimilarWave(0.5 * (p + sp), p), 1.0F) << p;
    EXPECT_EQ(selfSimilarWave(p * 0.999, p), 0.0F) << p;
    // Walk the band boundaries x_k = p^(k/2) inwards: band k (between x_{k+1} and x_k) is
    // ink for even k and paper for odd k.
    for (int k = 0; k < 12; ++k) {
      const double mid = std::pow(p, (k + 0.5) / 2.0);
      EXPECT_EQ(selfSimilarWave(mid, p), k % 2 == 0 ? 0.0F : 1.0F) << "p " << p << " band " << k;
    }
    // Outside the pattern: paper.
    EXPECT_EQ(selfSimilarWave(1.001, p), 1.0F);
    EXPECT_EQ(selfSimilarWave(0.0, p), 1.0F);
    EXPECT_EQ(selfSimilarWave(-0.3, p), 1.0F);
  }
}

TEST(SelfSimilarWave, IsPSimilarAndSqrtPAntisimilar) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(1e-4, 1.0);
  for (const double p : {0.5, 0.35, 0.8}) {
    int checked = 0;
    for (int i = 0; i < 2000; ++i) {
      const double x = u(rng);
      // Skip points within a relative 1e-9 of a band boundary (rounding of log).
      const double l = 2.0 * std::log(x) / std::log(p);
      if (std::abs(l - std::round(l)) < 1e-6) continue;
      ++checked;
      ASSERT_EQ(selfSimilarWave(x, p), selfSimilarWave(p * x, p)) << "p " << p << " x " << x;
      ASSERT_EQ(std::abs(selfSimilarWave(x, p) - selfSimilarWave(std::sqrt(p) * x, p)), 1.0F)
          << "p " << p << " x " << x;
    }
    EXPECT_GT(checked, 1900);
  }
}

}  // namespace
}  // namespace ssl
