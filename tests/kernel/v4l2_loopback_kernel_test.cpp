// V4l2Camera on v4l2loopback fed by the test: MJPEG decoding, and bad frames dropped.
//
// vivid sends neither MJPEG nor short buffers. v4l2loopback is a V4L2 device whose frames
// come from a writer: each write() becomes one captured frame with bytesused = the bytes
// written, so the test can send exactly the frames a misbehaving USB camera would.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <turbojpeg.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "drivers/unique_fd.hpp"
#include "drivers/v4l2_camera.hpp"
#include "drivers/v4l2_output.hpp"
#include "vm_env.hpp"

namespace ssl::drivers {
namespace {

using hal::CameraFrame;
using hal::IoResult;

constexpr int kW = 640;
constexpr int kH = 480;

// Luma of the test scene at (x, y): a gradient with a dark disc that frame k moves 40 px.
std::uint8_t sceneLuma(int x, int y, int k) {
  const int dx = x - 320 - 40 * k;
  const int dy = y - 240;
  if (dx * dx + dy * dy < 80 * 80) return 30;
  return static_cast<std::uint8_t>(60 + (x + y) * 150 / (kW + kH));
}

std::vector<std::uint8_t> greyScene(int k) {
  std::vector<std::uint8_t> g(static_cast<std::size_t>(kW * kH));
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) g[static_cast<std::size_t>(y * kW + x)] = sceneLuma(x, y, k);
  }
  return g;
}

// The scene as a webcam's MJPEG frame: colour (equal RGB = the luma), 4:2:2, quality 90.
std::vector<std::uint8_t> jpegScene(int k, int w = kW, int h = kH) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t v = sceneLuma(x, y, k);
      std::memset(&rgb[static_cast<std::size_t>((y * w + x) * 3)], v, 3);
    }
  }
  tjhandle enc = tjInitCompress();
  unsigned char* out = nullptr;
  unsigned long size = 0;
  EXPECT_EQ(tjCompress2(enc, rgb.data(), w, 0, h, TJPF_RGB, &out, &size, TJSAMP_422, 90, 0), 0);
  std::vector<std::uint8_t> jpeg(out, out + size);
  tjFree(out);
  tjDestroy(enc);
  return jpeg;
}

// The camera's side of the cable: opens a loopback node as output in `fourcc`.
class Producer {
 public:
  Producer(const std::string& node, std::uint32_t fourcc, std::uint32_t sizeimage) {
    fd_.reset(::open(node.c_str(), O_RDWR | O_CLOEXEC));
    EXPECT_TRUE(fd_.valid()) << node << ": " << std::strerror(errno);
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    f.fmt.pix.width = kW;
    f.fmt.pix.height = kH;
    f.fmt.pix.pixelformat = fourcc;
    f.fmt.pix.field = V4L2_FIELD_NONE;
    f.fmt.pix.sizeimage = sizeimage;
    f.fmt.pix.bytesperline = fourcc == V4L2_PIX_FMT_GREY ? kW : 0;
    EXPECT_EQ(::ioctl(fd_.get(), VIDIOC_S_FMT, &f), 0) << std::strerror(errno);
    EXPECT_EQ(f.fmt.pix.pixelformat, fourcc);
  }
  void send(const std::vector<std::uint8_t>& frame, std::size_t bytes) {
    ASSERT_EQ(::write(fd_.get(), frame.data(), bytes), static_cast<ssize_t>(bytes))
        << std::strerror(errno);
  }
  void send(const std::vector<std::uint8_t>& frame) { send(frame, frame.size()); }

 private:
  UniqueFd fd_;
};

std::vector<std::string> loopbackNodes() {
  const std::string both = kernel_test::vmEnv("SSL_VM_LOOPBACK");  // "/dev/video10,/dev/video11"
  const std::size_t comma = both.find(',');
  if (comma == std::string::npos) return {};
  return {both.substr(0, comma), both.substr(comma + 1)};
}

// The service's camera on a loopback node, GREY only.
Result<std::unique_ptr<V4l2Camera>> greyCamera(const std::string& node) {
  V4l2CameraConfig c;
  c.device_path = node;
  c.pixel_formats = {V4L2_PIX_FMT_GREY};
  return V4l2Camera::create(c);
}

double meanAbsError(const ImageView<const std::uint8_t>& im, int k) {
  double sum = 0.0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) sum += std::abs(im.at(x, y) - sceneLuma(x, y, k));
  }
  return sum / (kW * kH);
}

TEST(V4l2Loopback, MjpegIsDecodedToLumaAndBadJpegsAreDroppedAndCounted) {
  const auto nodes = loopbackNodes();
  ASSERT_EQ(nodes.size(), 2u);
  Producer producer(nodes[0], V4L2_PIX_FMT_MJPEG, kW * kH * 2);
  producer.send(jpegScene(0));  // the loopback lists its format once a frame was written
  V4l2CameraConfig c;
  c.device_path = nodes[0];
  c.pixel_formats = {V4L2_PIX_FMT_MJPEG};
  auto cam = V4l2Camera::create(c);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  EXPECT_EQ(cam.value()->negotiated().fourcc, V4L2_PIX_FMT_MJPEG);
  EXPECT_FALSE(cam.value()->negotiated().zero_copy);

  // The frame written before the camera opened comes first; then one frame per write.
  CameraFrame f;
  ASSERT_EQ(cam.value()->acquire(2'000'000'000, f), IoResult::kOk);
  EXPECT_LT(meanAbsError(f.image, 0), 2.0);
  cam.value()->release(f);
  for (int k = 1; k <= 3; ++k) {
    producer.send(jpegScene(k));
    ASSERT_EQ(cam.value()->acquire(2'000'000'000, f), IoResult::kOk) << k;
    EXPECT_LT(meanAbsError(f.image, k), 2.0) << "frame " << k;  // quality 90
    // The frame just written, not an older one: the disc moved 40 px since frame k - 1.
    EXPECT_GT(meanAbsError(f.image, k - 1), meanAbsError(f.image, k) + 1.5) << "frame " << k;
    cam.value()->release(f);
  }
  const auto before = cam.value()->counters();

  const auto good = jpegScene(4);
  producer.send(good, good.size() / 2);  // a frame cut short by a lost USB transfer
  EXPECT_EQ(cam.value()->acquire(300'000'000, f), IoResult::kWouldBlock);
  EXPECT_EQ(cam.value()->stats().dropped_corrupt, 1u);

  producer.send(jpegScene(4, 320, 240));  // a valid JPEG of another size
  EXPECT_EQ(cam.value()->acquire(300'000'000, f), IoResult::kWouldBlock);
  EXPECT_EQ(cam.value()->counters().dropped_size, before.dropped_size + 1);

  producer.send(good, 0);  // an empty frame
  EXPECT_EQ(cam.value()->acquire(300'000'000, f), IoResult::kWouldBlock);
  EXPECT_EQ(cam.value()->counters().dropped_short, before.dropped_short + 1);

  // Good frames flow again, and none of the bad ones was handed out.
  producer.send(good);
  ASSERT_EQ(cam.value()->acquire(2'000'000'000, f), IoResult::kOk);
  EXPECT_LT(meanAbsError(f.image, 4), 2.0);
  cam.value()->release(f);
  EXPECT_EQ(cam.value()->counters().frames_ok, before.frames_ok + 1);
}

TEST(V4l2Loopback, ShortRawFramesAreDroppedAndCounted) {
  const auto nodes = loopbackNodes();
  ASSERT_EQ(nodes.size(), 2u);
  Producer producer(nodes[1], V4L2_PIX_FMT_GREY, kW * kH);
  const auto grey = greyScene(0);
  producer.send(grey);
  auto cam = greyCamera(nodes[1]);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  CameraFrame f;
  ASSERT_EQ(cam.value()->acquire(2'000'000'000, f), IoResult::kOk);  // written before opening
  EXPECT_EQ(meanAbsError(f.image, 0), 0.0);  // GREY is passed through bit for bit
  cam.value()->release(f);

  producer.send(grey, grey.size() - kW);  // one row missing
  EXPECT_EQ(cam.value()->acquire(300'000'000, f), IoResult::kWouldBlock);
  EXPECT_EQ(cam.value()->counters().dropped_short, 1u);
  producer.send(grey);
  ASSERT_EQ(cam.value()->acquire(2'000'000'000, f), IoResult::kOk);
  cam.value()->release(f);
}

// V4l2Output (sim-bridge's camera side) writes what V4l2Camera reads, bit for bit, from a view
// with a row stride wider than the frame (repacked), and refuses a frame of the wrong size.
TEST(V4l2Loopback, V4l2OutputFramesAreCapturedAsWritten) {
  const auto nodes = loopbackNodes();
  ASSERT_EQ(nodes.size(), 2u);
  auto out = V4l2Output::open({nodes[1], kW, kH, 20.0});
  ASSERT_TRUE(out.ok()) << out.error().message;
  constexpr int kStride = kW + 64;
  std::vector<std::uint8_t> padded(static_cast<std::size_t>(kStride * kH), 255);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x)
      padded[static_cast<std::size_t>(y * kStride + x)] = sceneLuma(x, y, 1);
  }
  const ImageView<const std::uint8_t> view{padded.data(), kW, kH, kStride};
  ASSERT_TRUE(out.value()->write(view).ok());
  auto cam = greyCamera(nodes[1]);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  CameraFrame f;
  ASSERT_EQ(cam.value()->acquire(2'000'000'000, f), IoResult::kOk);
  EXPECT_EQ(meanAbsError(f.image, 1), 0.0);
  cam.value()->release(f);
  ASSERT_TRUE(out.value()->write(view).ok());
  ASSERT_EQ(cam.value()->acquire(2'000'000'000, f), IoResult::kOk);
  EXPECT_EQ(meanAbsError(f.image, 1), 0.0);
  cam.value()->release(f);
  EXPECT_EQ(out.value()->counters().frames, 2u);

  const Status wrong =
      out.value()->write(ImageView<const std::uint8_t>{padded.data(), kW / 2, kH, kStride});
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find(nodes[1]), std::string::npos) << wrong.error().message;
  EXPECT_EQ(out.value()->counters().write_errors, 1u);
}

}  // namespace
}  // namespace ssl::drivers
