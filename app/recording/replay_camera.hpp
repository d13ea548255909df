// ReplayCamera: recorded frames behind hal::Camera, with their original sequence and timestamps.
#pragma once

#include <atomic>
#include <cstdint>

#include "base/image.hpp"
#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "hal/frame_pool.hpp"

namespace ssl::recording {

// As a V4L2 camera with FramePool::kBuffers buffers (hal::FramePool, as the simulated
// camera): the replay's feeder copies each frame that falls due into a free buffer and
// queues it (deliver()); the service acquires the oldest, reads it in place and releases it.
// When the service holds every buffer the frame is dropped and counted, never blocking the
// feeder. Without a sleep function (lock-step: only the loop's own advance() can make a
// frame due) acquire() returns kWouldBlock at once; with one (paced replay) it polls every
// millisecond until the timeout on `clock`.
class ReplayCamera final : public hal::Camera {
 public:
  static constexpr int kBuffers = hal::FramePool::kBuffers;
  using SleepFn = hal::FramePool::SleepFn;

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

  [[nodiscard]] std::uint64_t droppedNoBuffer() const { return pool_.droppedNoBuffer(); }

 private:
  hal::CameraFormat format_;
  hal::FramePool pool_;
  std::atomic<std::uint64_t> dropped_size_{0};
};

}  // namespace ssl::recording
