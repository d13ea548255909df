// The tracker's outline term (TrackerConfig::outline_sigma): in the last metre, where one or
// two patterns are in view, the target's tilt follows the outlines instead of the first draw.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "synthetic_scene.hpp"

namespace ssl::tracking {
namespace {

using testing::DetectionModel;
using testing::FrameRecord;
using testing::kDeg;
using testing::Scene;

constexpr double kRateHz = 10.0;
constexpr int kSeeds = 24;
// A seed whose mean normal error is above this held a wrong tilt (locked), not a noisy one.
constexpr double kLockedDeg = 12.0;
// The outline term as measured (TrackerConfig::outline_sigma's default is 0, off).
constexpr double kOutlineSigma = 0.08;

// The target's normal (its +z) error of the estimate, from the target-frame rotation error:
// the angle between R z and R_true z, whatever the roll about z.
double normalError(const FrameRecord& r) {
  const double a = r.rotation_error_target.norm();
  if (a < 1e-12) return 0.0;
  const Eigen::AngleAxisd d(a, r.rotation_error_target / a);
  return std::acos(std::clamp((d * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

struct Figures {
  double mean_normal_deg = 0.0;  // over the frames with at most two patterns in view
  double worst_normal_deg = 0.0;
  int frames = 0;
};

// An approach (camera range start_m to end_m in 10 s) of a target turned 35 degrees from the line
// of approach, aimed at the large pattern, so that the small ones leave the view first.
Figures lastMetre(double outline_sigma, std::uint64_t seed, double start_m, double end_m) {
  TrackerConfig config;
  config.seed = seed;
  config.outline_sigma = outline_sigma;
  DetectionModel det;
  det.outline_rel_sigma = 0.03;
  Scene scene(config, det, 900 + seed);
  const Eigen::Isometry3d target = testing::targetPose({10.0, 0.0, 2.0}, 0.0, 35.0 * kDeg);
  const Eigen::Vector3d large =
      target * Eigen::Vector3d(scene.target().patterns[0].centre_m.x(),
                               scene.target().patterns[0].centre_m.y(), 0.0);
  const auto vehicle = [&](double t) {
    const double range = start_m - (start_m - end_m) * std::min(t / 10.0, 1.0);
    // The camera is 0.4 m ahead of the vehicle origin (synthetic_scene.hpp): range is the
    // camera's, along x.
    const Eigen::Vector3d p(large.x() - 0.4 - range, large.y(), large.z() + 0.1);
    return testing::vehiclePose(p, 0.0);
  };
  const auto rec = scene.run(
      14.0, kRateHz, vehicle, [&](double) { return target; }, [](double) { return true; });
  EXPECT_EQ(scene.call_errors, 0);
  Figures f;
  for (const FrameRecord& r : rec) {
    if (std::getenv("SSL_OUTLINE_TRACE") != nullptr) {
      std::printf("  t %.1f visible %d landmarks %d case %d status %d normal err %.1f\n", r.t_s,
                  r.num_visible, r.num_landmarks, r.landmark_case, static_cast<int>(r.status),
                  normalError(r) / kDeg);
    }
    if (r.t_s < 2.0 || r.num_visible > 2 || r.num_visible == 0) continue;
    if (r.status != TrackStatus::kTracking) continue;
    const double e = normalError(r) / kDeg;
    f.mean_normal_deg += e;
    f.worst_normal_deg = std::max(f.worst_normal_deg, e);
    ++f.frames;
  }
  if (f.frames > 0) f.mean_normal_deg /= f.frames;
  return f;
}

// Per-seed means of the normal error, with and without the outline term. The seeds are a
// sample: libm's ifunc variants (FMA or not) change the last bits between machines, and so the
// draws, so the assertions are on the sample's median and its tail, never on one seed.
struct Comparison {
  std::vector<double> with;
  std::vector<double> without;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int above(const std::vector<double>& v, double limit) {
  return static_cast<int>(std::count_if(v.begin(), v.end(), [&](double x) { return x > limit; }));
}

Comparison compare(const char* what, int seeds, double start_m, double end_m) {
  Comparison c;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto s = static_cast<std::uint64_t>(seed);
    const Figures with = lastMetre(kOutlineSigma, s, start_m, end_m);
    const Figures without = lastMetre(0.0, s, start_m, end_m);
    EXPECT_GE(with.frames, 10) << what << " seed " << seed << ": frames with one or two patterns";
    std::printf(
        "[tracker] %s seed %d: target normal error with outlines %.1f (worst %.1f) deg "
        "over %d frames, without %.1f (worst %.1f) deg over %d\n",
        what, seed, with.mean_normal_deg, with.worst_normal_deg, with.frames,
        without.mean_normal_deg, without.worst_normal_deg, without.frames);
    c.with.push_back(with.mean_normal_deg);
    c.without.push_back(without.mean_normal_deg);
  }
  std::printf(
      "[tracker] %s, %d seeds: median normal error %.1f deg with outlines, %.1f without; "
      "seeds above %.0f deg: %d with, %d without\n",
      what, seeds, median(c.with), median(c.without), kLockedDeg, above(c.with, kLockedDeg),
      above(c.without, kLockedDeg));
  return c;
}

// Acquired in the last metre (0.5 m, the small patterns leaving the view within seconds):
// without outlines the tilt is whatever the first draws and a few frames of centres give.
// Measured (24 seeds, this machine): median 2.9 deg with outlines, 4.4 without; a tilt held
// more than 12 deg off in 1 seed with, 2 without. CI's machine drew other samples of the
// first six seeds (one held 23 deg with outlines, 4 without): on 36 seeds here the outline
// term's benefit is in the tail and not established, which is why it ships off. What is
// asserted is that the outlines do not spoil the tilt.
TEST(TrackerOutline, ATrackAcquiredInTheLastMetreKeepsItsTilt) {
  const Comparison c = compare("acquired at 0.5 m", kSeeds, 0.5, 0.3);
  EXPECT_LT(median(c.with), 6.0);
  EXPECT_LT(median(c.with), median(c.without) + 1.5);
  EXPECT_LE(above(c.with, kLockedDeg), above(c.without, kLockedDeg) + 1);
  EXPECT_LE(above(c.with, kLockedDeg), kSeeds / 6);
}

// Acquired with three patterns in view, then closing in: the track already knows the tilt,
// and the outlines must not spoil it.
TEST(TrackerOutline, ATrackFromThreePatternsKeepsItsTilt) {
  const Comparison c = compare("approach from 1.6 m", kSeeds, 1.6, 0.3);
  EXPECT_LT(median(c.with), 5.0);
  EXPECT_LT(median(c.with), median(c.without) + 1.5);
  EXPECT_LE(above(c.with, kLockedDeg), above(c.without, kLockedDeg) + 1);
}

}  // namespace
}  // namespace ssl::tracking
