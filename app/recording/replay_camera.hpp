// ReplayCamera: recorded frames behind hal::Camera, with their original sequence and timestamps.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>

#include "base/image.hpp"
#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "rt/spsc_ring.hpp"

namespace ssl::recording {

namespace detail {
// A frame queued for the service (namespace scope: see recording/recorder.hpp).
struct ReadyFrame {
  int index = -1;
  std::uint32_t sequence = 0;
  std::int64_t t_capture_ns = 0;
};
}  // namespace detail

// As a V4L2 camera with kBuffers buffers (and as sim::SimCameraDevice): the replay's feeder
// copies each frame that falls due into a free buffer and queues it (deliver()); the
// service acquires the oldest, reads it in place and releases it. When the service holds
// every buffer the frame is dropped and counted, never blocking the feeder. Buffers are
// allocated once.
//
// acquire(timeout) with nothing queued returns kWouldBlock at once without a sleep function
// (lock-step: only the loop's own advance() can make a frame due); with one (paced replay)
// it polls every millisecond until the timeout on `clock`.
class ReplayCamera final : public hal::Camera {
 public:
  static constexpr int kBuffers = 4;
  using SleepFn = std::function<void(std::int64_t ns)>;

  ReplayCamera(const hal::CameraFormat& format, const hal::Clock& clock, SleepFn sleep_for = {});

  // Feeder: queues a copy of `image` (the format's size). False, counted, when no buffer
  // is free or the size is wrong.
  bool deliver(ImageView<const std::uint8_t> image, std::uint32_t sequence,
               std::int64_t t_capture_ns);

  hal::IoResult acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) override;
  void release(const hal::CameraFrame& frame) override;
  [[nodiscard]] hal::CameraFormat format() const override { return format_; }
  [[nodiscard]] hal::CameraState state() const override { return hal::CameraState::kConnected; }
  [[nodiscard]] hal::CameraCounters counters() const override;

  [[nodiscard]] std::uint64_t droppedNoBuffer() const {
    return dropped_no_buffer_.load(std::memory_order_relaxed);
  }

 private:
  using Ready = detail::ReadyFrame;

  hal::CameraFormat format_;
  const hal::Clock& clock_;
  SleepFn sleep_for_;
  std::array<Image<std::uint8_t>, kBuffers> buffers_;
  rt::SpscRing<Ready, 8> ready_;  // feeder -> service
  rt::SpscRing<int, 8> free_;     // service -> feeder
  std::array<std::atomic<bool>, kBuffers> held_{};
  std::atomic<std::uint64_t> frames_ok_{0};
  std::atomic<std::uint64_t> dropped_no_buffer_{0};
  std::atomic<std::uint64_t> dropped_size_{0};
};

}  // namespace ssl::recording
