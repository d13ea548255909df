// record-bench: what recording costs: the vision thread's tap (copy into the pool, ring push)
// against a plain copy of the frame, and the writer's encode + write per frame (PNG default,
// PNG fast, raw), and a replay's decode, on a simulated 640x480 frame.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io/image_io.hpp"
#include "recording/recorder.hpp"
#include "sim/sim_world.hpp"
#include "sim_io/sim_yaml.hpp"

namespace {

namespace fs = std::filesystem;

// The facing world's first frame: the target 4 m ahead, the camera's noise and backscatter.
const ssl::Image<std::uint8_t>& simFrame() {
  static const ssl::Image<std::uint8_t> frame = [] {
    auto c = ssl::sim_io::loadSimConfig(SSL_SOURCE_DIR "/sim/config/starbug.yaml",
                                        SSL_SOURCE_DIR "/tests/integration/worlds/facing.yaml");
    if (!c) std::abort();
    auto w = ssl::sim::SimWorld::create(*c, 1);
    if (!w) std::abort();
    struct Grab : ssl::sim::SampleSink {
      ssl::sim::FrameEvent f;
      bool got = false;
      void onFrame(const ssl::sim::FrameEvent& e) override {
        f = e;
        got = true;
      }
    } grab;
    while (!grab.got) w->step(2'000'000, &grab);
    return w->renderFrame(grab.f);
  }();
  return frame;
}

std::string benchDir(const char* name) {
  const fs::path p =
      fs::temp_directory_path() / ("ssl-record-bench-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  return p.string();
}

// Baseline: copying the frame's rows into another buffer (what the tap must at least do).
void BM_CopyFrame(benchmark::State& state) {
  const ssl::Image<std::uint8_t>& f = simFrame();
  ssl::Image<std::uint8_t> dst(f.width(), f.height());
  for (auto _ : state) {
    for (int y = 0; y < f.height(); ++y) {
      std::memcpy(dst.view().row(y), f.view().row(y), static_cast<std::size_t>(f.width()));
    }
    benchmark::DoNotOptimize(dst.view().row(0));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CopyFrame);

// The vision thread's cost of recording a frame: Recorder::offerFrame with a free buffer.
// The writer's drain (raw files) runs outside the timing every kPoolFrames frames.
void BM_TapOfferFrame(benchmark::State& state) {
  const ssl::Image<std::uint8_t>& f = simFrame();
  ssl::recording::RecorderOptions o;
  o.dir = benchDir("tap");
  o.header.width = f.width();
  o.header.height = f.height();
  o.header.format = ssl::recording::FrameFormat::kRaw;
  auto rec = ssl::recording::Recorder::open(o);
  if (!rec) {
    state.SkipWithError(rec.error().message.c_str());
    return;
  }
  ssl::hal::CameraFrame frame;
  frame.image = f.view();
  std::size_t n = 0;
  for (auto _ : state) {
    (*rec)->offerFrame(frame);
    ++frame.sequence;
    if (++n % ssl::recording::Recorder::kPoolFrames == 0) {
      state.PauseTiming();
      (*rec)->drain();
      state.ResumeTiming();
    }
  }
  (void)(*rec)->finish(0);
  if ((*rec)->counters().frames_dropped != 0) state.SkipWithError("frames dropped: not measured");
  fs::remove_all(o.dir);
}
BENCHMARK(BM_TapOfferFrame);

// The writer's cost per frame, file write (to the page cache) included.
template <typename Write>
void encodeBench(benchmark::State& state, const char* name, const char* ext, Write write) {
  const ssl::Image<std::uint8_t>& f = simFrame();
  const std::string dir = benchDir(name);
  fs::create_directories(dir);
  const std::string path = dir + "/frame" + ext;
  for (auto _ : state) {
    const ssl::Status s = write(path, f.view());
    if (!s) {
      state.SkipWithError(s.error().message.c_str());
      break;
    }
  }
  state.counters["bytes"] = static_cast<double>(fs::file_size(path));
  state.counters["percent_of_raw"] =
      100.0 * static_cast<double>(fs::file_size(path)) / (f.width() * f.height());
  fs::remove_all(dir);
}

void BM_WritePngDefault(benchmark::State& state) {
  encodeBench(state, "png", ".png",
              [](const std::string& p, auto v) { return ssl::io::writePng(p, v); });
}
BENCHMARK(BM_WritePngDefault)->Unit(benchmark::kMillisecond);

void BM_WritePngFast(benchmark::State& state) {
  encodeBench(state, "pngfast", ".png",
              [](const std::string& p, auto v) { return ssl::io::writePngFast(p, v); });
}
BENCHMARK(BM_WritePngFast)->Unit(benchmark::kMillisecond);

void BM_WriteRaw(benchmark::State& state) {
  encodeBench(state, "raw", ".pgm",
              [](const std::string& p, auto v) { return ssl::io::writePgm(p, v); });
}
BENCHMARK(BM_WriteRaw)->Unit(benchmark::kMillisecond);

// A replay's cost per frame: reading and decoding a recorded file.
void BM_ReadRecordedPng(benchmark::State& state) {
  const std::string dir = benchDir("read");
  fs::create_directories(dir);
  const std::string path = dir + "/frame.png";
  if (!ssl::io::writePngFast(path, simFrame().view())) {
    state.SkipWithError("write failed");
    return;
  }
  for (auto _ : state) {
    auto img = ssl::io::readImage(path);
    benchmark::DoNotOptimize(img);
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_ReadRecordedPng)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
