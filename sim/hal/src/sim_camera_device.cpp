// SimCameraDevice: render into the pool's buffers (hal::FramePool), with the camera's faults.
#include "sim/hal/sim_camera_device.hpp"

#include <algorithm>
#include <utility>

namespace ssl::sim {
namespace {
constexpr std::int64_t kPollNs = 200'000;  // see the class comment
}  // namespace

SimCameraDevice::SimCameraDevice(const CameraParams& params, const hal::Clock& clock,
                                 SleepFn sleep_for)
    : clock_(clock),
      format_{params.intrinsics.width, params.intrinsics.height, params.fps},
      pool_(format_.width, format_.height, clock, std::move(sleep_for), kPollNs) {
  last_image_.reset(format_.width, format_.height);
}

bool SimCameraDevice::deliver(const FrameEvent& frame, const SimWorld& world) {
  if (unplugged_.load(std::memory_order_relaxed)) {
    dropped_unplugged_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const int index = pool_.take();
  if (index < 0) return false;  // the consumer holds every buffer (counted by the pool)
  const ImageView<std::uint8_t> buf = pool_.buffer(index);
  if (frozen_.load(std::memory_order_relaxed) && have_last_) {
    const std::int64_t t_capture_ns = clock_.nowNs();
    for (int y = 0; y < buf.height; ++y) {
      std::copy_n(last_image_.view().row(y), buf.width, buf.row(y));
    }
    pool_.queue(index, frame.sequence, t_capture_ns);
    return true;
  }
  const Image<std::uint8_t> img = world.renderFrame(frame);
  // Stamped once rendered, as a camera stamps a frame when its exposure is read out: in real
  // time, rendering takes 13-18 ms of the simulator's CPU, which is not the service's latency
  // (in lock-step the clock does not move while rendering, so nothing changes there).
  const std::int64_t t_capture_ns = clock_.nowNs();
  if (img.width() != buf.width || img.height() != buf.height) {
    // Cannot happen with a valid configuration; counted like a driver's wrong-size frame.
    dropped_size_.fetch_add(1, std::memory_order_relaxed);
    pool_.giveBack(index);
    return false;
  }
  for (int y = 0; y < img.height(); ++y) {
    std::copy_n(img.view().row(y), img.width(), buf.row(y));
    std::copy_n(img.view().row(y), img.width(), last_image_.view().row(y));
  }
  have_last_ = true;
  pool_.queue(index, frame.sequence, t_capture_ns);
  return true;
}

hal::IoResult SimCameraDevice::acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) {
  if (unplugged_.load(std::memory_order_relaxed)) return hal::IoResult::kError;
  return pool_.acquire(timeout_ns, frame);
}

void SimCameraDevice::release(const hal::CameraFrame& frame) { (void)pool_.release(frame); }

hal::CameraCounters SimCameraDevice::counters() const {
  hal::CameraCounters c;
  c.frames_ok = pool_.framesOk();
  c.dropped_size = dropped_size_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace ssl::sim
