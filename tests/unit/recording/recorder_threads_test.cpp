// Recorder under threads: a vision and a CAN producer against the writer thread (label tsan):
// every frame is either written, intact and in order, or counted as dropped; so is every CAN frame.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/candump_log.hpp"
#include "io/image_io.hpp"
#include "recording/recorder.hpp"
#include "recording/recording_manifest.hpp"

namespace ssl::recording {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr std::uint32_t kFrames = 3000;
constexpr std::uint32_t kCanFrames = 50000;

// Frame s: every pixel of row y is (s + y) mod 256, so a torn or mixed-up copy shows.
void paint(Image<std::uint8_t>& img, std::uint32_t s) {
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      img.view().row(y)[x] = static_cast<std::uint8_t>((s + static_cast<std::uint32_t>(y)) & 0xFF);
    }
  }
}

TEST(RecorderThreads, EveryFrameWrittenIntactOrCounted) {
  const fs::path dir =
      fs::path(SSL_BINARY_DIR) / "tests" / "recorder_threads" / std::to_string(::getpid());
  fs::remove_all(dir);
  RecorderOptions o;
  o.dir = dir.string();
  o.header.width = kWidth;
  o.header.height = kHeight;
  o.header.format = FrameFormat::kRaw;
  auto rec = Recorder::open(o);
  ASSERT_TRUE(rec) << rec.error().message;
  Recorder& r = **rec;
  r.start(1);
  std::thread vision([&] {
    // A wider stride than the width: the tap must copy row by row.
    Image<std::uint8_t> img(kWidth + 16, kHeight);
    for (std::uint32_t s = 0; s < kFrames; ++s) {
      paint(img, s);
      hal::CameraFrame f;
      f.image = ImageView<const std::uint8_t>{img.view().data, kWidth, kHeight, img.view().stride};
      f.sequence = s;
      f.t_capture_ns = 1000 * static_cast<std::int64_t>(s);
      r.offerFrame(f);
      // About a camera's pace, so the writer runs between the frames (and sometimes not).
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
  });
  std::thread can([&] {
    for (std::uint32_t i = 0; i < kCanFrames; ++i) {
      const hal::CanFrame f = hal::CanFrame::extended(
          i, {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8)},
          1000 * static_cast<std::int64_t>(i));
      r.offerCan(f, (i & 1) != 0 ? 'T' : 'R');
      if (i % 16 == 0) std::this_thread::sleep_for(std::chrono::microseconds(1));
    }
  });
  vision.join();
  can.join();
  ASSERT_TRUE(r.finish(1000 * static_cast<std::int64_t>(kFrames)));
  const RecorderCounters c = r.counters();
  std::printf("frames: %llu written, %llu dropped; CAN: %llu written, %llu dropped\n",
              static_cast<unsigned long long>(c.frames_written),
              static_cast<unsigned long long>(c.frames_dropped),
              static_cast<unsigned long long>(c.can_written),
              static_cast<unsigned long long>(c.can_dropped));
  EXPECT_EQ(c.frames_offered, kFrames);
  EXPECT_EQ(c.frames_written + c.frames_dropped, kFrames);
  EXPECT_GT(c.frames_written, 0U);
  EXPECT_EQ(c.can_written + c.can_dropped, kCanFrames);
  EXPECT_EQ(c.write_errors, 0U);

  // The manifest lists the written frames in order; each file holds the frame it names.
  auto m = loadManifest(dir.string());
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE(m->errors.empty());
  ASSERT_EQ(m->frames.size(), c.frames_written);
  std::uint32_t last = 0;
  for (std::size_t i = 0; i < m->frames.size(); ++i) {
    const ManifestFrame& f = m->frames[i];
    if (i > 0) {
      EXPECT_GT(f.sequence, last);
    }
    last = f.sequence;
    EXPECT_EQ(f.t_capture_ns, 1000 * static_cast<std::int64_t>(f.sequence));
    auto img = io::readImage((dir / f.file).string());
    ASSERT_TRUE(img) << img.error().message;
    Image<std::uint8_t> want(kWidth, kHeight);
    paint(want, f.sequence);
    for (int y = 0; y < kHeight; ++y) {
      ASSERT_EQ(0, std::memcmp(img->view().row(y), want.view().row(y), kWidth))
          << f.file << " row " << y << " is not frame " << f.sequence << "'s";
    }
  }
  // The CAN log: in order, with the directions.
  std::ifstream in(dir / kCanLogFile);
  auto records = hal::readCandumpLog(in, "can.log");
  ASSERT_TRUE(records.ok()) << records.error().message;
  ASSERT_EQ(records->size(), c.can_written);
  std::uint32_t prev = 0;
  for (std::size_t i = 0; i < records->size(); ++i) {
    const hal::CandumpRecord& rr = (*records)[i];
    if (i > 0) {
      ASSERT_GT(rr.frame.id, prev);
    }
    prev = rr.frame.id;
    EXPECT_EQ(rr.direction, (rr.frame.id & 1) != 0 ? 'T' : 'R');
    EXPECT_EQ(rr.frame.data[0], static_cast<std::uint8_t>(rr.frame.id));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ssl::recording
