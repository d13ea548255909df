// Tests of the target renderer: projection, scale, sampling, noise and water models.
#include "render/target_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <set>
#include <span>
#include <vector>

namespace ssl::render {
namespace {

constexpr float kMidDn = 127.5F;

// Independent pinhole projection of target-frame point (x, y, 0).
Eigen::Vector2d project(const PinholeIntrinsics& cam, const Eigen::Isometry3d& T, double x_m,
                        double y_m) {
  const Eigen::Vector3d p = T * Eigen::Vector3d(x_m, y_m, 0.0);
  return {cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy};
}

int pixelAt(const Image<std::uint8_t>& img, const Eigen::Vector2d& uv) {
  const int x = static_cast<int>(std::lround(uv.x()));
  const int y = static_cast<int>(std::lround(uv.y()));
  EXPECT_TRUE(x >= 0 && x < img.width() && y >= 0 && y < img.height()) << uv.transpose();
  if (x < 0 || x >= img.width() || y < 0 || y >= img.height()) return -1;
  return img.at(x, y);
}

// Point at `frac` * R from the centre of `pat` in direction `angle_rad`, target frame.
Eigen::Vector2d onPattern(const Pattern& pat, double frac, double angle_rad) {
  return pat.centre_m +
         frac * pat.radius_m * Eigen::Vector2d(std::cos(angle_rad), std::sin(angle_rad));
}

TEST(SheetReflectance, InkPaperAndOffSheet) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const Pattern& large = *t.largePattern();
  EXPECT_EQ(sheetReflectance(t, large.centre_m.x() + 0.85 * large.radius_m, large.centre_m.y()),
            0.0F);
  EXPECT_EQ(sheetReflectance(t, large.centre_m.x() + 0.6 * large.radius_m, large.centre_m.y()),
            1.0F);
  EXPECT_EQ(sheetReflectance(t, large.centre_m.x() + 0.4 * large.radius_m, large.centre_m.y()),
            0.0F);
  EXPECT_EQ(sheetReflectance(t, 0.0, 0.12), 1.0F);
  EXPECT_EQ(sheetReflectance(t, 0.2, 0.0), -1.0F);
  EXPECT_EQ(sheetReflectance(t, 0.0, -0.3), -1.0F);
}

TEST(RenderTarget, PatternsProjectWherePinholeSays) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  const Eigen::Isometry3d T = poseFacingCamera(0.8, 0.3, 0.4, 0.02, -0.01);
  const Image<std::uint8_t> img = renderTarget(t, cam, T);
  ASSERT_EQ(img.width(), cam.width);
  ASSERT_EQ(img.height(), cam.height);
  for (const Pattern& pat : t.patterns) {
    for (int k = 0; k < 8; ++k) {
      const double a = k * std::numbers::pi / 4.0;
      // Outer band (sqrt(p) R .. R) is ink, the next one in (p R .. sqrt(p) R) is paper, and
      // just outside the pattern (between it and the sheet edge) is paper.
      const Eigen::Vector2d ink = onPattern(pat, 0.85, a);
      const Eigen::Vector2d paper = onPattern(pat, 0.6, a);
      const Eigen::Vector2d outside = onPattern(pat, 1.08, a);
      EXPECT_LT(pixelAt(img, project(cam, T, ink.x(), ink.y())), kMidDn) << toString(pat.role) << k;
      EXPECT_GT(pixelAt(img, project(cam, T, paper.x(), paper.y())), kMidDn)
          << toString(pat.role) << k;
      EXPECT_GT(pixelAt(img, project(cam, T, outside.x(), outside.y())), kMidDn)
          << toString(pat.role) << k;
    }
  }
}

class LargeRadius : public ::testing::TestWithParam<double> {};

// Sub-pixel position of the ink -> paper edge on `row`, scanning right (dir 1) or left (-1)
// from x_start; a straddling pixel's value gives the ink fraction it covers.
double edgeAlongRow(const Image<std::uint8_t>& img, int row, int x_start, int dir, float ink,
                    float paper) {
  for (int x = x_start; x >= 0 && x < img.width(); x += dir) {
    const float v = img.at(x, row);
    if (v > ink + 0.5F) {
      const double f = (paper - v) / (paper - ink);
      return x - dir * 0.5 + dir * f;
    }
  }
  return -1.0;
}

TEST_P(LargeRadius, IsFxROverRange) {
  const double range_m = GetParam();
  const TargetGeometry t = TargetGeometry::defaultA3();
  const Pattern& large = *t.largePattern();
  PinholeIntrinsics cam;
  // Put the large pattern's centre on a pixel row so the row is a diameter.
  const double v = cam.cy + cam.fy * large.centre_m.y() / range_m;
  cam.cy += std::round(v) - v;
  const int row = static_cast<int>(std::lround(cam.cy + cam.fy * large.centre_m.y() / range_m));
  RenderOptions opt;
  opt.supersample = 8;
  const Image<std::uint8_t> img = renderTarget(t, cam, poseFacingCamera(range_m), opt);
  const double expected_px = cam.fx * large.radius_m / range_m;
  const double u = cam.cx;
  const int start_r = static_cast<int>(u + 0.8 * expected_px);
  const int start_l = static_cast<int>(std::ceil(u - 0.8 * expected_px));
  const double right = edgeAlongRow(img, row, start_r, 1, opt.ink_dn, opt.paper_dn);
  const double left = edgeAlongRow(img, row, start_l, -1, opt.ink_dn, opt.paper_dn);
  EXPECT_NEAR(right - u, expected_px, 0.1);
  EXPECT_NEAR(u - left, expected_px, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Ranges, LargeRadius, ::testing::Values(1.0, 1.3, 2.0, 3.7));

TEST(RenderTarget, SupersamplingGivesIntermediateGreysOnEdges) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  const Eigen::Isometry3d T = poseFacingCamera(1.0, 0.2, 0.3);
  RenderOptions opt;
  opt.supersample = 1;
  const Image<std::uint8_t> hard = renderTarget(t, cam, T, opt);
  std::set<int> values;
  for (int y = 0; y < hard.height(); ++y) {
    for (int x = 0; x < hard.width(); ++x) values.insert(hard.at(x, y));
  }
  EXPECT_EQ(values, (std::set<int>{25, 90, 230}));

  opt.supersample = 4;
  const Image<std::uint8_t> soft = renderTarget(t, cam, T, opt);
  int intermediate = 0;
  for (int y = 0; y < soft.height(); ++y) {
    for (int x = 0; x < soft.width(); ++x) {
      const int v = soft.at(x, y);
      if (v > 35 && v < 220 && v != 90) ++intermediate;
    }
  }
  EXPECT_GT(intermediate, 500);
}

double stddev(const Image<std::uint8_t>& img, double* mean_out) {
  double sum = 0.0;
  double sum2 = 0.0;
  const double n = static_cast<double>(img.width()) * img.height();
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      sum += img.at(x, y);
      sum2 += static_cast<double>(img.at(x, y)) * img.at(x, y);
    }
  }
  *mean_out = sum / n;
  return std::sqrt(sum2 / n - *mean_out * *mean_out);
}

bool sameImage(const Image<std::uint8_t>& a, const Image<std::uint8_t>& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      if (a.at(x, y) != b.at(x, y)) return false;
    }
  }
  return true;
}

TEST(RenderTarget, NoiseIsDeterministicWithRequestedSigma) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  // The sheet is far off to the side: the whole frame is flat background.
  const Eigen::Isometry3d T = poseFacingCamera(1.0, 0.0, 0.0, 5.0, 0.0);
  RenderOptions opt;
  opt.noise_sigma_dn = 6.0F;
  opt.seed = 42;
  const Image<std::uint8_t> a = renderTarget(t, cam, T, opt);
  const Image<std::uint8_t> b = renderTarget(t, cam, T, opt);
  EXPECT_TRUE(sameImage(a, b));
  opt.seed = 43;
  const Image<std::uint8_t> c = renderTarget(t, cam, T, opt);
  EXPECT_FALSE(sameImage(a, c));

  double mean = 0.0;
  const double sigma = stddev(a, &mean);
  EXPECT_NEAR(sigma, 6.0, 0.15 * 6.0);
  EXPECT_NEAR(mean, opt.background_dn, 0.5);

  opt.noise_sigma_dn = 0.0F;
  EXPECT_NEAR(stddev(renderTarget(t, cam, T, opt), &mean), 0.0, 1e-9);
}

// Paper minus ink DN measured at points of the large pattern's outer band and of the sheet.
struct InkPaper {
  Eigen::Vector2d ink_m, paper_m;
};
InkPaper inkPaperPoints(const TargetGeometry& t) {
  const Pattern& large = *t.largePattern();
  return {onPattern(large, 0.85, 0.0), Eigen::Vector2d(0.0, 0.12)};
}

TEST(RenderTarget, ContrastScalesPaperInkDifference) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  const Eigen::Isometry3d T = poseFacingCamera(1.0);
  const InkPaper pts = inkPaperPoints(t);
  RenderOptions opt;
  const Image<std::uint8_t> full = renderTarget(t, cam, T, opt);
  opt.contrast = 0.2F;
  const Image<std::uint8_t> faded = renderTarget(t, cam, T, opt);
  const int full_diff = pixelAt(full, project(cam, T, pts.paper_m.x(), pts.paper_m.y())) -
                        pixelAt(full, project(cam, T, pts.ink_m.x(), pts.ink_m.y()));
  const int faded_diff = pixelAt(faded, project(cam, T, pts.paper_m.x(), pts.paper_m.y())) -
                         pixelAt(faded, project(cam, T, pts.ink_m.x(), pts.ink_m.y()));
  EXPECT_NEAR(full_diff, 205, 1);
  EXPECT_NEAR(faded_diff, 0.2 * 205, 2);
  // About mid-grey: the mean of paper and ink does not move.
  const int faded_sum = pixelAt(faded, project(cam, T, pts.paper_m.x(), pts.paper_m.y())) +
                        pixelAt(faded, project(cam, T, pts.ink_m.x(), pts.ink_m.y()));
  EXPECT_NEAR(faded_sum, 255, 2);
}

TEST(RenderTarget, AttenuationFollowsBeerLambertWithRange) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  const InkPaper pts = inkPaperPoints(t);
  RenderOptions opt;
  opt.attenuation_per_m = 0.4F;
  opt.backscatter_dn = 60.0F;
  int previous_diff = 1000;
  for (const double range_m : {1.0, 2.0, 4.0}) {
    const Eigen::Isometry3d T = poseFacingCamera(range_m);
    const Image<std::uint8_t> img = renderTarget(t, cam, T, opt);
    const auto expected = [&](const Eigen::Vector2d& p_m, double dn) {
      const double r = (T * Eigen::Vector3d(p_m.x(), p_m.y(), 0.0)).norm();
      const double tr = std::exp(-static_cast<double>(opt.attenuation_per_m) * r);
      return dn * tr + static_cast<double>(opt.backscatter_dn) * (1.0 - tr);
    };
    const int ink = pixelAt(img, project(cam, T, pts.ink_m.x(), pts.ink_m.y()));
    const int paper = pixelAt(img, project(cam, T, pts.paper_m.x(), pts.paper_m.y()));
    EXPECT_NEAR(ink, expected(pts.ink_m, opt.ink_dn), 1.5) << range_m;
    EXPECT_NEAR(paper, expected(pts.paper_m, opt.paper_dn), 1.5) << range_m;
    EXPECT_LT(paper - ink, previous_diff) << range_m;
    previous_diff = paper - ink;
  }
}

TEST(RenderTarget, BackOfSheetIsNotDrawn) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  RenderOptions opt;
  const auto countNonBackground = [&](const Image<std::uint8_t>& img) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y) {
      for (int x = 0; x < img.width(); ++x) n += img.at(x, y) != 90 ? 1 : 0;
    }
    return n;
  };
  EXPECT_GT(countNonBackground(renderTarget(t, cam, poseFacingCamera(1.0), opt)), 10000);
  // Flipped about its x axis: the camera faces the blank back of the sheet.
  EXPECT_EQ(
      countNonBackground(renderTarget(t, cam, poseFacingCamera(1.0, 0.0, std::numbers::pi), opt)),
      0);
  EXPECT_EQ(countNonBackground(renderTarget(t, cam, poseFacingCamera(1.0, 0.5, 2.0), opt)), 0);
  // Edge-on and behind the camera: nothing drawn, nothing crashes.
  EXPECT_EQ(countNonBackground(
                renderTarget(t, cam, poseFacingCamera(1.0, 0.0, std::numbers::pi / 2.0), opt)),
            0);
  EXPECT_EQ(countNonBackground(renderTarget(t, cam, poseFacingCamera(-1.0), opt)), 0);
}

TEST(RenderTarget, BackgroundImageShowsOffTheSheet) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  Image<std::uint8_t> bg(64, 48);
  for (int y = 0; y < bg.height(); ++y) {
    for (int x = 0; x < bg.width(); ++x) bg.at(x, y) = static_cast<std::uint8_t>(2 * x + y);
  }
  RenderOptions opt;
  opt.background_image = bg.view();
  const Eigen::Isometry3d T = poseFacingCamera(1.0);
  const Image<std::uint8_t> img = renderTarget(t, cam, T, opt);
  // The sheet spans about +-74 px horizontally about cx: columns < 200 and > 440 are
  // background, resampled bilinearly (exact for a linear ramp, clamped at the borders).
  for (const int y : {0, 100, 239, 400, 479}) {
    for (const int x : {0, 5, 100, 199, 450, 600, 639}) {
      const double bx = std::clamp((x + 0.5) * 64.0 / 640.0 - 0.5, 0.0, 63.0);
      const double by = std::clamp((y + 0.5) * 48.0 / 480.0 - 0.5, 0.0, 47.0);
      EXPECT_NEAR(img.at(x, y), 2.0 * bx + by, 1.0) << x << "," << y;
    }
  }
  const InkPaper pts = inkPaperPoints(t);
  EXPECT_EQ(pixelAt(img, project(cam, T, pts.paper_m.x(), pts.paper_m.y())), 230);
  EXPECT_EQ(pixelAt(img, project(cam, T, pts.ink_m.x(), pts.ink_m.y())), 25);
}

// Other sheets (scenario E's false targets) are drawn at their own poses; the nearest printed
// face wins; without them the render is the target's alone, bit for bit.
TEST(RenderTarget, OtherSheetsAreDrawnNearestFirst) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  RenderOptions opt;
  opt.supersample = 1;
  const Eigen::Isometry3d T = poseFacingCamera(2.0);
  const Image<std::uint8_t> alone = renderTarget(t, cam, T, opt);
  // A blank sheet (no patterns) at 1 m, 0.05 m square, in front of the large pattern's centre.
  TargetGeometry blank;
  blank.patterns.clear();
  blank.sheet = Sheet{0.05, 0.05, Eigen::Vector2d::Zero()};
  const Eigen::Vector3d c_cam =
      T * Eigen::Vector3d(t.largePattern()->centre_m.x(), t.largePattern()->centre_m.y(), 0.0);
  const SceneSheet in_front{&blank, SheetTexture::kSelfSimilar, 0.0,
                            poseFacingCamera(1.0, 0.0, 0.0, c_cam.x() / 2.0, c_cam.y() / 2.0)};
  opt.other_sheets = std::span<const SceneSheet>(&in_front, 1);
  const Image<std::uint8_t> occluded = renderTarget(t, cam, T, opt);
  const Eigen::Vector2d uv =
      project(cam, T, t.largePattern()->centre_m.x(), t.largePattern()->centre_m.y());
  EXPECT_EQ(pixelAt(alone, uv), 25);      // the large pattern's ink centre...
  EXPECT_EQ(pixelAt(occluded, uv), 230);  // ...hidden by the paper in front
  // Behind the target (3 m, same line of sight), the same sheet is hidden: identical image.
  const SceneSheet behind{&blank, SheetTexture::kSelfSimilar, 0.0,
                          poseFacingCamera(3.0, 0.0, 0.0, 1.5 * c_cam.x(), 1.5 * c_cam.y())};
  opt.other_sheets = std::span<const SceneSheet>(&behind, 1);
  const Image<std::uint8_t> hidden = renderTarget(t, cam, T, opt);
  int differ = 0;
  for (int y = 0; y < alone.height(); ++y) {
    for (int x = 0; x < alone.width(); ++x) differ += hidden.at(x, y) != alone.at(x, y) ? 1 : 0;
  }
  EXPECT_EQ(differ, 0);
  // Seen from behind, a sheet is not drawn.
  const SceneSheet back{
      &blank, SheetTexture::kSelfSimilar, 0.0,
      poseFacingCamera(1.0, 0.0, std::numbers::pi, c_cam.x() / 2.0, c_cam.y() / 2.0)};
  opt.other_sheets = std::span<const SceneSheet>(&back, 1);
  EXPECT_EQ(pixelAt(renderTarget(t, cam, T, opt), uv), 25);
}

// The ring texture: concentric rings of constant width (ink at the centre), unlike the
// self-similar bands whose widths halve inwards.
TEST(RenderTarget, RingTextureHasRingsOfConstantWidth) {
  TargetGeometry disc;
  disc.patterns = {Pattern{PatternRole::kLarge, 0.1, Eigen::Vector2d::Zero()}};
  disc.sheet = Sheet{0.25, 0.25, Eigen::Vector2d::Zero()};
  const PinholeIntrinsics cam;
  RenderOptions opt;
  opt.supersample = 1;
  const SceneSheet rings{&disc, SheetTexture::kRings, 0.02, poseFacingCamera(0.5)};
  opt.other_sheets = std::span<const SceneSheet>(&rings, 1);
  // The target itself far behind, out of the way.
  const Image<std::uint8_t> img =
      renderTarget(TargetGeometry::defaultA3(), cam, poseFacingCamera(50.0, 0.0, 0.0, 30.0), opt);
  // Along the centre row from the centre outwards: 1 px = 1 mm at 0.5 m (f = 500 px). Ink on
  // [0, 10) mm, paper on [10, 20), ... : 5 ink rings up to the 100 mm radius, paper beyond.
  const int cy = 240;
  std::vector<int> run_lengths;
  int run = 0;
  bool ink = true;
  for (int x = 320; x < 320 + 100; ++x) {
    const bool is_ink = img.at(x, cy) < 128;
    if (is_ink != ink) {
      run_lengths.push_back(run);
      run = 0;
      ink = is_ink;
    }
    ++run;
  }
  run_lengths.push_back(run);
  ASSERT_EQ(run_lengths.size(), 10U);
  for (std::size_t i = 1; i + 1 < run_lengths.size(); ++i) EXPECT_NEAR(run_lengths[i], 10, 1) << i;
  EXPECT_GT(img.at(320 + 110, cy), 200);  // paper between the rings' edge and the sheet's
}

TEST(RenderTarget, SpotlightDarkensTheCorners) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  RenderOptions opt;
  opt.spot_falloff = 0.5F;
  opt.spot_x = 319.5F;
  opt.spot_y = 239.5F;
  const Image<std::uint8_t> img = renderTarget(t, cam, poseFacingCamera(1.0, 0.0, 0.0, 5.0), opt);
  EXPECT_NEAR(img.at(320, 240), 90, 1);
  const double r = std::hypot(319.5, 239.5) / std::hypot(320.0, 240.0);
  EXPECT_NEAR(img.at(0, 0), 90.0 * (1.0 - 0.5 * r * r), 1.0);
}

TEST(RenderTarget, BlurSpreadsEdgesAndKeepsFlatAreas) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const PinholeIntrinsics cam;
  const Eigen::Isometry3d T = poseFacingCamera(1.0);
  RenderOptions opt;
  opt.supersample = 1;
  const Image<std::uint8_t> sharp = renderTarget(t, cam, T, opt);
  opt.blur_sigma_px = 2.0F;
  const Image<std::uint8_t> blurred = renderTarget(t, cam, T, opt);
  // Across the large pattern's outer edge on the centre row (see IsFxROverRange).
  const int row = static_cast<int>(std::lround(cam.cy + cam.fy * t.largePattern()->centre_m.y()));
  int sharp_grey = 0;
  int blurred_grey = 0;
  for (int x = 360; x < 380; ++x) {
    sharp_grey += sharp.at(x, row) > 35 && sharp.at(x, row) < 220 ? 1 : 0;
    blurred_grey += blurred.at(x, row) > 35 && blurred.at(x, row) < 220 ? 1 : 0;
  }
  EXPECT_EQ(sharp_grey, 0);
  EXPECT_GE(blurred_grey, 4);
  EXPECT_EQ(blurred.at(10, 10), 90);
  EXPECT_EQ(blurred.at(320, 300), 230);  // paper at (0, 0.121) m
}

TEST(RenderSheet, SizeAndBands) {
  const TargetGeometry t = TargetGeometry::defaultA3();
  const Image<std::uint8_t> img = renderSheet(t, 2.0, 4);
  ASSERT_EQ(img.width(), 594);
  ASSERT_EQ(img.height(), 840);
  const Pattern& large = *t.largePattern();
  const auto toPx = [&](const Eigen::Vector2d& p_m) {
    const Eigen::Vector2d corner =
        t.sheet.centre_m - 0.5 * Eigen::Vector2d(t.sheet.width_m, t.sheet.height_m);
    return Eigen::Vector2d((p_m - corner) * 2000.0 - Eigen::Vector2d(0.5, 0.5));
  };
  for (int k = 0; k < 8; ++k) {
    const double a = k * std::numbers::pi / 4.0;
    EXPECT_EQ(pixelAt(img, toPx(onPattern(large, 0.85, a))), 0) << k;
    EXPECT_EQ(pixelAt(img, toPx(onPattern(large, 0.6, a))), 255) << k;
    EXPECT_EQ(pixelAt(img, toPx(onPattern(large, 1.1, a))), 255) << k;
  }
  EXPECT_EQ(img.at(0, 0), 255);
  EXPECT_EQ(img.at(593, 839), 255);
  EXPECT_TRUE(renderSheet(t, 0.0).empty());
  EXPECT_TRUE(renderSheet(t, -1.0).empty());
  EXPECT_TRUE(renderSheet(t, 1e6).empty());
}

}  // namespace
}  // namespace ssl::render
