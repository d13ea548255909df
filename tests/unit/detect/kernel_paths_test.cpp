// Every compiled kernel path (AVX-512, AVX2, baseline; int16 and float, and the float path's
// p = 1/2 walk) equals the reference, and float equals int16 bit for bit on 8-bit frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "base/image.hpp"
#include "detect/kernel_taps.hpp"
#include "detect/match_kernel.hpp"
#include "detect/match_reference.hpp"
#include "detect/padded_frame.hpp"

namespace ssl::detect {
namespace {

constexpr float kSentinel = -123.0F;
constexpr std::uint8_t kScaleSentinel = 201;

// Random 8-bit image; smoothed (box 5x5) when `smooth`, so patterns of blobs give both signs
// of the score.
Image<std::uint8_t> randomImage8(int w, int h, unsigned seed, bool smooth) {
  Image<std::uint8_t> img(w, h);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> dn(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = static_cast<std::uint8_t>(dn(rng));
  if (!smooth) return img;
  Image<std::uint8_t> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int s = 0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx)
          s += img.at(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1));
      out.at(x, y) = static_cast<std::uint8_t>(s / 25);
    }
  return out;
}

Image<float> toFloat(const Image<std::uint8_t>& img) {
  Image<float> f(img.width(), img.height());
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) f.at(x, y) = static_cast<float>(img.at(x, y));
  return f;
}

struct Case {
  int w;
  int h;
  unsigned seed;
  bool smooth;
};
const std::vector<Case> kCases{
    {131, 97, 11, false}, {64, 40, 12, true}, {200, 150, 13, true}, {77, 129, 14, false}};

std::vector<MatchParams> matchParamsFor(const Case& c) {
  std::vector<MatchParams> ps{{7, 0.6, Arithmetic::kAuto}, {13, 0.3, Arithmetic::kAuto}};
  if (std::min(c.w, c.h) > 2 * 40) ps.push_back({40, 0.5, Arithmetic::kAuto});
  if (std::min(c.w, c.h) > 2 * 47) ps.push_back({47, 0.5, Arithmetic::kAuto});
  return ps;
}

std::vector<ResponseParams> responseParamsFor() {
  std::vector<ResponseParams> ps;
  ps.emplace_back();  // the detector's default: 5 windows, 8 directions
  ResponseParams four;
  four.directions = 4;
  four.windows = {5, 9, 16, 0, 0, 0};
  four.num_windows = 3;
  four.p = 0.4;
  four.noise_floor_dn = 1.5F;
  ps.push_back(four);
  ResponseParams one;
  one.windows = {47, 0, 0, 0, 0, 0};
  one.num_windows = 1;
  ps.push_back(one);
  return ps;
}

Rect kFull(int w, int h) { return Rect{0, 0, w, h}; }

// Restores the default kernel dispatch whatever the test did.
class KernelPaths : public ::testing::Test {
 protected:
  void TearDown() override { limitKernelIsa(""); }

  // Runs `body` once per distinct kernel set this CPU can run.
  template <typename Body>
  void forEachIsa(Body&& body) {
    std::set<std::string> seen;
    for (const char* want : {"avx512", "avx2", "generic"}) {
      const std::string got = limitKernelIsa(want);
      ASSERT_EQ(got, kernelIsa());
      if (!seen.insert(got).second) continue;
      SCOPED_TRACE("isa " + got + " (asked " + want + ")");
      body();
      if (::testing::Test::HasFatalFailure()) return;
    }
    EXPECT_FALSE(seen.empty());
  }
};

TEST_F(KernelPaths, LimitingDispatchNeverWidensIt) {
  const std::string best = limitKernelIsa("");
  const std::string generic = limitKernelIsa("generic");
  EXPECT_EQ(generic, kernelIsa());
  EXPECT_NE(generic, "avx512");
  EXPECT_NE(generic, "avx2");
  const std::string avx2 = limitKernelIsa("avx2");
  EXPECT_NE(avx2, "avx512");
  EXPECT_EQ(limitKernelIsa(""), best);
}

TEST_F(KernelPaths, MatchEqualsReferenceInt16AndFloat) {
  forEachIsa([&] {
    for (const Case& c : kCases) {
      SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h));
      const Image<std::uint8_t> img = randomImage8(c.w, c.h, c.seed, c.smooth);
      const Image<float> imgf = toFloat(img);
      PaddedFrame frame(c.w + 5, c.h + 3);  // workspace larger than the frame
      ASSERT_TRUE(frame.load(img.view()));
      ASSERT_TRUE(frame.hasInt16());
      const Rect full = kFull(c.w, c.h);
      for (MatchParams mp : matchParamsFor(c)) {
        SCOPED_TRACE("window " + std::to_string(mp.window) + " p " + std::to_string(mp.p));
        Image<float> ref(c.w, c.h);
        computeMatchReference(imgf.view(), mp, ref.view());
        Image<float> out16(c.w, c.h, kSentinel);
        Image<float> outf(c.w, c.h, kSentinel);
        mp.arithmetic = Arithmetic::kAuto;
        ASSERT_TRUE(computeMatch(frame, std::span<const Rect>(&full, 1), mp, out16.view()));
        mp.arithmetic = Arithmetic::kFloat;
        ASSERT_TRUE(computeMatch(frame, std::span<const Rect>(&full, 1), mp, outf.view()));
        int nonzero = 0;
        for (int y = 0; y < c.h; ++y)
          for (int x = 0; x < c.w; ++x) {
            ASSERT_NEAR(out16.at(x, y), ref.at(x, y), 1e-3F) << "int16 at " << x << "," << y;
            ASSERT_NEAR(outf.at(x, y), ref.at(x, y), 1e-3F) << "float at " << x << "," << y;
            ASSERT_NEAR(out16.at(x, y), outf.at(x, y), 1e-3F) << "at " << x << "," << y;
            nonzero += ref.at(x, y) != 0.0F;
          }
        EXPECT_GT(nonzero, 0);
      }
    }
  });
}

// The response's scale may differ from the reference's only where the two windows' scores tie.
void expectScaleTies(const Image<float>& imgf, const ResponseParams& rp, const Image<float>& ref,
                     const Image<std::uint8_t>& ref_s, const Image<std::uint8_t>& got_s) {
  std::vector<Image<float>> per_scale;
  for (int s = 0; s < rp.num_windows; ++s) {
    ResponseParams one = rp;
    one.windows = {rp.windows[static_cast<std::size_t>(s)], 0, 0, 0, 0, 0};
    one.num_windows = 1;
    per_scale.emplace_back(imgf.width(), imgf.height());
    Image<std::uint8_t> ignored(imgf.width(), imgf.height());
    computeResponseReference(imgf.view(), one, per_scale.back().view(), ignored.view());
  }
  for (int y = 0; y < imgf.height(); ++y)
    for (int x = 0; x < imgf.width(); ++x) {
      const std::uint8_t g = got_s.at(x, y);
      if (g == ref_s.at(x, y)) continue;
      ASSERT_NE(g, kNoScale) << "fast has no scale at " << x << "," << y;
      ASSERT_LT(g, rp.num_windows) << x << "," << y;
      ASSERT_NEAR(per_scale[g].at(x, y), ref.at(x, y), 1e-3F)
          << "scale " << int{g} << " vs " << int{ref_s.at(x, y)} << " at " << x << "," << y;
    }
}

TEST_F(KernelPaths, ResponseEqualsReferenceInt16AndFloat) {
  forEachIsa([&] {
    for (const Case& c : kCases) {
      SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h));
      const Image<std::uint8_t> img = randomImage8(c.w, c.h, c.seed + 100, c.smooth);
      const Image<float> imgf = toFloat(img);
      PaddedFrame frame(c.w, c.h);
      ASSERT_TRUE(frame.load(img.view()));
      const Rect full = kFull(c.w, c.h);
      for (ResponseParams rp : responseParamsFor()) {
        // Windows that fit nowhere in the frame would make an all-zero comparison.
        if (2 * rp.windows[static_cast<std::size_t>(rp.num_windows - 1)] >= std::min(c.w, c.h))
          continue;
        SCOPED_TRACE("windows " + std::to_string(rp.num_windows) + " dirs " +
                     std::to_string(rp.directions));
        Image<float> ref(c.w, c.h);
        Image<std::uint8_t> ref_s(c.w, c.h);
        computeResponseReference(imgf.view(), rp, ref.view(), ref_s.view());
        Image<float> s16(c.w, c.h, kSentinel);
        Image<std::uint8_t> k16(c.w, c.h, kScaleSentinel);
        Image<float> sf(c.w, c.h, kSentinel);
        Image<std::uint8_t> kf(c.w, c.h, kScaleSentinel);
        rp.arithmetic = Arithmetic::kAuto;
        ASSERT_TRUE(
            computeResponse(frame, std::span<const Rect>(&full, 1), rp, s16.view(), k16.view()));
        rp.arithmetic = Arithmetic::kFloat;
        ASSERT_TRUE(
            computeResponse(frame, std::span<const Rect>(&full, 1), rp, sf.view(), kf.view()));
        int positive = 0;
        for (int y = 0; y < c.h; ++y)
          for (int x = 0; x < c.w; ++x) {
            ASSERT_NEAR(s16.at(x, y), ref.at(x, y), 1e-3F) << "int16 at " << x << "," << y;
            ASSERT_NEAR(sf.at(x, y), ref.at(x, y), 1e-3F) << "float at " << x << "," << y;
            ASSERT_NEAR(s16.at(x, y), sf.at(x, y), 1e-3F) << "at " << x << "," << y;
            positive += ref.at(x, y) > 0.0F;
          }
        EXPECT_GT(positive, 0);
        expectScaleTies(imgf, rp, ref, ref_s, k16);
        expectScaleTies(imgf, rp, ref, ref_s, kf);
      }
    }
  });
}

std::vector<Rect> oddRois() {
  return {{3, 5, 37, 23},    {101, 60, 65, 1},  {50, 40, 1, 50},  {180, 130, 40, 40},
          {-10, -5, 30, 20}, {120, 10, 1, 1},   {47, 21, 33, 59}, {60, 90, 200, 7},
          {-3, 70, 4, 100},  {500, 500, 10, 10}};
}

bool inAny(const std::vector<Rect>& rois, int x, int y) {
  return std::any_of(rois.begin(), rois.end(), [&](const Rect& r) { return r.contains(x, y); });
}

TEST_F(KernelPaths, MatchRoisEqualFullFrameAndTouchNothingElse) {
  const std::vector<Rect> rois = oddRois();
  forEachIsa([&] {
    for (const Case& c : kCases) {
      SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h));
      const Image<std::uint8_t> img = randomImage8(c.w, c.h, c.seed + 200, c.smooth);
      PaddedFrame frame(c.w, c.h);
      ASSERT_TRUE(frame.load(img.view()));
      const Rect full = kFull(c.w, c.h);
      for (const Arithmetic a : {Arithmetic::kAuto, Arithmetic::kFloat}) {
        const MatchParams mp{13, 0.5, a};
        Image<float> whole(c.w, c.h);
        ASSERT_TRUE(computeMatch(frame, std::span<const Rect>(&full, 1), mp, whole.view()));
        Image<float> part(c.w, c.h, kSentinel);
        ASSERT_TRUE(computeMatch(frame, rois, mp, part.view()));
        int inside = 0;
        for (int y = 0; y < c.h; ++y)
          for (int x = 0; x < c.w; ++x) {
            if (inAny(rois, x, y)) {
              ++inside;
              ASSERT_EQ(part.at(x, y), whole.at(x, y)) << x << "," << y;
            } else {
              ASSERT_EQ(part.at(x, y), kSentinel) << "touched " << x << "," << y;
            }
          }
        EXPECT_GT(inside, 0);
      }
    }
  });
}

TEST_F(KernelPaths, ResponseRoisEqualFullFrameAndTouchNothingElse) {
  const std::vector<Rect> rois = oddRois();
  forEachIsa([&] {
    for (const Case& c : kCases) {
      SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h));
      const Image<std::uint8_t> img = randomImage8(c.w, c.h, c.seed + 300, c.smooth);
      PaddedFrame frame(c.w, c.h);
      ASSERT_TRUE(frame.load(img.view()));
      const Rect full = kFull(c.w, c.h);
      for (const Arithmetic a : {Arithmetic::kAuto, Arithmetic::kFloat}) {
        ResponseParams rp;
        rp.arithmetic = a;
        Image<float> whole(c.w, c.h);
        Image<std::uint8_t> whole_s(c.w, c.h);
        ASSERT_TRUE(computeResponse(frame, std::span<const Rect>(&full, 1), rp, whole.view(),
                                    whole_s.view()));
        Image<float> part(c.w, c.h, kSentinel);
        Image<std::uint8_t> part_s(c.w, c.h, kScaleSentinel);
        ASSERT_TRUE(computeResponse(frame, rois, rp, part.view(), part_s.view()));
        for (int y = 0; y < c.h; ++y)
          for (int x = 0; x < c.w; ++x) {
            if (inAny(rois, x, y)) {
              ASSERT_EQ(part.at(x, y), whole.at(x, y)) << x << "," << y;
              ASSERT_EQ(part_s.at(x, y), whole_s.at(x, y)) << x << "," << y;
            } else {
              ASSERT_EQ(part.at(x, y), kSentinel) << "touched " << x << "," << y;
              ASSERT_EQ(part_s.at(x, y), kScaleSentinel) << "touched " << x << "," << y;
            }
          }
      }
    }
  });
}

// row_step (the detector's coarse search): rows r.y, r.y + step, ... of each ROI equal the
// full computation, every other row is left as it was.
TEST_F(KernelPaths, ResponseRowStepComputesOnlyEveryStepthRow) {
  const std::vector<Rect> rois{{0, 0, 131, 97}, {20, 31, 45, 17}};
  forEachIsa([&] {
    const Image<std::uint8_t> img = randomImage8(131, 97, 77, true);
    PaddedFrame frame(131, 97);
    ASSERT_TRUE(frame.load(img.view()));
    const Rect full = kFull(131, 97);
    for (const int step : {2, 3, 5}) {
      for (const Rect& roi : rois) {
        ResponseParams rp;
        Image<float> whole(131, 97);
        Image<std::uint8_t> whole_s(131, 97);
        ASSERT_TRUE(computeResponse(frame, std::span<const Rect>(&full, 1), rp, whole.view(),
                                    whole_s.view()));
        rp.row_step = step;
        Image<float> part(131, 97, kSentinel);
        Image<std::uint8_t> part_s(131, 97, kScaleSentinel);
        ASSERT_TRUE(
            computeResponse(frame, std::span<const Rect>(&roi, 1), rp, part.view(), part_s.view()));
        for (int y = 0; y < 97; ++y)
          for (int x = 0; x < 131; ++x) {
            const bool computed = roi.contains(x, y) && (y - roi.y) % step == 0;
            if (computed) {
              ASSERT_EQ(part.at(x, y), whole.at(x, y)) << "step " << step << " " << x << "," << y;
              ASSERT_EQ(part_s.at(x, y), whole_s.at(x, y)) << x << "," << y;
            } else {
              ASSERT_EQ(part.at(x, y), kSentinel) << "step " << step << " " << x << "," << y;
              ASSERT_EQ(part_s.at(x, y), kScaleSentinel) << x << "," << y;
            }
          }
      }
    }
  });
  ResponseParams bad;
  bad.row_step = 0;
  EXPECT_FALSE(validate(bad));
}

TEST_F(KernelPaths, FloatFramesUseTheFloatKernel) {
  forEachIsa([&] {
    const Case c{131, 97, 21, true};
    const Image<std::uint8_t> img8 = randomImage8(c.w, c.h, c.seed, c.smooth);
    // Non-integer values: only the float kernel can represent these.
    Image<float> imgf = toFloat(img8);
    for (int y = 0; y < c.h; ++y)
      for (int x = 0; x < c.w; ++x) imgf.at(x, y) = imgf.at(x, y) * 0.73F + 0.25F;
    PaddedFrame frame(c.w, c.h);
    ASSERT_TRUE(frame.load(img8.view()));
    EXPECT_TRUE(frame.hasInt16());
    ASSERT_TRUE(frame.load(imgf.view(), kFull(c.w, c.h)));
    EXPECT_FALSE(frame.hasInt16());
    const Rect full = kFull(c.w, c.h);

    const MatchParams mp{20, 0.5, Arithmetic::kAuto};  // kAuto must fall back to float
    Image<float> ref(c.w, c.h);
    computeMatchReference(imgf.view(), mp, ref.view());
    Image<float> out(c.w, c.h, kSentinel);
    ASSERT_TRUE(computeMatch(frame, std::span<const Rect>(&full, 1), mp, out.view()));
    ResponseParams rp;
    Image<float> rref(c.w, c.h);
    Image<std::uint8_t> rref_s(c.w, c.h);
    computeResponseReference(imgf.view(), rp, rref.view(), rref_s.view());
    Image<float> rout(c.w, c.h, kSentinel);
    Image<std::uint8_t> rout_s(c.w, c.h, kScaleSentinel);
    ASSERT_TRUE(
        computeResponse(frame, std::span<const Rect>(&full, 1), rp, rout.view(), rout_s.view()));
    int nonzero = 0;
    for (int y = 0; y < c.h; ++y)
      for (int x = 0; x < c.w; ++x) {
        ASSERT_NEAR(out.at(x, y), ref.at(x, y), 1e-3F) << x << "," << y;
        ASSERT_NEAR(rout.at(x, y), rref.at(x, y), 1e-3F) << x << "," << y;
        nonzero += ref.at(x, y) != 0.0F;
      }
    EXPECT_GT(nonzero, 0);
    // Loading 8-bit data again brings the integer plane back.
    ASSERT_TRUE(frame.load(img8.view()));
    EXPECT_TRUE(frame.hasInt16());
  });
}

// The p = 1/2 walk's compile-time taps are the rounded taps every other path uses.
TEST(KernelTaps, HalfPTapsAreTheRoundedTaps) {
  for (int xi = 1; xi <= kMaxWindow; ++xi) {
    EXPECT_EQ(detail::halfPTapB(xi), tapSqrtP(xi, 0.5)) << xi;
    EXPECT_EQ(detail::halfPTapC(xi), tapP(xi, 0.5)) << xi;
  }
}

// On 8-bit frames both arithmetics sum the same integers (below 2^15, exact in float), so the
// outputs are identical, not merely close: the score map, and so the scale map. Covers the
// p = 1/2 walk (AVX-512) and the generic loop at every window end it can stop at, widths
// that leave partial blocks (1, 2, odd), ROIs over the borders and the coarse row step.
TEST_F(KernelPaths, FloatEqualsInt16BitForBitOn8BitFrames) {
  struct Size {
    int w;
    int h;
  };
  const std::vector<Size> sizes{{1, 1}, {2, 97}, {33, 17}, {97, 131}, {131, 96}};
  std::vector<Rect> rois = oddRois();
  rois.push_back(Rect{-40, -40, 80, 80});
  rois.push_back(Rect{90, 60, 100, 100});
  forEachIsa([&] {
    for (const Size& sz : sizes) {
      SCOPED_TRACE(std::to_string(sz.w) + "x" + std::to_string(sz.h));
      const Image<std::uint8_t> img =
          randomImage8(sz.w, sz.h, 900U + static_cast<unsigned>(sz.w), sz.w % 2 == 1);
      PaddedFrame frame(sz.w + 3, sz.h);
      ASSERT_TRUE(frame.load(img.view()));
      const Rect full = kFull(sz.w, sz.h);
      for (const double p : {0.5, 0.3}) {
        for (const int w : {1, 2, 7, 13, 40, 47}) {
          SCOPED_TRACE("match window " + std::to_string(w) + " p " + std::to_string(p));
          for (const std::vector<Rect>& where : {std::vector<Rect>{full}, rois}) {
            Image<float> f(sz.w, sz.h, kSentinel);
            Image<float> i(sz.w, sz.h, kSentinel);
            ASSERT_TRUE(
                computeMatch(frame, where, MatchParams{w, p, Arithmetic::kFloat}, f.view()));
            ASSERT_TRUE(
                computeMatch(frame, where, MatchParams{w, p, Arithmetic::kInt16}, i.view()));
            for (int y = 0; y < sz.h; ++y)
              for (int x = 0; x < sz.w; ++x) ASSERT_EQ(f.at(x, y), i.at(x, y)) << x << "," << y;
          }
        }
        std::vector<ResponseParams> rps(5);
        rps[1].windows = {2, 3, 9, 20, 33, 47};
        rps[1].num_windows = 6;
        // Windows 5 and 6 both have 4 diagonal taps: two scales end at the same step.
        rps[4].windows = {5, 6, 7, 8, 0, 0};
        rps[4].num_windows = 4;
        rps[2].windows = {47, 0, 0, 0, 0, 0};
        rps[2].num_windows = 1;
        rps[2].directions = 4;
        rps[3].row_step = 3;
        for (ResponseParams rp : rps) {
          rp.p = p;
          SCOPED_TRACE("response windows " + std::to_string(rp.num_windows) + " dirs " +
                       std::to_string(rp.directions) + " row_step " + std::to_string(rp.row_step));
          for (const std::vector<Rect>& where : {std::vector<Rect>{full}, rois}) {
            Image<float> f(sz.w, sz.h, kSentinel);
            Image<std::uint8_t> fs(sz.w, sz.h, kScaleSentinel);
            Image<float> i(sz.w, sz.h, kSentinel);
            Image<std::uint8_t> is(sz.w, sz.h, kScaleSentinel);
            rp.arithmetic = Arithmetic::kFloat;
            ASSERT_TRUE(computeResponse(frame, where, rp, f.view(), fs.view()));
            rp.arithmetic = Arithmetic::kInt16;
            ASSERT_TRUE(computeResponse(frame, where, rp, i.view(), is.view()));
            for (int y = 0; y < sz.h; ++y)
              for (int x = 0; x < sz.w; ++x) {
                ASSERT_EQ(f.at(x, y), i.at(x, y)) << x << "," << y;
                ASSERT_EQ(fs.at(x, y), is.at(x, y)) << x << "," << y;
              }
          }
        }
      }
    }
  });
}

// kInt16 is a request, not a preference: on a frame loaded from float data it fails (kAuto
// falls back to float there); on 8-bit frames it is what kAuto picks.
TEST_F(KernelPaths, Int16RefusesFloatFramesAndIsAutoOn8BitOnes) {
  const Image<std::uint8_t> img = randomImage8(64, 40, 5, true);
  PaddedFrame frame(64, 40);
  const Rect full = kFull(64, 40);
  ASSERT_TRUE(frame.load(img.view()));
  Image<float> autom(64, 40);
  Image<float> int16m(64, 40);
  ASSERT_TRUE(computeMatch(frame, std::span<const Rect>(&full, 1),
                           MatchParams{7, 0.5, Arithmetic::kAuto}, autom.view()));
  ASSERT_TRUE(computeMatch(frame, std::span<const Rect>(&full, 1),
                           MatchParams{7, 0.5, Arithmetic::kInt16}, int16m.view()));
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 64; ++x) ASSERT_EQ(autom.at(x, y), int16m.at(x, y)) << x << "," << y;

  ASSERT_TRUE(frame.load(toFloat(img).view(), full));
  Image<float> out(64, 40);
  Image<std::uint8_t> scale(64, 40);
  const Status m = computeMatch(frame, std::span<const Rect>(&full, 1),
                                MatchParams{7, 0.5, Arithmetic::kInt16}, out.view());
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("int16"), std::string::npos) << m.error().message;
  ResponseParams rp;
  rp.arithmetic = Arithmetic::kInt16;
  EXPECT_FALSE(
      computeResponse(frame, std::span<const Rect>(&full, 1), rp, out.view(), scale.view()));
  rp.arithmetic = Arithmetic::kAuto;
  EXPECT_TRUE(
      computeResponse(frame, std::span<const Rect>(&full, 1), rp, out.view(), scale.view()));
}

}  // namespace
}  // namespace ssl::detect
