// Camera: the interface of a frame source (V4L2, the simulator, the mock) and its frame type.
#pragma once

#include <cstdint>

#include "base/image_view.hpp"
#include "hal/io_result.hpp"

namespace ssl::hal {

// One captured frame: an 8-bit luma view into a buffer the camera owns. It is valid from
// acquire() until release(); the consumer never keeps the view past release().
struct CameraFrame {
  ImageView<const std::uint8_t> image;  // width x height, row stride in bytes (>= width)
  std::uint32_t sequence = 0;           // driver frame counter; gaps mean frames were lost
  std::int64_t t_capture_ns = 0;        // capture time (start of exposure or buffer
                                        // timestamp), CLOCK_MONOTONIC, ns
  int buffer_index = -1;                // the driver's token for release()
};

// The negotiated capture format, fixed while streaming.
struct CameraFormat {
  int width = 0;
  int height = 0;
  double frame_rate_hz = 0.0;
};

enum class CameraState : std::uint8_t { kConnected, kDisconnected };

// Monotonic counters since construction.
struct CameraCounters {
  std::uint64_t frames_ok = 0;           // frames handed out by acquire()
  std::uint64_t dropped_error_flag = 0;  // buffers the device flagged as corrupt
  std::uint64_t dropped_short = 0;       // buffers with fewer bytes than the format needs
  std::uint64_t dropped_size = 0;        // frames of a size other than the negotiated one
  std::uint64_t reopen_count = 0;        // successful reopenings after a disconnect
};

class Camera {
 public:
  virtual ~Camera() = default;

  // Waits at most timeout_ns (0: poll) for the next good frame. kOk: `frame` is filled and
  // must be released; kWouldBlock: no frame within the timeout (or disconnected and not yet
  // reopened: see state()); kError: the device failed in a way reopening cannot fix.
  // Bad buffers are dropped, counted and requeued inside; they never reach the caller.
  virtual IoResult acquire(std::int64_t timeout_ns, CameraFrame& frame) = 0;

  // Gives the buffer back to the driver. Each acquired frame is released exactly once.
  virtual void release(const CameraFrame& frame) = 0;

  [[nodiscard]] virtual CameraFormat format() const = 0;
  [[nodiscard]] virtual CameraState state() const = 0;
  [[nodiscard]] virtual CameraCounters counters() const = 0;
};

}  // namespace ssl::hal
