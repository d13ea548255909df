// Tests of the V4L2 frame path without a device: checkFrameLayout and convertFrame.
#include "drivers/frame_conversion.hpp"

#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <cstdint>
#include <vector>

#include "base/image.hpp"

namespace ssl::drivers {
namespace {

TEST(FrameLayout, RefusesStridesAndSizesThatDoNotHoldTheFrame) {
  EXPECT_TRUE(checkFrameLayout({LumaSource::kPlanar, 640, 480, 640, 640 * 480}).ok());
  EXPECT_TRUE(checkFrameLayout({LumaSource::kPackedY0, 640, 480, 1280, 1280 * 480}).ok());
  EXPECT_TRUE(checkFrameLayout({LumaSource::kJpeg, 640, 480, 0, 0}).ok());
  EXPECT_FALSE(checkFrameLayout({LumaSource::kPackedY0, 640, 480, 1279, 1279 * 480}).ok());
  EXPECT_FALSE(checkFrameLayout({LumaSource::kPlanar, 640, 480, 640, 640 * 480 - 1}).ok());
  EXPECT_FALSE(checkFrameLayout({LumaSource::kPlanar, 0, 480, 640, 640 * 480}).ok());
  EXPECT_FALSE(checkFrameLayout({LumaSource::kUnsupported, 640, 480, 640, 640 * 480}).ok());
  const Status s = checkFrameLayout({LumaSource::kPlanar, 640, 480, 640, 1000});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "inconsistent format: bytesperline 640, sizeimage 1000");
}

// Found by v4l2_frame_fuzzer: NV12 at 770x516 with bytesperline 0x40000000 and sizeimage 0.
// bytesperline x height is 2^30 x 516 = 0 modulo 2^32, so the 32-bit check passed, the empty
// buffer was "good" and the second row of the returned view was 1 GiB past the buffer.
TEST(FrameLayout, BytesPerLineTimesHeightDoesNotWrap) {
  EXPECT_FALSE(checkFrameLayout({LumaSource::kPlanar, 770, 516, 0x40000000u, 0}).ok());
  EXPECT_FALSE(checkFrameLayout({LumaSource::kPackedY1, 2, 2, 0x80000000u, 0}).ok());
  EXPECT_FALSE(checkFrameLayout({LumaSource::kPlanar, 1, 4, 0x40000000u, 0xFFFFFFFFu}).ok());
}

TEST(ConvertFrame, PlanarIsAViewAndPackedIsCopied) {
  std::vector<std::uint8_t> buf(16 * 2);
  for (std::size_t i = 0; i < buf.size(); ++i) buf[i] = static_cast<std::uint8_t>(i);
  Image<std::uint8_t> scratch(4, 2);
  ImageView<const std::uint8_t> image;

  const FrameLayout grey{LumaSource::kPlanar, 4, 2, 16, 32};
  ASSERT_TRUE(checkFrameLayout(grey).ok());
  ASSERT_EQ(convertFrame(grey, {0, 32, 32}, buf.data(), scratch.view(), nullptr, image),
            FrameVerdict::kGood);
  EXPECT_EQ(image.data, buf.data());
  EXPECT_EQ(image.at(3, 1), 19);

  const FrameLayout uyvy{LumaSource::kPackedY1, 4, 2, 16, 32};
  ImageView<const std::uint8_t> copied;
  ASSERT_EQ(convertFrame(uyvy, {0, 32, 32}, buf.data(), scratch.view(), nullptr, copied),
            FrameVerdict::kGood);
  EXPECT_EQ(copied.data, scratch.data());
  EXPECT_EQ(copied.at(0, 0), 1);
  EXPECT_EQ(copied.at(3, 1), 16 + 7);
}

TEST(ConvertFrame, BadBuffersAreDroppedWithTheirReason) {
  std::vector<std::uint8_t> buf(64);
  Image<std::uint8_t> scratch(8, 4);
  ImageView<const std::uint8_t> image;
  const FrameLayout yuyv{LumaSource::kPackedY0, 8, 4, 16, 64};
  EXPECT_EQ(
      convertFrame(yuyv, {V4L2_BUF_FLAG_ERROR, 64, 64}, buf.data(), scratch.view(), nullptr, image),
      FrameVerdict::kErrorFlag);
  EXPECT_EQ(convertFrame(yuyv, {0, 63, 64}, buf.data(), scratch.view(), nullptr, image),
            FrameVerdict::kShort);
  EXPECT_EQ(convertFrame(yuyv, {0, 65, 64}, buf.data(), scratch.view(), nullptr, image),
            FrameVerdict::kWrongSize);
  EXPECT_EQ(image.data, nullptr);  // untouched on a drop

  auto jpeg = MjpegDecoder::create();
  ASSERT_TRUE(jpeg.ok());
  const FrameLayout mjpg{LumaSource::kJpeg, 8, 4, 0, 64};
  EXPECT_EQ(convertFrame(mjpg, {0, 64, 64}, buf.data(), scratch.view(), &*jpeg, image),
            FrameVerdict::kCorrupt);
  EXPECT_EQ(convertFrame(mjpg, {0, 64, 64}, buf.data(), scratch.view(), nullptr, image),
            FrameVerdict::kUnsupported);
  EXPECT_STREQ(toString(FrameVerdict::kCorrupt), "corrupt JPEG");
}

}  // namespace
}  // namespace ssl::drivers
