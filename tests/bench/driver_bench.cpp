// ssl-driver-bench: V4L2 capture latency and CPU per frame on vivid, CAN RawCommand encode+send.
//
// Run inside the kernel-test VM (the devices exist only there):
//   scripts/vm/run-in-vm.sh -- build/default/tests/bench/ssl-driver-bench
// Under qemu TCG every instruction is emulated, so absolute figures are not those of a real
// machine; the ratios between formats and between encode and send still say where time goes.
#include <benchmark/benchmark.h>
#include <linux/videodev2.h>
#include <time.h>
#include <turbojpeg.h>

#include <cstdlib>
#include <memory>
#include <vector>

#include "base/image.hpp"
#include "drivers/luma_copy.hpp"
#include "drivers/mjpeg_decoder.hpp"
#include "drivers/socketcan_bus.hpp"
#include "drivers/v4l2_camera.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/dronecan/transfer_encoder.hpp"

namespace {

using ssl::drivers::SocketCanBus;
using ssl::drivers::V4l2Camera;
using ssl::drivers::V4l2CameraConfig;
using ssl::hal::IoResult;

std::int64_t monoNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

const char* env(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : fallback;
}

// One iteration = one frame: wait for it, then release it. CPU time per iteration is this
// thread's CPU per frame (ioctls, poll, and the luma copy for YUYV); vivid's kernel thread,
// which draws the frames, is not in it. The counter latency_ms is capture-to-available: from
// the buffer's timestamp (vivid stamps it when it starts filling the frame) to acquire()
// returning. vivid stamps "end of frame" by default: the start of its fill plus 0.9 frame
// periods, a time still to come when the buffer is done. Its "Timestamp Source" control set
// to "Start of Exposure" makes the stamp the start of the fill, so the latency is vivid's
// fill time plus the wake-up and dequeue.
void captureFrames(benchmark::State& state, std::uint32_t fourcc) {
  V4l2CameraConfig config;
  config.device_path = env("SSL_VM_VIDEO", "/dev/video0");
  config.pixel_formats = {fourcc};
  config.frame_rate_hz = 25.0;  // vivid's maximum at 640x480
  auto cam = V4l2Camera::create(config);
  if (!cam.ok()) {
    state.SkipWithError(cam.error().message.c_str());
    return;
  }
  if (const auto* dev = cam.value()->device(); dev != nullptr) {
    if (auto src = dev->findControl("Timestamp Source"); src.ok()) {
      (void)dev->setControl(src->id, 1);
    }
  }
  double latency_sum_ns = 0.0;
  std::int64_t frames = 0;
  ssl::hal::CameraFrame f;
  // Two frames to settle (the first comes from a cold start).
  for (int i = 0; i < 2; ++i) {
    if (cam.value()->acquire(2'000'000'000, f) == IoResult::kOk) cam.value()->release(f);
  }
  for (auto _ : state) {
    if (cam.value()->acquire(2'000'000'000, f) != IoResult::kOk) {
      state.SkipWithError("no frame within 2 s");
      return;
    }
    latency_sum_ns += static_cast<double>(monoNs() - f.t_capture_ns);
    ++frames;
    benchmark::DoNotOptimize(f.image.data[0]);
    cam.value()->release(f);
  }
  state.counters["latency_ms"] = latency_sum_ns / static_cast<double>(frames) / 1e6;
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(captureFrames, grey_640x480, V4L2_PIX_FMT_GREY)->Iterations(50)->UseRealTime();
BENCHMARK_CAPTURE(captureFrames, yuyv_640x480, V4L2_PIX_FMT_YUYV)->Iterations(50)->UseRealTime();
BENCHMARK_CAPTURE(captureFrames, nv12_640x480, V4L2_PIX_FMT_NV12)->Iterations(50)->UseRealTime();

// The per-frame work of the two non-zero-copy formats, alone (no device: runs anywhere, so
// host and VM figures can be compared to see the emulation's cost).
void lumaCopyYuyv(benchmark::State& state) {
  std::vector<std::uint8_t> yuyv(1280 * 480, 0x80);
  ssl::Image<std::uint8_t> luma(640, 480);
  for (auto _ : state) {
    ssl::drivers::copyPackedLuma(yuyv.data(), 1280, 0, luma.view());
    benchmark::DoNotOptimize(luma.data()[0]);
  }
}
BENCHMARK(lumaCopyYuyv);

void mjpegDecode(benchmark::State& state) {
  // A 640x480 4:2:2 frame of quality 80 (typical UVC MJPEG) with gradients and edges.
  std::vector<std::uint8_t> rgb(640 * 480 * 3);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      std::uint8_t* p = &rgb[static_cast<std::size_t>((y * 640 + x) * 3)];
      p[0] = static_cast<std::uint8_t>(x * 255 / 640);
      p[1] = static_cast<std::uint8_t>(((x / 40 + y / 40) % 2) * 200);
      p[2] = static_cast<std::uint8_t>(y * 255 / 480);
    }
  }
  tjhandle enc = tjInitCompress();
  unsigned char* jpeg = nullptr;
  unsigned long size = 0;
  tjCompress2(enc, rgb.data(), 640, 0, 480, TJPF_RGB, &jpeg, &size, TJSAMP_422, 80, 0);
  auto dec = ssl::drivers::MjpegDecoder::create();
  ssl::Image<std::uint8_t> luma(640, 480);
  for (auto _ : state) {
    if (dec->decodeLuma(jpeg, size, luma.view()) != ssl::drivers::JpegResult::kOk) {
      state.SkipWithError("decode failed");
      break;
    }
  }
  state.counters["jpeg_kB"] = static_cast<double>(size) / 1024.0;
  tjFree(jpeg);
  tjDestroy(enc);
}
BENCHMARK(mjpegDecode)->Unit(benchmark::kMillisecond);

ssl::hal::dronecan::msg::RawCommand fourThrusters() {
  ssl::hal::dronecan::msg::RawCommand cmd;
  cmd.count = 4;
  cmd.cmd = {4096, -4096, 0, 8191};
  return cmd;
}

// The pure part: RawCommand (4 x int14 = 7 bytes, one frame) serialised and framed.
void rawCommandEncode(benchmark::State& state) {
  const auto cmd = fourThrusters();
  ssl::hal::dronecan::MessageHeader header;
  header.priority = 8;
  header.data_type_id = cmd.kType.id;
  header.data_type_signature = cmd.kType.signature;
  header.source_node_id = 10;
  std::array<std::uint8_t, 64> payload{};
  std::array<ssl::hal::CanFrame, 4> frames{};
  for (auto _ : state) {
    const std::size_t n = cmd.encode(payload);
    header.transfer_id = static_cast<std::uint8_t>((header.transfer_id + 1) & 31);
    benchmark::DoNotOptimize(ssl::hal::dronecan::encodeTransfer(
        header, std::span<const std::uint8_t>(payload.data(), n), frames));
  }
}
BENCHMARK(rawCommandEncode);

// Encode + send through the kernel: DroneCanNode::publish on a SocketCanBus on vcan0.
void rawCommandEncodeSend(benchmark::State& state) {
  ssl::drivers::SocketCanConfig config;
  config.interface = env("SSL_VM_CAN", "vcan0");
  auto bus = SocketCanBus::open(config);
  if (!bus.ok()) {
    state.SkipWithError(bus.error().message.c_str());
    return;
  }
  ssl::hal::dronecan::NodeConfig node_config;
  node_config.node_id = 10;
  node_config.heartbeat_period_ns = 1'000'000'000'000;  // no heartbeat inside the loop
  ssl::hal::dronecan::DroneCanNode node(*bus.value(), node_config);
  const auto cmd = fourThrusters();
  std::int64_t failures = 0;
  for (auto _ : state) {
    if (node.publish(cmd, 8, 0) != IoResult::kOk) ++failures;
  }
  state.counters["failures"] = static_cast<double>(failures);
}
BENCHMARK(rawCommandEncodeSend);

}  // namespace

BENCHMARK_MAIN();
