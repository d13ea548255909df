// SimCameraDevice: render into pooled buffers, hand them over through SPSC rings.
#include "sim/hal/sim_camera_device.hpp"

#include <algorithm>
#include <utility>

namespace ssl::sim {

SimCameraDevice::SimCameraDevice(const CameraParams& params, const hal::Clock& clock,
                                 SleepFn sleep_for)
    : clock_(clock), sleep_for_(std::move(sleep_for)) {
  format_.width = params.intrinsics.width;
  format_.height = params.intrinsics.height;
  format_.frame_rate_hz = params.fps;
  for (int i = 0; i < kBuffers; ++i) {
    buffers_[static_cast<std::size_t>(i)].reset(format_.width, format_.height);
    (void)free_.tryPush(i);
  }
  last_image_.reset(format_.width, format_.height);
}

bool SimCameraDevice::deliver(const FrameEvent& frame, const SimWorld& world) {
  if (unplugged_.load(std::memory_order_relaxed)) {
    dropped_unplugged_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  int index = -1;
  if (!free_.tryPop(&index)) {
    dropped_no_buffer_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  Image<std::uint8_t>& buf = buffers_[static_cast<std::size_t>(index)];
  if (frozen_.load(std::memory_order_relaxed) && have_last_) {
    const std::int64_t t_capture_ns = clock_.nowNs();
    for (int y = 0; y < buf.height(); ++y) {
      std::copy_n(last_image_.view().row(y), buf.width(), buf.view().row(y));
    }
    (void)ready_.tryPush(Ready{index, frame.sequence, t_capture_ns});
    return true;
  }
  const Image<std::uint8_t> img = world.renderFrame(frame);
  // Stamped once rendered, as a camera stamps a frame when its exposure is read out: in real
  // time, rendering takes 13-18 ms of the simulator's CPU, which is not the service's latency
  // (in lock-step the clock does not move while rendering, so nothing changes there).
  const std::int64_t t_capture_ns = clock_.nowNs();
  if (img.width() != buf.width() || img.height() != buf.height()) {
    // Cannot happen with a valid configuration; counted like a driver's wrong-size frame.
    dropped_size_.fetch_add(1, std::memory_order_relaxed);
    (void)free_.tryPush(index);  // never fails: the buffer was just taken from it
    return false;
  }
  for (int y = 0; y < img.height(); ++y) {
    std::copy_n(img.view().row(y), img.width(), buf.view().row(y));
    std::copy_n(img.view().row(y), img.width(), last_image_.view().row(y));
  }
  have_last_ = true;
  (void)ready_.tryPush(Ready{index, frame.sequence, t_capture_ns});  // room for all buffers
  return true;
}

namespace {
constexpr std::int64_t kPollNs = 200'000;  // see the class comment
}  // namespace

hal::IoResult SimCameraDevice::acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) {
  if (unplugged_.load(std::memory_order_relaxed)) return hal::IoResult::kError;
  Ready r;
  if (!ready_.tryPop(&r)) {
    if (!sleep_for_ || timeout_ns <= 0) return hal::IoResult::kWouldBlock;
    const std::int64_t deadline_ns = clock_.nowNs() + timeout_ns;
    while (!ready_.tryPop(&r)) {
      const std::int64_t left_ns = deadline_ns - clock_.nowNs();
      if (left_ns <= 0) return hal::IoResult::kWouldBlock;
      sleep_for_(std::min<std::int64_t>(left_ns, kPollNs));
    }
  }
  const Image<std::uint8_t>& buf = buffers_[static_cast<std::size_t>(r.index)];
  frame.image = buf.view();
  frame.sequence = r.sequence;
  frame.t_capture_ns = r.t_capture_ns;
  frame.buffer_index = r.index;
  held_[static_cast<std::size_t>(r.index)].store(true, std::memory_order_relaxed);
  frames_ok_.fetch_add(1, std::memory_order_relaxed);
  return hal::IoResult::kOk;
}

void SimCameraDevice::release(const hal::CameraFrame& frame) {
  if (frame.buffer_index < 0 || frame.buffer_index >= kBuffers ||
      !held_[static_cast<std::size_t>(frame.buffer_index)].exchange(false)) {
    bad_releases_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  (void)free_.tryPush(frame.buffer_index);
}

hal::CameraCounters SimCameraDevice::counters() const {
  hal::CameraCounters c;
  c.frames_ok = frames_ok_.load(std::memory_order_relaxed);
  c.dropped_size = dropped_size_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace ssl::sim
