// RadiusEstimator on rendered patterns (radius, fit, inner level) and on things that are not.
#include "detect/radius_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "base/image.hpp"
#include "render/target_renderer.hpp"
#include "render_cases.hpp"
#include "target/target.hpp"

namespace ssl::detect {
namespace {

using testing::kDeg;

constexpr float kMaxRadius = 240.0F;

Image<float> toFloat(const Image<std::uint8_t>& img) {
  Image<float> f(img.width(), img.height());
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) f.at(x, y) = static_cast<float>(img.at(x, y));
  return f;
}

Rect fullRect(const Image<float>& img) { return Rect{0, 0, img.width(), img.height()}; }

struct RenderCase {
  double range_m;
  double tilt_deg;
};

class RadiusEstimatorTest : public ::testing::Test {
 protected:
  // The estimator holds ~150 kB of tables: keep it off the stack.
  std::unique_ptr<RadiusEstimator> est_ = std::make_unique<RadiusEstimator>(0.5);
  TargetGeometry target_ = TargetGeometry::defaultA3();
  render::PinholeIntrinsics cam_{};
};

TEST_F(RadiusEstimatorTest, MeasuresRenderedPatternsFrontoParallelAndTilted) {
  // Large pattern radius fx * 0.1 / range: 80, 50, 25 and 12.5 px; small ones half that.
  const RenderCase cases[] = {{0.625, 0.0},  {1.0, 0.0},  {2.0, 0.0},  {4.0, 0.0},
                              {0.625, 45.0}, {1.0, 45.0}, {2.0, 45.0}, {1.0, -45.0}};
  int measured = 0;
  for (const RenderCase& c : cases) {
    const Eigen::Isometry3d pose = render::poseFacingCamera(c.range_m, 0.0, c.tilt_deg * kDeg);
    const Image<float> img = toFloat(render::renderTarget(target_, cam_, pose));
    for (const testing::Truth& t : testing::projectPatterns(target_, cam_, pose)) {
      if (t.radius_px < 12.0 || t.radius_px > 80.0) continue;
      ++measured;
      const RadiusEstimate re = est_->estimate(img.view(), fullRect(img), static_cast<float>(t.u),
                                               static_cast<float>(t.v), kMaxRadius);
      SCOPED_TRACE(::testing::Message()
                   << "range " << c.range_m << " tilt " << c.tilt_deg << " " << toString(t.role)
                   << " true r " << t.radius_px << " got r " << re.radius_px << " fit " << re.fit
                   << " inner " << re.inner_level);
      EXPECT_NEAR(re.radius_px, t.radius_px, 0.08 * t.radius_px);
      EXPECT_GT(re.fit, 0.7F);
      EXPECT_LE(re.fit, 1.0F);
      EXPECT_NEAR(re.inner_level, 0.5F, 0.25F);
    }
  }
  EXPECT_GE(measured, 14);
}

TEST_F(RadiusEstimatorTest, RadiusDoesNotDependOnContrastOrOffset) {
  // The same render at a third of the contrast (and a grey veil): same radius, same fit.
  const Eigen::Isometry3d pose = render::poseFacingCamera(1.0);
  render::RenderOptions dim;
  dim.contrast = 0.3F;
  const Image<float> a = toFloat(render::renderTarget(target_, cam_, pose));
  const Image<float> b = toFloat(render::renderTarget(target_, cam_, pose, dim));
  const testing::Truth t = testing::projectPatterns(target_, cam_, pose)[0];
  const auto u = static_cast<float>(t.u);
  const auto v = static_cast<float>(t.v);
  const RadiusEstimate ra = est_->estimate(a.view(), fullRect(a), u, v, kMaxRadius);
  const RadiusEstimate rb = est_->estimate(b.view(), fullRect(b), u, v, kMaxRadius);
  EXPECT_NEAR(rb.radius_px, t.radius_px, 0.08 * t.radius_px);
  EXPECT_NEAR(rb.radius_px, ra.radius_px, 0.03F * ra.radius_px);
  EXPECT_GT(rb.fit, 0.7F);
}

TEST_F(RadiusEstimatorTest, RejectsAPlainBlackDisc) {
  // Black disc of radius 40 px on white paper: it excites the outer band only.
  Image<float> img(240, 200, 230.0F);
  const float cx = 120.3F;
  const float cy = 99.6F;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (std::hypot(static_cast<float>(x) - cx, static_cast<float>(y) - cy) <= 40.0F)
        img.at(x, y) = 25.0F;
  const RadiusEstimate re = est_->estimate(img.view(), fullRect(img), cx, cy, kMaxRadius);
  std::printf("[radius] black disc r=40: radius %.2f fit %.3f inner_level %.3f\n",
              double{re.radius_px}, double{re.fit}, double{re.inner_level});
  EXPECT_TRUE(re.fit < 0.6F || re.radius_px == 0.0F)
      << "radius " << re.radius_px << " fit " << re.fit << " inner " << re.inner_level;
}

TEST_F(RadiusEstimatorTest, RejectsAUniformImage) {
  for (const float level : {0.0F, 128.0F, 255.0F}) {
    const Image<float> img(160, 120, level);
    const RadiusEstimate re = est_->estimate(img.view(), fullRect(img), 80.0F, 60.0F, kMaxRadius);
    EXPECT_TRUE(re.fit < 0.6F || re.radius_px == 0.0F)
        << "level " << level << ": radius " << re.radius_px << " fit " << re.fit;
    EXPECT_TRUE(std::isfinite(re.radius_px));
  }
}

// A pattern whose centre is 1.1 R from the frame's edge: 2 of the 16 rays leave the frame
// before 1.25 R (the paper margin), the other 14 see the whole pattern. Like a ray crossing an
// occluder, the cut rays should be outvoted; the radius is still the one the 14 rays see.
// (Centres 1.3 R from the edge, where every ray fits, for comparison.)
TEST_F(RadiusEstimatorTest, PatternNearTheFrameEdgeKeepsItsRadius) {
  for (const double edge_dist_px : {55.0, 65.0}) {
    for (const bool left : {true, false}) {
      // Range 1 m: large R = 50 px at u = (target offset) - 0 px; put it edge_dist_px from
      // the left or right edge.
      const double u = left ? edge_dist_px : cam_.width - 1 - edge_dist_px;
      const double ox = (u - cam_.cx) / cam_.fx;
      const Eigen::Isometry3d pose = render::poseFacingCamera(1.0, 0.0, 0.0, ox, 0.0);
      const testing::Truth t = testing::projectPatterns(target_, cam_, pose)[0];
      ASSERT_NEAR(t.u, u, 1e-6);
      const Image<float> img = toFloat(render::renderTarget(target_, cam_, pose));
      const RadiusEstimate re = est_->estimate(img.view(), fullRect(img), static_cast<float>(t.u),
                                               static_cast<float>(t.v), kMaxRadius);
      SCOPED_TRACE(::testing::Message()
                   << (left ? "left" : "right") << " edge, centre " << edge_dist_px
                   << " px from it, true r " << t.radius_px << ": got r " << re.radius_px << " fit "
                   << re.fit << " inner " << re.inner_level);
      EXPECT_NEAR(re.radius_px, t.radius_px, 0.08 * t.radius_px);
      EXPECT_GT(re.fit, 0.7F);
    }
  }
}

// `valid` cuts most rays short: the estimator must read nothing outside it. Pixels outside
// `valid` are NaN (any read of them would poison the sums), and under ASan a second run on a
// tight copy (stride == width) turns any read outside into a heap overflow report.
TEST_F(RadiusEstimatorTest, SmallValidRegionReadsNothingOutsideIt) {
  const Eigen::Isometry3d pose = render::poseFacingCamera(0.8);  // large r = 62.5 px
  const Image<float> img = toFloat(render::renderTarget(target_, cam_, pose));
  const testing::Truth t = testing::projectPatterns(target_, cam_, pose)[0];
  const auto u = static_cast<float>(t.u);
  const auto v = static_cast<float>(t.v);
  const int ix = static_cast<int>(std::lround(t.u));
  const int iy = static_cast<int>(std::lround(t.v));
  for (const int half : {2, 8, 16, 31, 50}) {
    const Rect valid{ix - half, iy - half, 2 * half, 2 * half};
    Image<float> poisoned(img.width(), img.height(), std::numeric_limits<float>::quiet_NaN());
    for (int y = valid.y; y < valid.bottom(); ++y)
      for (int x = valid.x; x < valid.right(); ++x) poisoned.at(x, y) = img.at(x, y);
    const RadiusEstimate re = est_->estimate(poisoned.view(), valid, u, v, kMaxRadius);
    std::printf("[radius] valid %dx%d around r=%.1f: radius %.2f fit %.3f inner %.3f\n",
                valid.width, valid.height, t.radius_px, double{re.radius_px}, double{re.fit},
                double{re.inner_level});
    EXPECT_TRUE(std::isfinite(re.radius_px)) << half;
    EXPECT_TRUE(std::isfinite(re.fit)) << half;
    EXPECT_TRUE(std::isfinite(re.inner_level)) << half;
    // No measurement, or one no larger than what the rays could see (1.25 R fits in `half`).
    const bool none = re.fit == -1.0F || re.radius_px == 0.0F;
    EXPECT_TRUE(none || re.radius_px <= static_cast<float>(half) * std::sqrt(2.0F) / 1.25F + 1.0F)
        << "half " << half << ": radius " << re.radius_px << " fit " << re.fit;
    EXPECT_GE(re.fit, -1.0F);
    EXPECT_LE(re.fit, 1.0F);

    // Tight copy: the valid region is the whole allocation (width a multiple of 16 floats, so
    // no padding hides an overrun from ASan).
    const int w = (valid.width + 15) / 16 * 16;
    Image<float> tight(w, valid.height, 0.0F);
    ASSERT_EQ(tight.stride(), w);
    for (int y = 0; y < valid.height; ++y)
      for (int x = 0; x < valid.width; ++x) tight.at(x, y) = img.at(valid.x + x, valid.y + y);
    const RadiusEstimate rt = est_->estimate(tight.view(), Rect{0, 0, valid.width, valid.height},
                                             u - static_cast<float>(valid.x),
                                             v - static_cast<float>(valid.y), kMaxRadius);
    // Same samples up to the rounding of the shifted centre.
    EXPECT_NEAR(rt.radius_px, re.radius_px, 1e-3F * (1.0F + re.radius_px)) << half;
    EXPECT_NEAR(rt.fit, re.fit, 1e-3F) << half;
  }
  // Centre outside the valid region altogether.
  const RadiusEstimate out = est_->estimate(img.view(), Rect{0, 0, 50, 50}, u, v, kMaxRadius);
  EXPECT_TRUE(out.fit == -1.0F || out.radius_px == 0.0F);
}

}  // namespace
}  // namespace ssl::detect
