// Tests of the V4L2 driver's pure parts: pixel formats, the YUYV luma copy, buffer checks.
#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <vector>

#include "base/image.hpp"
#include "drivers/buffer_check.hpp"
#include "drivers/luma_copy.hpp"
#include "drivers/pixel_format.hpp"

namespace ssl::drivers {
namespace {

TEST(PixelFormat, FourccRoundTripAndText) {
  EXPECT_EQ(parseFourcc("YUYV"), V4L2_PIX_FMT_YUYV);
  EXPECT_EQ(parseFourcc("MJPG"), V4L2_PIX_FMT_MJPEG);
  EXPECT_EQ(parseFourcc("GREY"), V4L2_PIX_FMT_GREY);
  EXPECT_FALSE(parseFourcc("YUV").has_value());
  EXPECT_FALSE(parseFourcc("YUYV2").has_value());
  EXPECT_EQ(fourccText(V4L2_PIX_FMT_NV12), "NV12");
  EXPECT_EQ(fourccText(V4L2_PIX_FMT_YUV420), "YU12");
  EXPECT_EQ(fourccText(v4l2_fourcc_be('Y', '1', '6', ' ')), "Y16 -BE");
  EXPECT_EQ(fourccText(0x01020304), "????");
}

TEST(PixelFormat, LumaSourceByFormat) {
  EXPECT_EQ(lumaSource(V4L2_PIX_FMT_GREY), LumaSource::kPlanar);
  EXPECT_EQ(lumaSource(V4L2_PIX_FMT_NV12), LumaSource::kPlanar);
  EXPECT_EQ(lumaSource(V4L2_PIX_FMT_YUV420), LumaSource::kPlanar);
  EXPECT_EQ(lumaSource(V4L2_PIX_FMT_YUYV), LumaSource::kPackedY0);
  EXPECT_EQ(lumaSource(V4L2_PIX_FMT_YVYU), LumaSource::kPackedY0);
  EXPECT_EQ(lumaSource(V4L2_PIX_FMT_UYVY), LumaSource::kPackedY1);
  EXPECT_EQ(lumaSource(V4L2_PIX_FMT_MJPEG), LumaSource::kJpeg);
  EXPECT_EQ(lumaSource(V4L2_PIX_FMT_RGB24), LumaSource::kUnsupported);
  EXPECT_EQ(lumaSource(V4L2_PIX_FMT_H264), LumaSource::kUnsupported);
}

// A packed 4:2:2 frame whose Y at (x, y) is (7x + 3y) & 0xFF and whose chroma bytes are 0xEE
// (a value Y never takes here at those sizes... it does not matter: chroma must not appear).
std::vector<std::uint8_t> packed(int w, int h, std::ptrdiff_t stride, int y_offset) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(stride * h), 0xEE);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      buf[static_cast<std::size_t>(y * stride + 2 * x + y_offset)] =
          static_cast<std::uint8_t>((7 * x + 3 * y) & 0xFF);
    }
  }
  return buf;
}

TEST(LumaCopy, YuyvAndUyvyOnOddSizesAndPaddedStrides) {
  for (const int y_offset : {0, 1}) {
    for (const auto& [w, h, pad] : {std::tuple{2, 1, 0}, std::tuple{30, 7, 0}, std::tuple{33, 5, 6},
                                    std::tuple{640, 4, 64}}) {
      const std::ptrdiff_t stride = 2 * w + pad + (w % 2);  // odd widths: a whole pixel pair
      const auto src = packed(w, h, stride, y_offset);
      Image<std::uint8_t> dst(w, h, 0x55);
      copyPackedLuma(src.data(), stride, y_offset, dst.view());
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          ASSERT_EQ(dst.at(x, y), (7 * x + 3 * y) & 0xFF)
              << "offset " << y_offset << " size " << w << "x" << h << " at " << x << "," << y;
        }
      }
    }
  }
}

TEST(BufferCheck, RawFormats) {
  constexpr std::uint32_t kSize = 640 * 480;
  EXPECT_EQ(checkBuffer({0, kSize, kSize}, kSize, false), BufferVerdict::kGood);
  EXPECT_EQ(checkBuffer({0, kSize, kSize + 4096}, kSize, false), BufferVerdict::kGood);
  EXPECT_EQ(checkBuffer({V4L2_BUF_FLAG_ERROR, kSize, kSize}, kSize, false),
            BufferVerdict::kErrorFlag);
  EXPECT_EQ(checkBuffer({0, kSize - 1, kSize}, kSize, false), BufferVerdict::kShort);
  EXPECT_EQ(checkBuffer({0, 0, kSize}, kSize, false), BufferVerdict::kShort);
  EXPECT_EQ(checkBuffer({0, kSize + 1, kSize}, kSize, false), BufferVerdict::kWrongSize);
  // The error flag wins: a flagged buffer is not trusted for its size either.
  EXPECT_EQ(checkBuffer({V4L2_BUF_FLAG_ERROR, 0, kSize}, kSize, false), BufferVerdict::kErrorFlag);
}

TEST(BufferCheck, CompressedFormats) {
  EXPECT_EQ(checkBuffer({0, 12345, 614400}, 614400, true), BufferVerdict::kGood);
  EXPECT_EQ(checkBuffer({0, 0, 614400}, 614400, true), BufferVerdict::kShort);
  EXPECT_EQ(checkBuffer({0, 614401, 614400}, 614400, true), BufferVerdict::kWrongSize);
  EXPECT_STREQ(toString(BufferVerdict::kShort), "short buffer");
}

}  // namespace
}  // namespace ssl::drivers
