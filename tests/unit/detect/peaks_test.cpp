// findPeaks: sub-pixel centres of known bumps, ordering, threshold, plateaus, borders, capacity.
#include "detect/peaks.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "base/image.hpp"

namespace ssl::detect {
namespace {

struct Bump {
  double x;
  double y;
  double amplitude;
  double sigma;
};

// Sum of Gaussian bumps (a sampled map: value at pixel centre (x, y)).
Image<float> bumpMap(int w, int h, const std::vector<Bump>& bumps) {
  Image<float> m(w, h, 0.0F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double v = 0.0;
      for (const Bump& b : bumps) {
        const double dx = x - b.x;
        const double dy = y - b.y;
        v += b.amplitude * std::exp(-(dx * dx + dy * dy) / (2.0 * b.sigma * b.sigma));
      }
      m.at(x, y) = static_cast<float>(v);
    }
  return m;
}

const std::vector<Bump> kBumps{{40.3, 22.7, 0.9, 2.0},
                               {12.6, 50.2, 0.7, 2.5},
                               {70.6, 60.45, 0.5, 2.0},
                               {85.2, 15.1, 0.3, 1.8}};

TEST(Peaks, FindsGaussianBumpsAtSubPixelPositionsStrongestFirst) {
  const Image<float> m = bumpMap(100, 80, kBumps);
  std::array<Peak, 16> out{};
  const int n = findPeaks(m.view(), Rect{0, 0, 100, 80}, 0.1F, 3, out);
  ASSERT_EQ(n, 4);
  for (int i = 0; i < 4; ++i) {
    const Bump& b = kBumps[static_cast<std::size_t>(i)];  // kBumps is strongest first
    const Peak& p = out[static_cast<std::size_t>(i)];
    EXPECT_NEAR(p.x, b.x, 0.1) << "bump " << i;
    EXPECT_NEAR(p.y, b.y, 0.1) << "bump " << i;
    EXPECT_EQ(p.ix, static_cast<int>(std::lround(b.x))) << "bump " << i;
    EXPECT_EQ(p.iy, static_cast<int>(std::lround(b.y))) << "bump " << i;
    EXPECT_FLOAT_EQ(p.value, m.at(p.ix, p.iy));
    if (i > 0) {
      EXPECT_GT(out[static_cast<std::size_t>(i - 1)].value, p.value);
    }
  }
}

TEST(Peaks, ThresholdExcludesWeakerPeaks) {
  const Image<float> m = bumpMap(100, 80, kBumps);
  std::array<Peak, 16> out{};
  // Between the 0.5 and 0.7 bumps.
  const int n = findPeaks(m.view(), Rect{0, 0, 100, 80}, 0.6F, 3, out);
  ASSERT_EQ(n, 2);
  EXPECT_NEAR(out[0].x, 40.3, 0.1);
  EXPECT_NEAR(out[1].x, 12.6, 0.1);
  // Above every bump: nothing.
  EXPECT_EQ(findPeaks(m.view(), Rect{0, 0, 100, 80}, 0.95F, 3, out), 0);
  // The threshold is inclusive (>=): exactly the peak value still counts.
  const float top = m.at(40, 23);
  EXPECT_EQ(findPeaks(m.view(), Rect{0, 0, 100, 80}, top, 3, out), 1);
}

TEST(Peaks, PlateauGivesExactlyOnePeak) {
  Image<float> m(60, 50, 0.0F);
  for (int y = 20; y < 24; ++y)
    for (int x = 30; x < 35; ++x) m.at(x, y) = 0.8F;  // 5 x 4 flat top
  std::array<Peak, 8> out{};
  const int n = findPeaks(m.view(), Rect{0, 0, 60, 50}, 0.1F, 3, out);
  ASSERT_EQ(n, 1);
  EXPECT_GE(out[0].ix, 30);
  EXPECT_LT(out[0].ix, 35);
  EXPECT_GE(out[0].iy, 20);
  EXPECT_LT(out[0].iy, 24);
  EXPECT_FLOAT_EQ(out[0].value, 0.8F);
  // Flat neighbourhood: no sub-pixel shift beyond half a pixel.
  EXPECT_LE(std::abs(out[0].x - static_cast<float>(out[0].ix)), 0.5F);
  EXPECT_LE(std::abs(out[0].y - static_cast<float>(out[0].iy)), 0.5F);

  // Two equal single-pixel maxima further apart than the radius are two peaks.
  Image<float> two(60, 50, 0.0F);
  two.at(10, 10) = 1.0F;
  two.at(20, 10) = 1.0F;
  EXPECT_EQ(findPeaks(two.view(), Rect{0, 0, 60, 50}, 0.5F, 3, out), 2);
  // ... and within the radius, one (ties: the first in raster order).
  two.at(20, 10) = 0.0F;
  two.at(12, 11) = 1.0F;
  ASSERT_EQ(findPeaks(two.view(), Rect{0, 0, 60, 50}, 0.5F, 3, out), 1);
  EXPECT_EQ(out[0].ix, 10);
  EXPECT_EQ(out[0].iy, 10);
}

TEST(Peaks, FindsPeaksOnTheMapCornerAndEdges) {
  // Maxima on the map's corners and edges: bumps centred on or just inside them.
  const std::vector<Bump> bumps{
      {0.3, 0.2, 0.9, 2.0}, {48.8, 38.9, 0.8, 2.0}, {25.3, 0.0, 0.7, 2.0}, {0.0, 20.0, 0.6, 2.0}};
  const Image<float> m = bumpMap(50, 40, bumps);
  std::array<Peak, 8> out{};
  ASSERT_EQ(findPeaks(m.view(), Rect{0, 0, 50, 40}, 0.3F, 3, out), 4);
  const std::array<std::array<int, 2>, 4> pixel{{{0, 0}, {49, 39}, {25, 0}, {0, 20}}};
  for (std::size_t i = 0; i < 4; ++i) {
    const Peak& p = out[i];
    EXPECT_EQ(p.ix, pixel[i][0]) << "bump " << i;
    EXPECT_EQ(p.iy, pixel[i][1]) << "bump " << i;
    // Where both neighbours exist the fit is as good as inside the map.
    if (p.ix > 0 && p.ix < 49) {
      EXPECT_NEAR(p.x, bumps[i].x, 0.1) << "bump " << i;
    }
    // Where one is missing the refinement has no data beyond the map: it must not move the
    // centre off the map, nor further from the truth than no refinement would (< 0.5 px).
    EXPECT_GE(p.x, 0.0F) << "bump " << i;
    EXPECT_LE(p.x, 49.0F) << "bump " << i;
    EXPECT_GE(p.y, 0.0F) << "bump " << i;
    EXPECT_LE(p.y, 39.0F) << "bump " << i;
    EXPECT_LT(std::abs(double{p.x} - bumps[i].x), 0.5) << "bump " << i << " x " << p.x;
    EXPECT_LT(std::abs(double{p.y} - bumps[i].y), 0.5) << "bump " << i << " y " << p.y;
  }
}

TEST(Peaks, FindsThePeakOnARegionBorder) {
  // A region whose left border cuts a bump's slope: the maximum inside is on the border.
  const Image<float> slope = bumpMap(60, 50, {{30.0, 25.0, 1.0, 4.0}});
  std::array<Peak, 4> out{};
  const Rect region{34, 10, 20, 30};
  ASSERT_EQ(findPeaks(slope.view(), region, 0.1F, 3, out), 1);
  EXPECT_EQ(out[0].ix, 34);
  EXPECT_EQ(out[0].iy, 25);
  EXPECT_NEAR(out[0].y, 25.0, 0.1);
  // Nothing is known left of the region: the centre must stay inside it.
  EXPECT_GE(out[0].x, 34.0F);
}

TEST(Peaks, RegionRestrictionIgnoresValuesOutsideIt) {
  Image<float> m = bumpMap(80, 60, {{30.4, 30.2, 0.6, 2.0}});
  // A larger value just outside the region (which starts at x = 26), within the radius.
  m.at(25, 30) = 5.0F;
  // And a larger peak well outside.
  m.at(70, 10) = 9.0F;
  std::array<Peak, 8> out{};
  const Rect region{26, 20, 20, 20};
  ASSERT_EQ(findPeaks(m.view(), region, 0.1F, 6, out), 1);
  EXPECT_NEAR(out[0].x, 30.4, 0.1);
  EXPECT_NEAR(out[0].y, 30.2, 0.1);
  // Over the whole map the outside values are the peaks, and the 5.0 spike suppresses the
  // bump within its radius.
  const int n = findPeaks(m.view(), Rect{0, 0, 80, 60}, 0.1F, 6, out);
  ASSERT_EQ(n, 2);
  EXPECT_EQ(out[0].ix, 70);
  EXPECT_EQ(out[1].ix, 25);
  // A region partly outside the map is clipped to it.
  EXPECT_EQ(findPeaks(m.view(), Rect{60, -10, 40, 40}, 0.1F, 3, out), 1);
  EXPECT_EQ(out[0].ix, 70);
  // An empty region finds nothing.
  EXPECT_EQ(findPeaks(m.view(), Rect{10, 10, 0, 5}, 0.1F, 3, out), 0);
}

TEST(Peaks, CapacityKeepsTheStrongestAndCountsAll) {
  // 10 isolated spikes with distinct values, inserted in an order unrelated to strength.
  Image<float> m(120, 20, 0.0F);
  const std::array<float, 10> values{0.3F, 0.9F, 0.1F, 0.7F, 0.5F, 0.95F, 0.2F, 0.6F, 0.8F, 0.4F};
  for (int i = 0; i < 10; ++i) m.at(5 + 11 * i, 10) = values[static_cast<std::size_t>(i)];
  std::array<Peak, 3> out{};
  const int n = findPeaks(m.view(), Rect{0, 0, 120, 20}, 0.05F, 3, out);
  EXPECT_EQ(n, 10);
  EXPECT_FLOAT_EQ(out[0].value, 0.95F);
  EXPECT_FLOAT_EQ(out[1].value, 0.9F);
  EXPECT_FLOAT_EQ(out[2].value, 0.8F);
  EXPECT_EQ(out[0].ix, 5 + 11 * 5);
  EXPECT_EQ(out[1].ix, 5 + 11 * 1);
  EXPECT_EQ(out[2].ix, 5 + 11 * 8);
  // Zero capacity: still counts.
  EXPECT_EQ(findPeaks(m.view(), Rect{0, 0, 120, 20}, 0.05F, 3, std::span<Peak>()), 10);
  // Capacity 1 keeps the single strongest.
  std::array<Peak, 1> one{};
  EXPECT_EQ(findPeaks(m.view(), Rect{0, 0, 120, 20}, 0.05F, 3, one), 10);
  EXPECT_FLOAT_EQ(one[0].value, 0.95F);
}

}  // namespace
}  // namespace ssl::detect
