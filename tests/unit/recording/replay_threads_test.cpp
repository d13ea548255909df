// Paced replay under threads (label tsan): a feeder on a PacedClock against a vision and a CAN
// consumer, as auv-homing --replay runs it: every frame is the recorded one or counted as dropped.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "hal/clock.hpp"
#include "recording/recorder.hpp"
#include "recording/replay_hal.hpp"

namespace ssl::recording {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr std::uint32_t kFrames = 400;        // one a millisecond: 0.4 s of replay
constexpr std::int64_t kStartNs = 5'000'000;  // the recording's clock does not start at 0

void paint(Image<std::uint8_t>& img, std::uint32_t s) {
  for (int y = 0; y < img.height(); ++y) {
    std::memset(img.view().row(y), static_cast<int>((s * 7 + static_cast<std::uint32_t>(y)) & 0xFF),
                static_cast<std::size_t>(img.width()));
  }
}

TEST(ReplayThreads, PacedReplayDeliversTheRecordingToConsumerThreads) {
  const fs::path dir =
      fs::path(SSL_BINARY_DIR) / "tests" / "replay_threads" / std::to_string(::getpid());
  fs::remove_all(dir);
  {
    // A synthetic recording: a frame every ms and two received CAN frames around it.
    RecorderOptions o;
    o.dir = dir.string();
    o.header.width = kWidth;
    o.header.height = kHeight;
    o.header.frame_rate_hz = 1000.0;
    o.header.format = FrameFormat::kRaw;
    o.header.start_ns = kStartNs;
    auto rec = Recorder::open(o);
    ASSERT_TRUE(rec) << rec.error().message;
    Image<std::uint8_t> img(kWidth, kHeight);
    for (std::uint32_t s = 0; s < kFrames; ++s) {
      const std::int64_t t = kStartNs + 1'000'000 * static_cast<std::int64_t>(s);
      (*rec)->offerCan(hal::CanFrame::extended(2 * s, {1}, t + 250'000), 'R');
      (*rec)->offerCan(hal::CanFrame::extended(2 * s + 1, {2}, t + 750'000), 'R');
      paint(img, s);
      hal::CameraFrame f;
      f.image = img.view();
      f.sequence = s;
      f.t_capture_ns = t;
      (*rec)->offerFrame(f);
      (*rec)->drain();
    }
    ASSERT_TRUE((*rec)->finish(kStartNs + 1'000'000 * static_cast<std::int64_t>(kFrames)));
  }
  auto m = loadManifest(dir.string());
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->frames.size(), kFrames);

  hal::SteadyClock steady;
  PacedClock clock(steady, kStartNs);
  ReplayHal::Options opt;
  opt.clock = &clock;
  opt.sleep_for = [](std::int64_t ns) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
  };
  std::vector<std::string> errors;
  opt.on_error = [&](const std::string& e) { errors.push_back(e); };
  auto r = ReplayHal::open(dir.string(), std::move(m).value(), opt);
  ASSERT_TRUE(r) << r.error().message;
  ReplayHal& replay = **r;

  EXPECT_EQ(clock.nowNs(), kStartNs);  // held at the start until start()
  clock.start();
  std::atomic<bool> fed{false};
  std::thread feeder([&] {
    while (!replay.exhausted()) {
      replay.deliverUntil(clock.nowNs());
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    fed.store(true);
  });
  std::uint64_t frames_seen = 0, frames_bad = 0;
  std::thread vision([&] {
    hal::Camera& cam = replay.camera();
    Image<std::uint8_t> want(kWidth, kHeight);
    std::int64_t last_t = -1;
    for (;;) {
      hal::CameraFrame f;
      const bool done = fed.load();  // read before the acquire: nothing comes after it
      if (cam.acquire(2'000'000, f) != hal::IoResult::kOk) {
        if (done) break;
        continue;
      }
      paint(want, f.sequence);
      bool ok = f.t_capture_ns == kStartNs + 1'000'000 * static_cast<std::int64_t>(f.sequence) &&
                f.t_capture_ns > last_t;
      for (int y = 0; ok && y < kHeight; ++y) {
        ok = std::memcmp(f.image.row(y), want.view().row(y), kWidth) == 0;
      }
      last_t = f.t_capture_ns;
      frames_bad += ok ? 0 : 1;
      ++frames_seen;
      cam.release(f);
    }
  });
  std::uint64_t can_seen = 0, can_out_of_order = 0;
  std::thread can([&] {
    hal::CanBus& bus = replay.canBus();
    std::int64_t last_id = -1;
    for (;;) {
      hal::CanFrame f;
      const bool done = fed.load();
      if (bus.receive(f) != hal::IoResult::kOk) {
        if (done) break;
        std::this_thread::sleep_for(std::chrono::microseconds(100));
        continue;
      }
      can_out_of_order += static_cast<std::int64_t>(f.id) > last_id ? 0 : 1;
      last_id = f.id;
      ++can_seen;
      (void)bus.send(hal::CanFrame::standard(0x10, {0}));  // sends run against the feeder too
    }
  });
  feeder.join();
  vision.join();
  can.join();

  const ReplayCounters& c = replay.counters();
  std::printf("frames: %llu delivered, %llu dropped (consumer behind); CAN: %llu received\n",
              static_cast<unsigned long long>(c.frames_delivered),
              static_cast<unsigned long long>(c.frames_dropped),
              static_cast<unsigned long long>(can_seen));
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(c.frames_delivered + c.frames_dropped, kFrames);
  EXPECT_EQ(c.frames_unreadable, 0U);
  EXPECT_EQ(frames_seen, c.frames_delivered);
  EXPECT_GT(frames_seen, 0U);
  EXPECT_EQ(frames_bad, 0U);
  EXPECT_EQ(c.can_delivered, 2U * kFrames);
  EXPECT_EQ(can_seen + replay.canBus().counters().rx_overflow, 2U * kFrames);
  EXPECT_EQ(can_out_of_order, 0U);
  EXPECT_EQ(replay.sendCounters().sent, can_seen);
  EXPECT_EQ(replay.sendCounters().unrecorded, can_seen);  // nothing sent was recorded
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ssl::recording
