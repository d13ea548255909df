// What each departure from the paper's detector buys, measured on the same renders: recall of
// the patterns (within 1.5 px) and false detections, for the paper's single-window M and for
// our response with parts of it removed. Prints the table docs/architecture.md quotes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "render_cases.hpp"

namespace ssl::detect {
namespace {

using testing::kDeg;

struct Score {
  int patterns = 0;
  int found = 0;
  int false_pos = 0;
  [[nodiscard]] double recall() const { return patterns > 0 ? 1.0 * found / patterns : 0.0; }
};

// Ranges 1.5-3 m (the large pattern 33-17 px, the small ones 17-8 px), in-plane rotation and
// tilt up to 40 degrees, with mild noise, as in the numpy experiments.
Score measure(const DetectorConfig& config, const render::RenderOptions& base) {
  const TargetGeometry target = TargetGeometry::defaultA3();
  const render::PinholeIntrinsics cam;
  auto det = Detector::create(config, target, cam.width, cam.height);
  EXPECT_TRUE(det) << det.error().message;
  Score s;
  if (!det) return s;
  int k = 0;
  for (double range : {1.5, 2.0, 2.5, 3.0}) {
    for (int roll_deg : {0, 70, 150, 230, 310}) {
      for (double tilt_deg : {0.0, 20.0, 40.0}) {
        render::RenderOptions opt = base;
        opt.seed = static_cast<std::uint64_t>(++k);
        const auto pose = render::poseFacingCamera(range, roll_deg * kDeg, tilt_deg * kDeg,
                                                   0.1 * std::sin(k), 0.07 * std::cos(k));
        const Image<std::uint8_t> img = render::renderTarget(target, cam, pose, opt);
        LandmarkList lm;
        EXPECT_TRUE(det->detect(img.view(), {}, lm));
        const auto truth = testing::projectPatterns(target, cam, pose);
        for (const testing::Truth& t : truth) {
          ++s.patterns;
          s.found += testing::match(lm, t, 1.5) != nullptr ? 1 : 0;
        }
        for (const Landmark& l : lm) {
          bool near = false;
          for (const testing::Truth& t : truth) {
            near = near ||
                   std::hypot(double{l.x} - t.u, double{l.y} - t.v) < std::max(3.0, t.radius_px);
          }
          s.false_pos += near ? 0 : 1;
        }
      }
    }
  }
  return s;
}

TEST(Ablation, EachPartOfTheResponseAndTheVerification) {
  render::RenderOptions clean;
  clean.noise_sigma_dn = 2.0F;
  render::RenderOptions murky = clean;  // dim and turbid water
  murky.contrast = 0.35F;
  murky.attenuation_per_m = 0.35F;
  murky.backscatter_dn = 200.0F;
  murky.blur_sigma_px = 0.8F;

  DetectorConfig paper;
  paper.paper_mode = true;  // the paper: w = 40, 4 directions, raw M, no verification
  DetectorConfig paper_w20 = paper;
  paper_w20.paper.window = 20;
  DetectorConfig one_window;  // ours, but a single window of 28 taps
  one_window.response.windows = {28};
  one_window.response.num_windows = 1;
  DetectorConfig four_dirs;
  four_dirs.response.directions = 4;
  DetectorConfig ours;

  struct Row {
    const char* name;
    DetectorConfig config;
  };
  const Row rows[] = {{"paper M, w=40 (raw, 4 dirs, no check)", paper},
                      {"paper M, w=20", paper_w20},
                      {"ours, one window (28)", one_window},
                      {"ours, 4 directions", four_dirs},
                      {"ours (5 windows, 8 dirs, checks)", ours}};
  std::printf("[ablation] %-40s %18s %18s\n", "detector", "clean recall/false",
              "murky recall/false");
  Score ours_clean;
  Score ours_murky;
  Score paper_clean;
  for (const Row& r : rows) {
    const Score c = measure(r.config, clean);
    const Score m = measure(r.config, murky);
    std::printf("[ablation] %-40s %10.1f%% %6d %10.1f%% %6d\n", r.name, 100.0 * c.recall(),
                c.false_pos, 100.0 * m.recall(), m.false_pos);
    if (&r == &rows[4]) {
      ours_clean = c;
      ours_murky = m;
    }
    if (&r == &rows[0]) paper_clean = c;
  }
  EXPECT_GE(ours_clean.recall(), 0.95);
  EXPECT_GE(ours_murky.recall(), 0.85);
  EXPECT_GT(ours_clean.recall(), paper_clean.recall());
  EXPECT_EQ(ours_clean.false_pos, 0);
  EXPECT_EQ(ours_murky.false_pos, 0);
}

}  // namespace
}  // namespace ssl::detect
