// SimCameraDevice: the simulated camera behind hal::Camera (rendered frames in a buffer pool).
#pragma once

#include <atomic>
#include <cstdint>

#include "base/image.hpp"
#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "hal/frame_pool.hpp"
#include "sim/sim_world.hpp"

namespace ssl::sim {

// As a V4L2 camera with FramePool::kBuffers mmap buffers: the simulator's thread renders
// each due frame into a free buffer and queues it (deliver()); the consumer acquires the
// oldest queued frame, reads it in place and releases it (hal::FramePool: a frame is dropped,
// counted, when the consumer holds every buffer).
//
// In real time (a `sleep_for(ns)` given, e.g. std::this_thread::sleep_for) acquire() polls
// every 0.2 ms: a 1 ms poll added ~0.6 ms on average to every frame's measured latency
// (service-bench), which is the simulator's, not the service's. 0.2 ms costs ~2% of a core
// in wake-ups. In lock-step (no sleep function) it returns kWouldBlock at once.
class SimCameraDevice final : public hal::Camera {
 public:
  static constexpr int kBuffers = hal::FramePool::kBuffers;
  using SleepFn = hal::FramePool::SleepFn;

  SimCameraDevice(const CameraParams& params, const hal::Clock& clock, SleepFn sleep_for = {});

  // Simulator thread: renders `frame` from `world` into a free buffer and queues it,
  // stamped with the clock's time now (t_capture_ns). False (and counted) if no buffer is
  // free. Rendering allocates (core/render); the buffers do not move.
  bool deliver(const FrameEvent& frame, const SimWorld& world);

  hal::IoResult acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) override;
  void release(const hal::CameraFrame& frame) override;
  [[nodiscard]] hal::CameraFormat format() const override { return format_; }
  [[nodiscard]] hal::CameraState state() const override {
    return unplugged_.load(std::memory_order_relaxed) ? hal::CameraState::kDisconnected
                                                      : hal::CameraState::kConnected;
  }
  [[nodiscard]] hal::CameraCounters counters() const override;

  // Fault injection (any thread; the simulator's fault schedule and tests):
  //  - unplugged: the camera is gone, as a USB camera pulled out: no frames are delivered
  //    (each counted in droppedUnplugged()), acquire() fails with kError and state() reads
  //    kDisconnected, until it is plugged back;
  //  - frozen: a driver or pipeline that keeps handing out the same image: frames keep
  //    coming, newly stamped and numbered, but every one is the last image rendered before.
  void setUnplugged(bool unplugged) { unplugged_.store(unplugged, std::memory_order_relaxed); }
  void setFrozen(bool frozen) { frozen_.store(frozen, std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t droppedUnplugged() const {
    return dropped_unplugged_.load(std::memory_order_relaxed);
  }

  // release() calls for a buffer not held (twice, or never acquired).
  [[nodiscard]] std::uint64_t badReleases() const { return pool_.badReleases(); }
  // Frames dropped because the consumer held every buffer.
  [[nodiscard]] std::uint64_t droppedNoBuffer() const { return pool_.droppedNoBuffer(); }

 private:
  const hal::Clock& clock_;
  hal::CameraFormat format_;
  hal::FramePool pool_;
  std::atomic<std::uint64_t> dropped_size_{0};
  std::atomic<std::uint64_t> dropped_unplugged_{0};
  std::atomic<bool> unplugged_{false};
  std::atomic<bool> frozen_{false};
  Image<std::uint8_t> last_image_;  // the last image rendered: what a frozen camera repeats
  bool have_last_ = false;          // simulator thread only
};

}  // namespace ssl::sim
