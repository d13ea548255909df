// LandmarkLikelihood: the closed form against a brute-force sum over matchings, and the
// properties the tracker relies on (order, outliers, misses, roles, radii, exclusion).
#include "tracking/landmark_likelihood.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace ssl::tracking {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

ProjectedTarget threePatterns() {
  ProjectedTarget t{};
  const std::array<Eigen::Vector2d, 3> c{Eigen::Vector2d(300, 200), Eigen::Vector2d(280, 240),
                                         Eigen::Vector2d(320, 240)};
  const std::array<double, 3> r{20.0, 10.0, 10.0};
  for (std::size_t i = 0; i < 3; ++i) {
    t[i].centre_px = c[i];
    t[i].radius_px = r[i];
    t[i].log_radius = std::log(r[i]);
    t[i].projects = true;
    t[i].detect_probability = 0.8;
    t[i].role = i == 0 ? PatternRole::kLarge : PatternRole::kSmall;
  }
  return t;
}

Observation observe(const ProjectedPattern& p, LandmarkRole role, double dx = 0.0,
                    double radius_factor = 1.0) {
  Observation o;
  o.centre_px = p.centre_px + Eigen::Vector2d(dx, 0.0);
  o.has_radius = true;
  o.log_radius = std::log(p.radius_px * radius_factor);
  o.role = role;
  return o;
}

// The model's definition, enumerated: every matching of patterns to distinct landmarks.
double bruteForce(const LandmarkLikelihood& lik, const ProjectedTarget& t,
                  const ObservationSet& obs, std::array<double, 3>& detected) {
  // r_ij from the class itself, through single-landmark, single-pattern likelihoods:
  // with only pattern i expected and only landmark j, L = (1 - d) + d r_ij.
  std::array<std::array<double, LandmarkList::kCapacity>, 3> r{};
  for (std::size_t i = 0; i < 3; ++i) {
    for (int j = 0; j < obs.count; ++j) {
      ProjectedTarget only = t;
      for (std::size_t k = 0; k < 3; ++k) only[k].detect_probability = k == i ? 0.5 : 0.0;
      ObservationSet one;
      one.items[0] = obs.items[static_cast<std::size_t>(j)];
      one.count = 1;
      const double l = std::exp(lik.logLikelihood(only, one, nullptr));
      r[i][static_cast<std::size_t>(j)] = (l - 0.5) / 0.5;
    }
  }
  double total = 0.0;
  detected = {};
  // Assignment a_i in {-1 (missed), 0..n-1}, distinct.
  const int n = obs.count;
  for (int a0 = -1; a0 < n; ++a0) {
    for (int a1 = -1; a1 < n; ++a1) {
      for (int a2 = -1; a2 < n; ++a2) {
        const std::array<int, 3> a{a0, a1, a2};
        bool distinct = true;
        for (int x = 0; x < 3; ++x) {
          for (int y = x + 1; y < 3; ++y) distinct = distinct && (a[x] < 0 || a[x] != a[y]);
        }
        if (!distinct) continue;
        double term = 1.0;
        for (std::size_t i = 0; i < 3; ++i) {
          const double d = t[i].detect_probability;
          term *= a[i] < 0 ? 1.0 - d : d * r[i][static_cast<std::size_t>(a[i])];
        }
        total += term;
        for (std::size_t i = 0; i < 3; ++i) detected[i] += a[i] >= 0 ? term : 0.0;
      }
    }
  }
  for (double& d : detected) d /= total;
  return std::log(total);
}

TEST(LandmarkLikelihood, ClosedFormEqualsTheSumOverMatchings) {
  const LandmarkLikelihood lik(TrackerConfig{}, kWidth, kHeight);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> off(-4.0, 4.0);
  std::uniform_int_distribution<int> count(0, 4);
  std::uniform_int_distribution<int> role(0, 2);
  for (int trial = 0; trial < 300; ++trial) {
    ProjectedTarget t = threePatterns();
    // Patterns close together or on top of each other (where exclusion matters).
    for (auto& p : t) p.centre_px += Eigen::Vector2d(off(rng), off(rng)) * (trial % 3);
    t[2].detect_probability = trial % 5 == 0 ? 0.0 : 0.6;
    ObservationSet obs;
    obs.count = count(rng);
    for (int j = 0; j < obs.count; ++j) {
      const ProjectedPattern& src = t[static_cast<std::size_t>(j % 3)];
      Observation o =
          observe(src, static_cast<LandmarkRole>(role(rng)), off(rng), std::exp(0.05 * off(rng)));
      o.centre_px.y() += off(rng);
      obs.items[static_cast<std::size_t>(j)] = o;
    }
    std::array<double, 3> det{};
    std::array<double, 3> det_bf{};
    const double l = lik.logLikelihood(t, obs, &det);
    const double l_bf = bruteForce(lik, t, obs, det_bf);
    ASSERT_NEAR(l, l_bf, 1e-9 * std::max(1.0, std::abs(l_bf))) << "trial " << trial;
    for (std::size_t i = 0; i < 3; ++i) ASSERT_NEAR(det[i], det_bf[i], 1e-9) << "trial " << trial;
  }
}

TEST(LandmarkLikelihood, OrderOfTheLandmarksDoesNotMatter) {
  const LandmarkLikelihood lik(TrackerConfig{}, kWidth, kHeight);
  const ProjectedTarget t = threePatterns();
  ObservationSet a;
  a.items[0] = observe(t[0], LandmarkRole::kLarge, 0.5);
  a.items[1] = observe(t[1], LandmarkRole::kSmall, -0.7);
  a.items[2] = observe(t[2], LandmarkRole::kUnknown, 0.2);
  a.count = 3;
  ObservationSet b = a;
  std::swap(b.items[0], b.items[2]);
  std::swap(b.items[1], b.items[2]);
  EXPECT_NEAR(lik.logLikelihood(t, a, nullptr), lik.logLikelihood(t, b, nullptr), 1e-12);
}

TEST(LandmarkLikelihood, FarOutlierChangesNothingAndMissesCostOneMinusD) {
  const LandmarkLikelihood lik(TrackerConfig{}, kWidth, kHeight);
  const ProjectedTarget t = threePatterns();
  ObservationSet none;
  EXPECT_NEAR(lik.logLikelihood(t, none, nullptr), 3.0 * std::log(0.2), 1e-12);
  ObservationSet one;
  one.items[0] = observe(t[0], LandmarkRole::kLarge);
  one.count = 1;
  ObservationSet with_outlier = one;
  Observation far;
  far.centre_px = Eigen::Vector2d(30, 400);
  far.has_radius = true;
  far.log_radius = std::log(12.0);
  far.role = LandmarkRole::kSmall;
  with_outlier.items[1] = far;
  with_outlier.count = 2;
  std::array<double, 3> det{};
  const double l1 = lik.logLikelihood(t, one, &det);
  EXPECT_NEAR(lik.logLikelihood(t, with_outlier, nullptr), l1, 1e-9);
  EXPECT_GT(det[0], 0.999);
  EXPECT_LT(det[1], 1e-9);  // the small patterns have no landmark: not detected
  // Against the empty frame, the large pattern's detection is worth log(0.2 + 0.8 r) -
  // log(0.2): strong evidence.
  EXPECT_GT(l1, 3.0 * std::log(0.2) + 5.0);
}

TEST(LandmarkLikelihood, RolesAndRadiiAreEvidenceNotTruth) {
  const LandmarkLikelihood lik(TrackerConfig{}, kWidth, kHeight);
  const ProjectedTarget t = threePatterns();
  const auto single = [&](const Observation& o) {
    ObservationSet s;
    s.items[0] = o;
    s.count = 1;
    return lik.logLikelihood(t, s, nullptr);
  };
  const double right = single(observe(t[0], LandmarkRole::kLarge));
  const double unknown = single(observe(t[0], LandmarkRole::kUnknown));
  const double wrong = single(observe(t[0], LandmarkRole::kSmall));
  EXPECT_GT(right, unknown);
  EXPECT_GT(unknown, wrong);
  EXPECT_GT(wrong, 3.0 * std::log(0.2));  // a wrong role still beats no landmark at all
  // Half the predicted radius (a small pattern where the large one should be) is ~10 sigma
  // away in log radius: beyond the gate, it explains nothing (as if the frame were empty).
  EXPECT_NEAR(single(observe(t[0], LandmarkRole::kUnknown, 0.0, 0.5)), 3.0 * std::log(0.2), 1e-9);
  // 15% off is ~2 sigma: still support, less of it.
  const double off15 = single(observe(t[0], LandmarkRole::kLarge, 0.0, 1.15));
  EXPECT_GT(off15, 3.0 * std::log(0.2) + 5.0);
  EXPECT_LT(off15, right - 0.5);
  // Closer is better.
  EXPECT_GT(right, single(observe(t[0], LandmarkRole::kLarge, 2.0)));
}

TEST(LandmarkLikelihood, OneLandmarkCannotServeTwoPatterns) {
  const LandmarkLikelihood lik(TrackerConfig{}, kWidth, kHeight);
  ProjectedTarget t = threePatterns();
  t[2].centre_px = t[1].centre_px;  // both small patterns predicted on the same pixel
  ObservationSet one;
  one.items[0] = observe(t[1], LandmarkRole::kSmall);
  one.count = 1;
  std::array<double, 3> det{};
  const double l = lik.logLikelihood(t, one, &det);
  // Exactly: one of the two smalls explains it, the other is missed, the large is missed.
  ProjectedTarget only_one = t;
  only_one[2].detect_probability = 0.0;
  const double l_one = lik.logLikelihood(only_one, one, nullptr);
  // L = (1-d_large) [ (1-d)(1-d) + 2 d r (1-d) ] vs (1-d_large) [ (1-d) + d r ]: for r >> 1
  // the ratio tends to 2 (1-d) = 0.4, never the d r (~1e5) a double count would give.
  EXPECT_NEAR(l - l_one, std::log(2.0 * 0.2), 1e-3);
  EXPECT_NEAR(det[1] + det[2], 1.0, 1e-4);
}

}  // namespace
}  // namespace ssl::tracking

namespace ssl::tracking {
namespace {

// The outline factor: a landmark whose outline disagrees with the pattern's predicted one
// weighs less, by exp(-|dS|^2 / (4 sigma^2)); without a shape on either side nothing changes.
TEST(LandmarkLikelihood, OutlineShapePenalisesADisagreeingOutline) {
  TrackerConfig config;
  config.outline_sigma = 0.08;
  const LandmarkLikelihood lik(config, kWidth, kHeight);
  ProjectedTarget t = threePatterns();
  for (std::size_t i = 1; i < 3; ++i) t[i].detect_probability = 0.0;
  t[0].has_shape = true;
  t[0].shape << 1.0, 0.0, 0.0, 0.7;  // major along x, axis ratio 0.7
  ObservationSet obs;
  obs.count = 1;
  obs.items[0] = observe(t[0], LandmarkRole::kLarge);
  const double no_shape = lik.logLikelihood(t, obs, nullptr);
  obs.items[0].has_shape = true;
  obs.items[0].shape = t[0].shape;
  const double same = lik.logLikelihood(t, obs, nullptr);
  EXPECT_NEAR(same, no_shape, 1e-12) << "peak 1: an agreeing outline is not a reward";
  obs.items[0].shape << 0.7, 0.0, 0.0, 1.0;  // major along y
  const double turned = lik.logLikelihood(t, obs, nullptr);
  EXPECT_LT(turned, same - 1.0);
  // The ratio r itself: L = (1 - d) + d r; r falls by exp(-|dS|^2 / (4 sigma^2)).
  const double d = t[0].detect_probability;
  const double r_same = (std::exp(same) - (1.0 - d)) / d;
  const double r_turned = (std::exp(turned) - (1.0 - d)) / d;
  const double dS2 = 2.0 * 0.3 * 0.3;
  EXPECT_NEAR(r_turned / r_same, std::exp(-dS2 / (4.0 * 0.08 * 0.08)), 1e-9);
  // Off: the shapes are ignored.
  TrackerConfig off = config;
  off.outline_sigma = 0.0;
  const LandmarkLikelihood lik_off(off, kWidth, kHeight);
  EXPECT_NEAR(lik_off.logLikelihood(t, obs, nullptr), no_shape, 1e-12);
}

}  // namespace
}  // namespace ssl::tracking
