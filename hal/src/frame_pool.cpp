// FramePool: two SPSC rings of buffer indices, and a held flag per buffer.
#include "hal/frame_pool.hpp"

#include <algorithm>
#include <utility>

namespace ssl::hal {

FramePool::FramePool(int width, int height, const Clock& clock, SleepFn sleep_for,
                     std::int64_t poll_ns)
    : clock_(clock), sleep_for_(std::move(sleep_for)), poll_ns_(poll_ns) {
  for (int i = 0; i < kBuffers; ++i) {
    buffers_[static_cast<std::size_t>(i)].reset(width, height);
    (void)free_.tryPush(i);
  }
}

int FramePool::take() {
  int index = -1;
  if (!free_.tryPop(&index)) {
    dropped_no_buffer_.fetch_add(1, std::memory_order_relaxed);
    return -1;
  }
  return index;
}

// Neither push can fail: each ring has room for every buffer, and a buffer is in at most one.
void FramePool::queue(int index, std::uint32_t sequence, std::int64_t t_capture_ns) {
  (void)ready_.tryPush(Ready{index, sequence, t_capture_ns});
}

void FramePool::giveBack(int index) { (void)free_.tryPush(index); }

IoResult FramePool::acquire(std::int64_t timeout_ns, CameraFrame& frame) {
  Ready r;
  if (!ready_.tryPop(&r)) {
    if (!sleep_for_ || timeout_ns <= 0) return IoResult::kWouldBlock;
    const std::int64_t deadline_ns = clock_.nowNs() + timeout_ns;
    while (!ready_.tryPop(&r)) {
      const std::int64_t left_ns = deadline_ns - clock_.nowNs();
      if (left_ns <= 0) return IoResult::kWouldBlock;
      sleep_for_(std::min(left_ns, poll_ns_));
    }
  }
  const Image<std::uint8_t>& buf = buffers_[static_cast<std::size_t>(r.index)];
  frame.image = buf.view();
  frame.sequence = r.sequence;
  frame.t_capture_ns = r.t_capture_ns;
  frame.buffer_index = r.index;
  held_[static_cast<std::size_t>(r.index)].store(true, std::memory_order_relaxed);
  frames_ok_.fetch_add(1, std::memory_order_relaxed);
  return IoResult::kOk;
}

bool FramePool::release(const CameraFrame& frame) {
  if (frame.buffer_index < 0 || frame.buffer_index >= kBuffers ||
      !held_[static_cast<std::size_t>(frame.buffer_index)].exchange(false)) {
    bad_releases_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  (void)free_.tryPush(frame.buffer_index);
  return true;
}

}  // namespace ssl::hal
