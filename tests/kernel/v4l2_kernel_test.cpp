// V4l2Camera against the kernel's vivid driver: formats, rate, buffer flow, faults, reopen.
#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <time.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "drivers/v4l2_camera.hpp"
#include "vm_env.hpp"

namespace ssl::drivers {
namespace {

using hal::CameraFrame;
using hal::CameraState;
using hal::IoResult;
using kernel_test::vmEnv;

constexpr std::int64_t kSecond = 1'000'000'000;

class V4l2Kernel : public ::testing::Test {
 protected:
  void SetUp() override {
    video_ = vmEnv("SSL_VM_VIDEO");
    ASSERT_FALSE(video_.empty());
  }
  V4l2CameraConfig config(std::uint32_t fourcc) const {
    V4l2CameraConfig c;
    c.device_path = video_;
    c.pixel_formats = {fourcc};
    return c;
  }
  std::unique_ptr<V4l2Camera> open(const V4l2CameraConfig& c) {
    auto cam = V4l2Camera::create(c);
    EXPECT_TRUE(cam.ok()) << (cam.ok() ? "" : cam.error().message);
    return cam.ok() ? std::move(cam.value()) : nullptr;
  }
  // Presses one of vivid's error-injection buttons, found by name.
  static void press(const V4l2Camera& cam, const char* name) {
    ASSERT_NE(cam.device(), nullptr);
    auto ctrl = cam.device()->findControl(name);
    ASSERT_TRUE(ctrl.ok()) << ctrl.error().message;
    ASSERT_EQ(cam.device()->setControl(ctrl->id, 1), 0) << name;
  }
  std::string video_;
};

// vivid's default picture is 75% colour bars, eight of 80 columns at 640 wide: white,
// yellow, cyan, green, magenta, red, blue, black. Their mean luma over rows 200..279 (below
// the text vivid prints at the top).
std::array<double, 8> barLuma(const ImageView<const std::uint8_t>& im) {
  std::array<double, 8> mean{};
  for (int bar = 0; bar < 8; ++bar) {
    double sum = 0.0;
    for (int y = 200; y < 280; ++y) {
      for (int x = bar * 80 + 10; x < bar * 80 + 70; ++x) sum += im.at(x, y);
    }
    mean[bar] = sum / (80.0 * 60.0);
  }
  return mean;
}

TEST_F(V4l2Kernel, GreyAt640x480IsZeroCopyWithIncreasingSequenceAndTimestamps) {
  auto cam = open(config(V4L2_PIX_FMT_GREY));
  ASSERT_TRUE(cam);
  const V4l2Negotiated& n = cam->negotiated();
  EXPECT_EQ(n.capability.driver, "vivid");
  EXPECT_EQ(n.fourcc, V4L2_PIX_FMT_GREY);
  EXPECT_EQ(n.bytesperline, 640u);
  EXPECT_TRUE(n.zero_copy);
  EXPECT_EQ(cam->format().width, 640);
  EXPECT_EQ(cam->format().height, 480);
  std::uint32_t last_seq = 0;
  std::int64_t last_t = 0;
  for (int i = 0; i < 5; ++i) {
    CameraFrame f;
    ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk) << "frame " << i;
    EXPECT_EQ(f.image.width, 640);
    EXPECT_EQ(f.image.height, 480);
    EXPECT_EQ(f.image.stride, 640);
    if (i > 0) {
      EXPECT_GT(f.sequence, last_seq);
      EXPECT_GT(f.t_capture_ns, last_t);
    }
    last_seq = f.sequence;
    last_t = f.t_capture_ns;
    const auto bars = barLuma(f.image);
    for (int b = 1; b < 8; ++b) EXPECT_LT(bars[b], bars[b - 1] - 10.0) << "bar " << b;
    cam->release(f);
  }
  EXPECT_EQ(cam->counters().frames_ok, 5u);
  EXPECT_EQ(cam->counters().dropped_error_flag + cam->counters().dropped_short +
                cam->counters().dropped_size,
            0u);
}

TEST_F(V4l2Kernel, YuyvLumaIsCopiedOutWithoutChroma) {
  std::array<double, 8> grey{};
  {
    auto cam = open(config(V4L2_PIX_FMT_GREY));
    ASSERT_TRUE(cam);
    CameraFrame f;
    ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
    grey = barLuma(f.image);
    cam->release(f);
  }
  auto cam = open(config(V4L2_PIX_FMT_YUYV));
  ASSERT_TRUE(cam);
  EXPECT_EQ(cam->negotiated().bytesperline, 1280u);
  EXPECT_FALSE(cam->negotiated().zero_copy);
  CameraFrame f;
  ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
  EXPECT_EQ(f.image.width, 640);
  EXPECT_GE(f.image.stride, 640);
  const auto yuyv = barLuma(f.image);
  // YUYV is BT.601 limited range: the 75% bars' Y are 180 162 131 112 84 65 35 16 (a chroma
  // byte would read 128 on the white bar). vivid's GREY is full-range Rec. 709 luma, so the
  // two formats differ, but in the same order.
  constexpr std::array<double, 8> kBt601Bars = {180, 162, 131, 112, 84, 65, 35, 16};
  for (int b = 0; b < 8; ++b) EXPECT_NEAR(yuyv[b], kBt601Bars[b], 3.0) << "bar " << b;
  for (int b = 1; b < 8; ++b) EXPECT_LT(grey[b], grey[b - 1]) << "bar " << b;
  cam->release(f);
}

TEST_F(V4l2Kernel, Nv12LumaPlaneIsZeroCopy) {
  auto cam = open(config(V4L2_PIX_FMT_NV12));
  ASSERT_TRUE(cam);
  EXPECT_TRUE(cam->negotiated().zero_copy);
  CameraFrame f;
  ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
  EXPECT_EQ(f.image.stride, static_cast<std::ptrdiff_t>(cam->negotiated().bytesperline));
  const auto bars = barLuma(f.image);
  EXPECT_GT(bars[0], bars[7] + 100.0);  // white over black
  cam->release(f);
}

TEST_F(V4l2Kernel, FrameRateIsNegotiatedAndKeptByTheDevice) {
  V4l2CameraConfig c = config(V4L2_PIX_FMT_GREY);
  c.frame_rate_hz = 30.0;  // vivid's webcam input has 25 and 40 fps but not 30: it rounds
  auto cam = open(c);
  ASSERT_TRUE(cam);
  EXPECT_DOUBLE_EQ(cam->format().frame_rate_hz, 25.0);
  // The device's own clock: buffer timestamps over sequence numbers (gaps included), 30
  // frames. Not a speed check of ours; the tolerance covers the endpoints' scheduling jitter.
  CameraFrame first;
  CameraFrame last;
  ASSERT_EQ(cam->acquire(2 * kSecond, first), IoResult::kOk);
  cam->release(first);
  for (int i = 0; i < 30; ++i) {
    ASSERT_EQ(cam->acquire(2 * kSecond, last), IoResult::kOk);
    cam->release(last);
  }
  const double period_ms = static_cast<double>(last.t_capture_ns - first.t_capture_ns) /
                           (last.sequence - first.sequence) / 1e6;
  EXPECT_NEAR(period_ms, 40.0, 6.0);

  c.frame_rate_hz = 5.0;
  cam.reset();
  cam = open(c);
  ASSERT_TRUE(cam);
  EXPECT_DOUBLE_EQ(cam->format().frame_rate_hz, 5.0);
}

// A consumer slower than the camera (it holds each frame 2.5 periods): with newest_frame it
// is handed the latest capture each time and the backlog is given back unread (counted);
// without, it works through the backlog and every frame it sees is buffer_count-ish periods
// old. Judged against each other in the same VM, so the emulator's speed does not matter.
struct SlowConsumer {
  double mean_age_ms = 0.0;  // capture -> acquire, frames 4..12
  std::uint64_t dropped_stale = 0;
  bool increasing = true;
};

SlowConsumer slowConsumer(V4l2Camera& cam) {
  SlowConsumer out;
  std::uint32_t last_seq = 0;
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < 12; ++i) {
    CameraFrame f;
    if (cam.acquire(2 * kSecond, f) != IoResult::kOk) {
      ADD_FAILURE() << "frame " << i;
      return out;
    }
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    const std::int64_t now = ts.tv_sec * kSecond + ts.tv_nsec;
    if (i > 0 && f.sequence <= last_seq) out.increasing = false;
    last_seq = f.sequence;
    if (i >= 3) {
      sum += 1e-6 * static_cast<double>(now - f.t_capture_ns);
      ++n;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // 2.5 periods at 25 fps
    cam.release(f);
  }
  out.mean_age_ms = sum / n;
  out.dropped_stale = cam.stats().dropped_stale;
  return out;
}

TEST_F(V4l2Kernel, ASlowConsumerGetsTheNewestFrameNotTheBacklog) {
  V4l2CameraConfig c = config(V4L2_PIX_FMT_GREY);
  c.frame_rate_hz = 25.0;
  c.buffer_count = 4;
  c.newest_frame = false;
  auto oldest_first = open(c);
  ASSERT_TRUE(oldest_first);
  const SlowConsumer backlog = slowConsumer(*oldest_first);
  oldest_first.reset();
  c.newest_frame = true;
  auto newest = open(c);
  ASSERT_TRUE(newest);
  const SlowConsumer fresh = slowConsumer(*newest);
  std::printf(
      "slow consumer (100 ms per 40 ms frame, 4 buffers): mean frame age %.1f ms oldest "
      "first, %.1f ms newest first (%llu frames skipped)\n",
      backlog.mean_age_ms, fresh.mean_age_ms, static_cast<unsigned long long>(fresh.dropped_stale));
  EXPECT_TRUE(backlog.increasing);
  EXPECT_TRUE(fresh.increasing);
  EXPECT_EQ(backlog.dropped_stale, 0u);
  EXPECT_GT(fresh.dropped_stale, 0u);
  EXPECT_LT(fresh.mean_age_ms, 0.5 * backlog.mean_age_ms);
}

TEST_F(V4l2Kernel, RefusedFormatsAndSizesAreClearErrors) {
  auto mjpeg = V4l2Camera::create(config(V4L2_PIX_FMT_MJPEG));  // vivid has no MJPEG
  ASSERT_FALSE(mjpeg.ok());
  const std::string& m = mjpeg.error().message;
  EXPECT_NE(m.find("refuses MJPG at 640x480"), std::string::npos) << m;
  EXPECT_NE(m.find("it offers"), std::string::npos) << m;
  EXPECT_NE(m.find("YUYV"), std::string::npos) << m;
  EXPECT_NE(m.find(video_), std::string::npos) << m;

  V4l2CameraConfig odd = config(V4L2_PIX_FMT_GREY);
  odd.width = 1000;
  odd.height = 1000;
  auto size = V4l2Camera::create(odd);
  ASSERT_FALSE(size.ok());
  EXPECT_NE(size.error().message.find("GREY only at"), std::string::npos) << size.error().message;

  auto h264 = V4l2Camera::create(config(V4L2_PIX_FMT_H264));
  ASSERT_FALSE(h264.ok());
  EXPECT_NE(h264.error().message.find("H264 is not supported"), std::string::npos);

  V4l2CameraConfig missing = config(V4L2_PIX_FMT_GREY);
  missing.device_path = "/dev/video9";
  auto none = V4l2Camera::create(missing);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("/dev/video9: open: ENOENT"), std::string::npos)
      << none.error().message;
}

TEST_F(V4l2Kernel, OpenByBusInfo) {
  V4l2CameraConfig c = config(V4L2_PIX_FMT_GREY);
  c.device_path = "/nonexistent";
  c.bus_info = "platform:vivid-000";
  auto cam = open(c);
  ASSERT_TRUE(cam);
  EXPECT_EQ(cam->negotiated().device_path, video_);
  c.bus_info = "usb-0000:00:14.0-9";
  auto none = V4l2Camera::create(c);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("not found among " + video_ + " (platform:vivid-000)"),
            std::string::npos)
      << none.error().message;
}

TEST_F(V4l2Kernel, GainIsSetWhereTheCameraHasItAndExposureIsReportedMissing) {
  V4l2CameraConfig c = config(V4L2_PIX_FMT_GREY);
  c.gain = 42;
  auto cam = open(c);
  ASSERT_TRUE(cam);
  std::int32_t gain = -1;
  std::int32_t autogain = -1;
  ASSERT_EQ(cam->device()->getControl(V4L2_CID_GAIN, gain), 0);
  ASSERT_EQ(cam->device()->getControl(V4L2_CID_AUTOGAIN, autogain), 0);
  EXPECT_EQ(gain, 42);
  EXPECT_EQ(autogain, 0);
  cam.reset();

  c.gain = 300;
  auto high = V4l2Camera::create(c);
  ASSERT_FALSE(high.ok());
  EXPECT_NE(high.error().message.find("gain 300 is outside 0..255"), std::string::npos)
      << high.error().message;

  c.gain.reset();
  c.exposure_100us = 100;
  auto exposure = V4l2Camera::create(c);
  ASSERT_FALSE(exposure.ok());
  EXPECT_NE(exposure.error().message.find("no settable exposure control"), std::string::npos)
      << exposure.error().message;
}

TEST_F(V4l2Kernel, HeldBuffersStarveTheQueueAndTheGapShowsInTheSequence) {
  V4l2CameraConfig c = config(V4L2_PIX_FMT_GREY);
  c.buffer_count = 3;
  auto cam = open(c);
  ASSERT_TRUE(cam);
  ASSERT_EQ(cam->negotiated().buffer_count, 3);
  std::array<CameraFrame, 3> held;
  for (CameraFrame& f : held) ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
  // Three distinct buffers, all with us: nothing can be captured.
  EXPECT_NE(held[0].image.data, held[1].image.data);
  EXPECT_NE(held[1].image.data, held[2].image.data);
  CameraFrame f;
  EXPECT_EQ(cam->acquire(300'000'000, f), IoResult::kWouldBlock);
  cam->release(held[0]);
  ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
  // vivid kept counting frames while it had no buffer: the sequence jumps.
  EXPECT_GT(f.sequence, held[2].sequence + 1);
  cam->release(f);
  cam->release(held[1]);
  cam->release(held[2]);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
    cam->release(f);
  }
  EXPECT_EQ(cam->counters().frames_ok, 7u);
}

TEST_F(V4l2Kernel, StreamingStopsAndStartsAgain) {
  auto cam = open(config(V4L2_PIX_FMT_GREY));
  ASSERT_TRUE(cam);
  CameraFrame f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
    cam->release(f);
  }
  ASSERT_TRUE(cam->stop().ok());
  EXPECT_EQ(cam->acquire(100'000'000, f), IoResult::kError);
  EXPECT_FALSE(cam->stop().ok());
  ASSERT_TRUE(cam->start().ok());
  ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
  EXPECT_LT(f.sequence, 2u);  // a new stream counts from 0
  cam->release(f);
  EXPECT_EQ(cam->state(), CameraState::kConnected);
}

TEST_F(V4l2Kernel, ErrorFlaggedBuffersAreDroppedAndCounted) {
  auto cam = open(config(V4L2_PIX_FMT_GREY));
  ASSERT_TRUE(cam);
  CameraFrame f;
  ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
  cam->release(f);
  press(*cam, "Inject V4L2_BUF_FLAG_ERROR");
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);  // only good frames come out
    cam->release(f);
  }
  EXPECT_EQ(cam->counters().dropped_error_flag, 1u);
  EXPECT_EQ(cam->counters().frames_ok, 5u);
}

TEST_F(V4l2Kernel, FatalStreamErrorIsRecoveredByReopening) {
  auto cam = open(config(V4L2_PIX_FMT_GREY));
  ASSERT_TRUE(cam);
  CameraFrame f;
  ASSERT_EQ(cam->acquire(2 * kSecond, f), IoResult::kOk);
  cam->release(f);
  press(*cam, "Inject Fatal Streaming Error");  // vb2_queue_error: DQBUF fails with EIO
  IoResult r = IoResult::kWouldBlock;
  for (int i = 0; i < 20 && r != IoResult::kOk; ++i) r = cam->acquire(kSecond, f);
  ASSERT_EQ(r, IoResult::kOk);
  cam->release(f);
  EXPECT_EQ(cam->stats().disconnects, 1u);
  EXPECT_EQ(cam->stats().last_errno, EIO);
  EXPECT_EQ(cam->counters().reopen_count, 1u);
  EXPECT_EQ(cam->state(), CameraState::kConnected);
}

TEST_F(V4l2Kernel, UnpluggedCameraIsReportedAndReopenedWithoutRestart) {
  V4l2CameraConfig c = config(V4L2_PIX_FMT_GREY);
  c.bus_info = "platform:vivid-000";  // found again wherever it comes back
  c.reopen_initial_ns = 20'000'000;
  c.reopen_max_ns = 200'000'000;
  auto cam = open(c);
  ASSERT_TRUE(cam);
  CameraFrame held;
  ASSERT_EQ(cam->acquire(2 * kSecond, held), IoResult::kOk);
  const std::uint8_t white = held.image.at(40, 240);

  press(*cam, "Disconnect");  // vivid unregisters its nodes, as a USB unplug does
  CameraFrame f;
  EXPECT_EQ(cam->acquire(500'000'000, f), IoResult::kWouldBlock);
  EXPECT_EQ(cam->state(), CameraState::kDisconnected);
  EXPECT_EQ(cam->stats().disconnects, 1u);
  EXPECT_EQ(cam->stats().last_errno, ENODEV);
  EXPECT_EQ(cam->device(), nullptr);
  // The frame we held is still readable: its mapping outlives the device.
  EXPECT_EQ(held.image.at(40, 240), white);
  // Reopening keeps failing while the device is gone (back-off: 20, 40, 80 ms...).
  EXPECT_EQ(cam->acquire(300'000'000, f), IoResult::kWouldBlock);
  EXPECT_GE(cam->stats().reopen_failures, 2u);
  EXPECT_EQ(cam->counters().reopen_count, 0u);

  // Releasing the held frame unmaps the old buffers; with its last user gone, vivid
  // registers its nodes again (vivid_reconnect): the camera is plugged back in.
  cam->release(held);
  EXPECT_EQ(cam->stats().stale_releases, 1u);
  IoResult r = IoResult::kWouldBlock;
  for (int i = 0; i < 20 && r != IoResult::kOk; ++i) r = cam->acquire(kSecond, f);
  ASSERT_EQ(r, IoResult::kOk);
  EXPECT_EQ(cam->state(), CameraState::kConnected);
  EXPECT_EQ(cam->counters().reopen_count, 1u);
  EXPECT_GT(barLuma(f.image)[0], barLuma(f.image)[7] + 100.0);
  EXPECT_LT(f.sequence, 5u);  // a new stream
  cam->release(f);
}

}  // namespace
}  // namespace ssl::drivers
