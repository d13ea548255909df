// MockCamera: scripted frames through a fixed pool of camera-owned buffers.
#include "hal/mock/mock_camera.hpp"

#include <algorithm>

namespace ssl::hal::mock {

MockCamera::MockCamera(const Clock& clock, CameraFormat format, std::size_t buffer_count)
    : clock_(clock), format_(format), held_(buffer_count, false) {
  buffers_.reserve(buffer_count);
  for (std::size_t i = 0; i < buffer_count; ++i) {
    buffers_.emplace_back(format.width, format.height, std::uint8_t{0xCD});
  }
}

void MockCamera::queue(ImageView<const std::uint8_t> image, std::int64_t t_capture_ns,
                       FrameFault fault, std::int64_t available_at_ns) {
  Scripted s;
  s.image.reset(image.width, image.height);
  for (int y = 0; y < image.height; ++y) {
    std::copy_n(image.row(y), image.width, s.image.view().row(y));
  }
  s.t_capture_ns = t_capture_ns;
  s.available_at_ns = available_at_ns < 0 ? t_capture_ns : available_at_ns;
  s.fault = fault;
  script_.push_back(std::move(s));
}

std::size_t MockCamera::buffersHeld() const {
  return static_cast<std::size_t>(std::count(held_.begin(), held_.end(), true));
}

IoResult MockCamera::acquire(std::int64_t /*timeout_ns*/, CameraFrame& frame) {
  if (state_ == CameraState::kDisconnected) {
    if (++polls_disconnected_ < reconnect_after_) return IoResult::kWouldBlock;
    state_ = CameraState::kConnected;  // "reopened" by the driver's back-off
    ++counters_.reopen_count;
  }
  const std::int64_t now = clock_.nowNs();
  while (next_ < script_.size() && script_[next_].available_at_ns <= now) {
    const Scripted& s = script_[next_];
    switch (s.fault) {
      case FrameFault::kDisconnect:
        ++next_;
        state_ = CameraState::kDisconnected;
        polls_disconnected_ = 0;
        return IoResult::kWouldBlock;
      case FrameFault::kLost:
        ++next_;
        ++sequence_;
        continue;
      case FrameFault::kErrorFlag:
        ++next_;
        ++sequence_;
        ++counters_.dropped_error_flag;
        continue;
      case FrameFault::kShort:
        ++next_;
        ++sequence_;
        ++counters_.dropped_short;
        continue;
      case FrameFault::kWrongSize:
        ++next_;
        ++sequence_;
        ++counters_.dropped_size;
        continue;
      case FrameFault::kNone:
      case FrameFault::kDuplicate:
      case FrameFault::kCorrupt:
        break;
    }
    if (s.image.width() != format_.width || s.image.height() != format_.height) {
      ++next_;
      ++sequence_;
      ++counters_.dropped_size;  // a scripting mistake looks like a driver size mismatch
      continue;
    }
    const auto it = std::find(held_.begin(), held_.end(), false);
    if (it == held_.end()) {
      ++mock_counters_.starved;  // the frame waits until a buffer comes back
      return IoResult::kWouldBlock;
    }
    const auto index = static_cast<std::size_t>(it - held_.begin());
    Image<std::uint8_t>& buf = buffers_[index];
    for (int y = 0; y < format_.height; ++y) {
      std::copy_n(s.image.view().row(y), format_.width, buf.view().row(y));
      if (s.fault == FrameFault::kCorrupt && y % 7 == 3) {
        std::uint8_t* row = buf.view().row(y);
        for (int x = 0; x < format_.width; ++x) row[x] = static_cast<std::uint8_t>(x * 37 + y * 11);
      }
    }
    held_[index] = true;
    frame.image = buf.view();
    frame.t_capture_ns = s.t_capture_ns;
    frame.buffer_index = static_cast<int>(index);
    if (s.fault == FrameFault::kDuplicate && !repeat_pending_) {
      repeat_pending_ = true;  // same frame, same sequence, once more on the next acquire
      frame.sequence = sequence_;
    } else {
      repeat_pending_ = false;
      frame.sequence = sequence_++;
      ++next_;
    }
    ++counters_.frames_ok;
    return IoResult::kOk;
  }
  return IoResult::kWouldBlock;
}

void MockCamera::release(const CameraFrame& frame) {
  const int i = frame.buffer_index;
  if (i < 0 || static_cast<std::size_t>(i) >= held_.size() || !held_[static_cast<std::size_t>(i)]) {
    ++mock_counters_.release_errors;
    return;
  }
  held_[static_cast<std::size_t>(i)] = false;
  Image<std::uint8_t>& buf = buffers_[static_cast<std::size_t>(i)];
  for (int y = 0; y < buf.height(); ++y) std::fill_n(buf.view().row(y), buf.width(), 0xCD);
}

}  // namespace ssl::hal::mock
