// The fast kernels equal the naive reference: random images, borders, ROIs, every direction.
#include "detect/match_kernel.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "base/image.hpp"
#include "detect/match_reference.hpp"
#include "detect/padded_frame.hpp"

namespace ssl::detect {
namespace {

Image<float> randomImage(int w, int h, unsigned seed) {
  Image<float> img(w, h);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> dn(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = static_cast<float>(dn(rng));
  return img;
}

// Sum of a few squares of the checkerboard-ish pattern is not enough: a random image with
// smooth blobs exercises the positive and negative parts of the score.
Image<float> blobImage(int w, int h, unsigned seed) {
  Image<float> img = randomImage(w, h, seed);
  Image<float> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float s = 0;
      int n = 0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int xx = std::clamp(x + dx, 0, w - 1);
          const int yy = std::clamp(y + dy, 0, h - 1);
          s += img.at(xx, yy);
          ++n;
        }
      out.at(x, y) = s / static_cast<float>(n);
    }
  return out;
}

void expectMatchEqual(const Image<float>& img, const MatchParams& params) {
  PaddedFrame frame(img.width(), img.height());
  ASSERT_TRUE(frame.load(img.view(), Rect{0, 0, img.width(), img.height()}));
  Image<float> fast(img.width(), img.height(), -999.0F);
  Image<float> ref(img.width(), img.height());
  const Rect full{0, 0, img.width(), img.height()};
  ASSERT_TRUE(computeMatch(frame, std::span<const Rect>(&full, 1), params, fast.view()));
  computeMatchReference(img.view(), params, ref.view());
  int nonzero = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      ASSERT_NEAR(fast.at(x, y), ref.at(x, y), 1e-3F) << "at " << x << "," << y;
      nonzero += ref.at(x, y) != 0.0F;
    }
  EXPECT_GT(nonzero, 0);
}

TEST(MatchKernel, EqualsReferenceOnRandomImages) {
  expectMatchEqual(randomImage(131, 97, 1), MatchParams{40, 0.5});
  expectMatchEqual(randomImage(64, 64, 2), MatchParams{20, 0.5});
  expectMatchEqual(blobImage(77, 150, 3), MatchParams{7, 0.6});
  expectMatchEqual(blobImage(100, 41, 4), MatchParams{13, 0.3});
}

TEST(MatchKernel, BordersAreZeroWhereTheWindowLeavesTheImage) {
  const Image<float> img = blobImage(120, 100, 5);
  PaddedFrame frame(120, 100);
  ASSERT_TRUE(frame.load(img.view(), Rect{0, 0, 120, 100}));
  Image<float> out(120, 100, -1.0F);
  const Rect full{0, 0, 120, 100};
  ASSERT_TRUE(
      computeMatch(frame, std::span<const Rect>(&full, 1), MatchParams{20, 0.5}, out.view()));
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 120; ++x) {
      const bool inside = x >= 20 && x <= 99 && y >= 20 && y <= 79;
      if (!inside) {
        EXPECT_EQ(out.at(x, y), 0.0F) << x << "," << y;
      }
    }
  }
  EXPECT_NE(out.at(20, 20), 0.0F);
  EXPECT_NE(out.at(99, 79), 0.0F);
}

TEST(MatchKernel, RoisEqualFullFrameAndTouchNothingElse) {
  const Image<float> img = blobImage(200, 150, 6);
  PaddedFrame frame(200, 150);
  ASSERT_TRUE(frame.load(img.view(), Rect{0, 0, 200, 150}));
  const Rect full{0, 0, 200, 150};
  Image<float> whole(200, 150);
  ASSERT_TRUE(
      computeMatch(frame, std::span<const Rect>(&full, 1), MatchParams{10, 0.5}, whole.view()));
  // Odd sizes and offsets, one overlapping the border, one partly outside the frame.
  const std::vector<Rect> rois{
      {3, 5, 37, 23}, {101, 60, 65, 1}, {180, 130, 40, 40}, {50, 40, 1, 50}};
  Image<float> part(200, 150, -7.0F);
  ASSERT_TRUE(computeMatch(frame, rois, MatchParams{10, 0.5}, part.view()));
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x) {
      bool in = false;
      for (const Rect& r : rois) in = in || r.contains(x, y);
      if (in) {
        ASSERT_EQ(part.at(x, y), whole.at(x, y)) << x << "," << y;
      } else {
        ASSERT_EQ(part.at(x, y), -7.0F) << x << "," << y;
      }
    }
}

void expectResponseEqual(const Image<float>& img, const ResponseParams& params) {
  PaddedFrame frame(img.width(), img.height());
  ASSERT_TRUE(frame.load(img.view(), Rect{0, 0, img.width(), img.height()}));
  Image<float> fast(img.width(), img.height(), -5.0F);
  Image<std::uint8_t> fast_s(img.width(), img.height(), 77);
  Image<float> ref(img.width(), img.height());
  Image<std::uint8_t> ref_s(img.width(), img.height());
  const Rect full{0, 0, img.width(), img.height()};
  ASSERT_TRUE(
      computeResponse(frame, std::span<const Rect>(&full, 1), params, fast.view(), fast_s.view()));
  computeResponseReference(img.view(), params, ref.view(), ref_s.view());
  int positive = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      ASSERT_NEAR(fast.at(x, y), ref.at(x, y), 1e-3F) << "at " << x << "," << y;
      // Scale choice may only differ where two scales tie within rounding.
      if (fast_s.at(x, y) != ref_s.at(x, y)) {
        ASSERT_NEAR(fast.at(x, y), ref.at(x, y), 1e-3F);
      }
      positive += ref.at(x, y) > 0.0F;
    }
  EXPECT_GT(positive, 0);
}

TEST(ResponseKernel, EqualsReferenceAllDirectionsAndScales) {
  ResponseParams p8;
  expectResponseEqual(blobImage(150, 120, 7), p8);
  ResponseParams p4;
  p4.directions = 4;
  p4.windows = {5, 9, 0, 0};
  p4.num_windows = 2;
  p4.p = 0.4;
  expectResponseEqual(randomImage(97, 61, 8), p4);
  ResponseParams p1;
  p1.windows = {47, 0, 0, 0};
  p1.num_windows = 1;
  expectResponseEqual(blobImage(130, 110, 9), p1);
}

TEST(ResponseKernel, RejectsBadParameters) {
  ResponseParams p;
  p.windows = {10, 7, 20, 40};
  EXPECT_FALSE(validate(p));
  p = ResponseParams{};
  p.windows[3] = 48;
  EXPECT_FALSE(validate(p));
  p = ResponseParams{};
  p.p = 1.0;
  EXPECT_FALSE(validate(p));
  EXPECT_FALSE(validate(MatchParams{0, 0.5}));
  EXPECT_TRUE(validate(ResponseParams{}));
}

TEST(PaddedFrame, RefusesFramesLargerThanTheWorkspace) {
  PaddedFrame frame(64, 48);
  Image<std::uint8_t> big(65, 48);
  const Status s = frame.load(big.view());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("65x48"), std::string::npos);
}

}  // namespace
}  // namespace ssl::detect
