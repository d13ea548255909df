// ReplayCamera: the feeder copies due frames into pooled buffers; the service acquires them.
#include "recording/replay_camera.hpp"

#include <algorithm>
#include <utility>

namespace ssl::recording {

ReplayCamera::ReplayCamera(const hal::CameraFormat& format, const hal::Clock& clock,
                           SleepFn sleep_for)
    : format_(format), clock_(clock), sleep_for_(std::move(sleep_for)) {
  for (int i = 0; i < kBuffers; ++i) {
    buffers_[static_cast<std::size_t>(i)].reset(format_.width, format_.height);
    (void)free_.tryPush(i);
  }
}

bool ReplayCamera::deliver(ImageView<const std::uint8_t> image, std::uint32_t sequence,
                           std::int64_t t_capture_ns) {
  if (image.width != format_.width || image.height != format_.height) {
    dropped_size_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  int index = -1;
  if (!free_.tryPop(&index)) {
    dropped_no_buffer_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  Image<std::uint8_t>& buf = buffers_[static_cast<std::size_t>(index)];
  for (int y = 0; y < image.height; ++y) {
    std::copy_n(image.row(y), image.width, buf.view().row(y));
  }
  (void)ready_.tryPush(Ready{index, sequence, t_capture_ns});  // room for every buffer
  return true;
}

hal::IoResult ReplayCamera::acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) {
  Ready r;
  if (!ready_.tryPop(&r)) {
    if (!sleep_for_ || timeout_ns <= 0) return hal::IoResult::kWouldBlock;
    const std::int64_t deadline_ns = clock_.nowNs() + timeout_ns;
    while (!ready_.tryPop(&r)) {
      const std::int64_t left_ns = deadline_ns - clock_.nowNs();
      if (left_ns <= 0) return hal::IoResult::kWouldBlock;
      sleep_for_(std::min<std::int64_t>(left_ns, 1'000'000));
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

void ReplayCamera::release(const hal::CameraFrame& frame) {
  if (frame.buffer_index < 0 || frame.buffer_index >= kBuffers ||
      !held_[static_cast<std::size_t>(frame.buffer_index)].exchange(false)) {
    return;  // not held: a second release is ignored
  }
  (void)free_.tryPush(frame.buffer_index);
}

hal::CameraCounters ReplayCamera::counters() const {
  hal::CameraCounters c;
  c.frames_ok = frames_ok_.load(std::memory_order_relaxed);
  c.dropped_size = dropped_size_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace ssl::recording
