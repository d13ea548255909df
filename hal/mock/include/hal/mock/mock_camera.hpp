// MockCamera: a Camera that serves scripted frames from memory, with drop/late/error faults.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "base/image.hpp"
#include "hal/camera.hpp"
#include "hal/clock.hpp"

namespace ssl::hal::mock {

// What happens to a scripted frame, as a V4L2 driver would see it.
enum class FrameFault : std::uint8_t {
  kNone,
  kLost,        // never captured (no buffer queued): a gap in the sequence numbers, no counter
  kErrorFlag,   // V4L2_BUF_FLAG_ERROR: dropped, counted in dropped_error_flag
  kShort,       // bytesused below the frame size: dropped_short
  kWrongSize,   // a frame of another size: dropped_size
  kDisconnect,  // the camera disappears here; it comes back after `reconnect_after` polls
  kDuplicate,   // delivered twice with the same sequence number (a driver requeue bug)
  kCorrupt,     // delivered as good, but every 7th row is garbage (unflagged corruption)
};

struct MockCameraCounters {
  std::uint64_t starved = 0;         // acquire() with every buffer held by the consumer
  std::uint64_t release_errors = 0;  // release of a buffer not acquired (or twice)
};

// Frames are copied into `buffer_count` camera-owned buffers on acquire(), as a driver's
// mmap buffers; release() poisons the buffer (0xCD) so a consumer that keeps a view past
// release() reads garbage in tests. Each frame becomes available when the clock reaches
// its available_at_ns (default: its capture time); acquire() never sleeps, the timeout only
// matters against a real clock.
class MockCamera final : public Camera {
 public:
  MockCamera(const Clock& clock, CameraFormat format, std::size_t buffer_count = 4);

  // Scripts one frame (copied now: set-up time). The image must have the format's size
  // unless the fault says otherwise.
  void queue(ImageView<const std::uint8_t> image, std::int64_t t_capture_ns,
             FrameFault fault = FrameFault::kNone, std::int64_t available_at_ns = -1);
  void setReconnectAfter(int polls) { reconnect_after_ = polls; }
  [[nodiscard]] std::size_t pending() const { return script_.size() - next_; }
  [[nodiscard]] const MockCameraCounters& mockCounters() const { return mock_counters_; }
  [[nodiscard]] std::size_t buffersHeld() const;

  IoResult acquire(std::int64_t timeout_ns, CameraFrame& frame) override;
  void release(const CameraFrame& frame) override;
  [[nodiscard]] CameraFormat format() const override { return format_; }
  [[nodiscard]] CameraState state() const override { return state_; }
  [[nodiscard]] CameraCounters counters() const override { return counters_; }

 private:
  struct Scripted {
    Image<std::uint8_t> image;
    std::int64_t t_capture_ns = 0;
    std::int64_t available_at_ns = 0;
    FrameFault fault = FrameFault::kNone;
  };
  const Clock& clock_;
  CameraFormat format_;
  std::vector<Scripted> script_;
  std::size_t next_ = 0;
  bool repeat_pending_ = false;  // the second delivery of a kDuplicate frame
  std::vector<Image<std::uint8_t>> buffers_;
  std::vector<bool> held_;
  std::uint32_t sequence_ = 0;
  CameraState state_ = CameraState::kConnected;
  int reconnect_after_ = 3;
  int polls_disconnected_ = 0;
  CameraCounters counters_;
  MockCameraCounters mock_counters_;
};

}  // namespace ssl::hal::mock
