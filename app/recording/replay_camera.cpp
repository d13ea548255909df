// ReplayCamera: the feeder copies due frames into the pool's buffers; the service acquires them.
#include "recording/replay_camera.hpp"

#include <algorithm>
#include <utility>

namespace ssl::recording {

ReplayCamera::ReplayCamera(const hal::CameraFormat& format, const hal::Clock& clock,
                           SleepFn sleep_for)
    : format_(format), pool_(format.width, format.height, clock, std::move(sleep_for), 1'000'000) {}

bool ReplayCamera::deliver(ImageView<const std::uint8_t> image, std::uint32_t sequence,
                           std::int64_t t_capture_ns) {
  if (image.width != format_.width || image.height != format_.height) {
    dropped_size_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const int index = pool_.take();
  if (index < 0) return false;  // the service holds every buffer (counted by the pool)
  const ImageView<std::uint8_t> buf = pool_.buffer(index);
  for (int y = 0; y < image.height; ++y) std::copy_n(image.row(y), image.width, buf.row(y));
  pool_.queue(index, sequence, t_capture_ns);
  return true;
}

hal::IoResult ReplayCamera::acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) {
  return pool_.acquire(timeout_ns, frame);
}

// A buffer not held (a second release) is ignored; the pool counts it.
void ReplayCamera::release(const hal::CameraFrame& frame) { (void)pool_.release(frame); }

hal::CameraCounters ReplayCamera::counters() const {
  hal::CameraCounters c;
  c.frames_ok = pool_.framesOk();
  c.dropped_size = dropped_size_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace ssl::recording
