// FramePool: a camera's buffers handed between one producer thread and one consumer, as a
// V4L2 driver's mmap buffers are (the simulated camera and the replay's camera use it).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>

#include "base/image.hpp"
#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "rt/spsc_ring.hpp"

namespace ssl::hal {

// The producer takes a free buffer, fills it and queues it; the consumer acquires the
// oldest queued frame, reads it in place and releases it. With every buffer held by the
// consumer the producer's frame is dropped (counted), never blocking it: the buffers are
// allocated once, and views stay valid from acquire() to release().
//
// acquire(timeout) with nothing queued: without a sleep function (lock-step: only the
// caller's own stepping can make a frame) it returns kWouldBlock at once; with one it polls
// every poll_ns until the timeout on `clock` (a V4L2 DQBUF wakes its waiter at once; the
// poll period is the stand-in's latency, not the service's).
class FramePool {
 public:
  static constexpr int kBuffers = 4;
  using SleepFn = std::function<void(std::int64_t ns)>;

  FramePool(int width, int height, const Clock& clock, SleepFn sleep_for, std::int64_t poll_ns);

  // Producer: the index of a free buffer to fill, or -1 (counted in droppedNoBuffer()).
  int take();
  [[nodiscard]] ImageView<std::uint8_t> buffer(int index) {
    return buffers_[static_cast<std::size_t>(index)].view();
  }
  // Producer: hands a filled buffer to the consumer, or back unused.
  void queue(int index, std::uint32_t sequence, std::int64_t t_capture_ns);
  void giveBack(int index);

  // Consumer.
  IoResult acquire(std::int64_t timeout_ns, CameraFrame& frame);
  // False (and counted in badReleases()) for a buffer not held: released twice or never
  // acquired; a consumer's bug cannot queue one buffer twice.
  bool release(const CameraFrame& frame);

  [[nodiscard]] std::uint64_t framesOk() const {
    return frames_ok_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t droppedNoBuffer() const {
    return dropped_no_buffer_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t badReleases() const {
    return bad_releases_.load(std::memory_order_relaxed);
  }

 private:
  struct Ready {
    // noexcept: the ring constructs every slot up front, and a nested class's default
    // member initialisers are not known as noexcept inside the enclosing class.
    Ready() noexcept = default;
    Ready(int i, std::uint32_t seq, std::int64_t t_ns) noexcept
        : index(i), sequence(seq), t_capture_ns(t_ns) {}
    int index = -1;
    std::uint32_t sequence = 0;
    std::int64_t t_capture_ns = 0;
  };

  const Clock& clock_;
  SleepFn sleep_for_;
  std::int64_t poll_ns_;
  std::array<Image<std::uint8_t>, kBuffers> buffers_;
  rt::SpscRing<Ready, 2 * kBuffers> ready_;  // producer -> consumer
  rt::SpscRing<int, 2 * kBuffers> free_;     // consumer -> producer
  std::array<std::atomic<bool>, kBuffers> held_{};
  std::atomic<std::uint64_t> frames_ok_{0};
  std::atomic<std::uint64_t> dropped_no_buffer_{0};
  std::atomic<std::uint64_t> bad_releases_{0};
};

}  // namespace ssl::hal
