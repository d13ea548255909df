// Tests of MjpegDecoder on frames encoded with libjpeg-turbo as a webcam would send them.
#include "drivers/mjpeg_decoder.hpp"

#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "base/image.hpp"

namespace ssl::drivers {
namespace {

constexpr int kW = 320;
constexpr int kH = 240;

// An RGB scene with smooth gradients and hard edges (what landmarks look like).
std::vector<std::uint8_t> scene() {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(kW * kH * 3));
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      std::uint8_t* p = &rgb[static_cast<std::size_t>((y * kW + x) * 3)];
      const bool disc = (x - 160) * (x - 160) + (y - 120) * (y - 120) < 50 * 50;
      p[0] = static_cast<std::uint8_t>(disc ? 20 : x * 255 / kW);
      p[1] = static_cast<std::uint8_t>(disc ? 20 : y * 255 / kH);
      p[2] = static_cast<std::uint8_t>(disc ? 200 : 128);
    }
  }
  return rgb;
}

// BT.601 full-range luma, which JPEG's YCbCr uses.
double lumaOf(const std::uint8_t* p) { return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]; }

// 4:2:2, quality 90, standard Huffman tables: a typical UVC camera's MJPEG.
std::vector<std::uint8_t> encode(const std::vector<std::uint8_t>& rgb) {
  tjhandle h = tjInitCompress();
  unsigned char* out = nullptr;
  unsigned long size = 0;
  EXPECT_EQ(tjCompress2(h, rgb.data(), kW, 0, kH, TJPF_RGB, &out, &size, TJSAMP_422, 90, 0), 0)
      << tjGetErrorStr2(h);
  std::vector<std::uint8_t> jpeg(out, out + size);
  tjFree(out);
  tjDestroy(h);
  return jpeg;
}

// The JPEG without its DHT segments (marker FF C4), as many UVC cameras send MJPEG.
std::vector<std::uint8_t> withoutHuffmanTables(const std::vector<std::uint8_t>& jpeg) {
  std::vector<std::uint8_t> out(jpeg.begin(), jpeg.begin() + 2);  // SOI
  std::size_t i = 2;
  while (i + 4 <= jpeg.size() && jpeg[i] == 0xFF) {
    const std::uint8_t marker = jpeg[i + 1];
    const std::size_t len = (static_cast<std::size_t>(jpeg[i + 2]) << 8) | jpeg[i + 3];
    if (marker == 0xDA) break;  // start of scan: the rest is entropy-coded data
    if (marker != 0xC4)
      out.insert(out.end(), jpeg.begin() + static_cast<std::ptrdiff_t>(i),
                 jpeg.begin() + static_cast<std::ptrdiff_t>(i + 2 + len));
    i += 2 + len;
  }
  out.insert(out.end(), jpeg.begin() + static_cast<std::ptrdiff_t>(i), jpeg.end());
  return out;
}

TEST(MjpegDecoder, DecodesLumaOfA422FrameIntoAPaddedImage) {
  auto dec = MjpegDecoder::create();
  ASSERT_TRUE(dec.ok());
  const auto rgb = scene();
  const auto jpeg = encode(rgb);
  Image<std::uint8_t> out(kW, kH, 0);        // stride 320 rounded up to 64: 320; use a view below
  Image<std::uint8_t> wide(kW + 40, kH, 0);  // a stride larger than the width
  const ImageView<std::uint8_t> view = wide.view().sub(0, 0, kW, kH);
  ASSERT_EQ(dec->decodeLuma(jpeg.data(), jpeg.size(), view), JpegResult::kOk) << dec->lastError();
  double abs_err = 0.0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      abs_err += std::abs(view.at(x, y) - lumaOf(&rgb[static_cast<std::size_t>((y * kW + x) * 3)]));
    }
  }
  EXPECT_LT(abs_err / (kW * kH), 2.0);  // quality 90: about 1 grey level
  // The padding right of the view is not written.
  EXPECT_EQ(wide.at(kW + 5, 100), 0);
  // The blue disc (20, 20, 200) has luma 40.5, the background near (300, 230) about 229:
  // the luma, not a chroma plane (Cb would be high in the disc).
  EXPECT_NEAR(view.at(160, 120), 40.5, 3.0);
  EXPECT_NEAR(view.at(300, 230), 229.0, 4.0);
}

TEST(MjpegDecoder, FramesWithoutHuffmanTablesDecodeIdentically) {
  auto dec = MjpegDecoder::create();
  ASSERT_TRUE(dec.ok());
  const auto jpeg = encode(scene());
  const auto bare = withoutHuffmanTables(jpeg);
  ASSERT_LT(bare.size(), jpeg.size() - 400);  // four tables of ~100 bytes went
  Image<std::uint8_t> a(kW, kH);
  Image<std::uint8_t> b(kW, kH);
  ASSERT_EQ(dec->decodeLuma(jpeg.data(), jpeg.size(), a.view()), JpegResult::kOk);
  ASSERT_EQ(dec->decodeLuma(bare.data(), bare.size(), b.view()), JpegResult::kOk)
      << dec->lastError();
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) ASSERT_EQ(a.at(x, y), b.at(x, y)) << x << "," << y;
  }
}

TEST(MjpegDecoder, TruncatedGarbageAndWrongSizesAreRejected) {
  auto dec = MjpegDecoder::create();
  ASSERT_TRUE(dec.ok());
  const auto jpeg = encode(scene());
  Image<std::uint8_t> out(kW, kH);
  // A frame cut in half (a USB transfer lost): libjpeg-turbo only warns; we refuse it.
  EXPECT_EQ(dec->decodeLuma(jpeg.data(), jpeg.size() / 2, out.view()), JpegResult::kCorrupt);
  EXPECT_NE(std::string(dec->lastError()), "");
  std::vector<std::uint8_t> noise(5000);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<std::uint8_t>(i * 7919);
  EXPECT_EQ(dec->decodeLuma(noise.data(), noise.size(), out.view()), JpegResult::kCorrupt);
  EXPECT_EQ(dec->decodeLuma(nullptr, 0, out.view()), JpegResult::kCorrupt);
  Image<std::uint8_t> small(kW / 2, kH / 2);
  EXPECT_EQ(dec->decodeLuma(jpeg.data(), jpeg.size(), small.view()), JpegResult::kWrongSize);
  // The decoder is still good after the failures.
  EXPECT_EQ(dec->decodeLuma(jpeg.data(), jpeg.size(), out.view()), JpegResult::kOk);
}

}  // namespace
}  // namespace ssl::drivers
