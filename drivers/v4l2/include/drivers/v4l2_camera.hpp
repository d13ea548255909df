// V4l2Camera: hal::Camera on a V4L2 capture device (mmap streaming, reopen after unplug).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/image.hpp"
#include "base/result.hpp"
#include "drivers/mjpeg_decoder.hpp"
#include "drivers/pixel_format.hpp"
#include "drivers/v4l2_device.hpp"
#include "hal/camera.hpp"

namespace ssl::drivers {

struct V4l2CameraConfig {
  // Which camera: by bus info when set (stable across replugs and reboots), else by path.
  std::string device_path = "/dev/video0";
  std::string bus_info;
  int width = 640;
  int height = 480;
  // Pixel formats to try, best first; the first one the camera takes at width x height wins.
  // Planar formats cost nothing, YUYV/UYVY one luma copy, MJPEG a decode.
  std::vector<std::uint32_t> pixel_formats;  // empty: GREY, NV12, YU12, YUYV, UYVY, MJPG
  double frame_rate_hz = 30.0;  // asked with VIDIOC_S_PARM; the camera's answer is format()
  // mmap buffers: one with the consumer, one being filled, the rest absorb the consumer's
  // jitter. The driver may give more (never fewer than 2 is accepted).
  int buffer_count = 4;
  // acquire() hands out the newest captured frame: the older ones already queued are given
  // straight back to the camera (counted in V4l2CameraStats::dropped_stale), so a consumer
  // that overran its frame period gets the present, not buffer_count periods of backlog.
  // false: the oldest first, every frame (a recorder that must not lose any).
  bool newest_frame = true;
  // Manual exposure (V4L2_CID_EXPOSURE_ABSOLUTE, in 100 us units) and gain (V4L2_CID_GAIN);
  // unset: the camera's automatic or current setting. Set but missing on the camera: create()
  // fails with a message saying so.
  std::optional<std::int32_t> exposure_100us;
  std::optional<std::int32_t> gain;
  // Reopen after a disconnect: first after reopen_initial_ns, doubling up to reopen_max_ns.
  std::int64_t reopen_initial_ns = 100'000'000;
  std::int64_t reopen_max_ns = 5'000'000'000;
};

// What was negotiated with the camera (fixed between reopenings).
struct V4l2Negotiated {
  std::string device_path;
  V4l2Capability capability;
  std::uint32_t fourcc = 0;
  std::uint32_t bytesperline = 0;
  std::uint32_t sizeimage = 0;
  double frame_rate_hz = 0.0;  // 0: the camera does not say (no V4L2_CAP_TIMEPERFRAME)
  int buffer_count = 0;
  bool zero_copy = false;  // frames are views into the mapped buffers
};

// Counters beyond hal::CameraCounters.
struct V4l2CameraStats {
  std::uint64_t dropped_corrupt = 0;  // JPEG frames libjpeg-turbo could not decode
  std::uint64_t disconnects = 0;      // ENODEV (unplugged) or a fatal stream error
  std::uint64_t reopen_failures = 0;  // reopen attempts that failed (back-off grows)
  std::uint64_t stale_releases = 0;   // releases of frames from before a reopen
  std::uint64_t dropped_stale = 0;    // captured frames skipped for a newer one (newest_frame)
  int last_errno = 0;                 // the errno of the last failure
};

// Single-threaded, like hal::Camera: the vision thread owns it. acquire() sleeps at most its
// timeout in ppoll(); no allocation per frame (buffers and luma planes are sized when the
// device is (re)opened). A frame view stays valid until release() even across a disconnect
// (the mapping of a held buffer outlives the device).
class V4l2Camera final : public hal::Camera {
 public:
  // Opens, negotiates and starts streaming. Errors say what the camera refused and what it
  // offers instead.
  static Result<std::unique_ptr<V4l2Camera>> create(const V4l2CameraConfig& config);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  hal::IoResult acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) override;
  void release(const hal::CameraFrame& frame) override;
  [[nodiscard]] hal::CameraFormat format() const override;
  [[nodiscard]] hal::CameraState state() const override;
  [[nodiscard]] hal::CameraCounters counters() const override { return counters_; }

  // Streaming off (buffers kept, frames held by the consumer stay valid) and on again.
  // acquire() while stopped is kError.
  Status stop();
  Status start();

  [[nodiscard]] const V4l2Negotiated& negotiated() const { return negotiated_; }
  [[nodiscard]] const V4l2CameraStats& stats() const { return stats_; }
  // The device while connected (controls, diagnostics); nullptr while disconnected.
  [[nodiscard]] const V4l2Device* device() const;

 private:
  struct Buffer;
  struct Generation;
  explicit V4l2Camera(V4l2CameraConfig config);
  Status open();
  void disconnect(int error);
  void tryReopen(std::int64_t now_ns);
  hal::IoResult deliver(Buffer& b, std::uint32_t index, const void* v4l2_buf,
                        hal::CameraFrame& frame);
  int queue(std::uint32_t index);
  void skipToNewest(void* v4l2_buf);

  enum class State : std::uint8_t { kStreaming, kStopped, kDisconnected };

  V4l2CameraConfig config_;
  std::optional<V4l2Device> device_;
  std::unique_ptr<Generation> current_;
  std::vector<std::unique_ptr<Generation>> retired_;  // disconnected, frames still held
  std::uint32_t generation_ = 0;
  State state_ = State::kStopped;
  LumaSource luma_ = LumaSource::kUnsupported;
  std::optional<MjpegDecoder> jpeg_;
  V4l2Negotiated negotiated_;
  hal::CameraCounters counters_;
  V4l2CameraStats stats_;
  std::int64_t next_reopen_ns_ = 0;
  std::int64_t reopen_backoff_ns_ = 0;
};

}  // namespace ssl::drivers
