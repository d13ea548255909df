// V4l2Output: the camera's side of a V4L2 output device (v4l2loopback): 8-bit frames written in.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/image_view.hpp"
#include "base/result.hpp"
#include "drivers/unique_fd.hpp"

namespace ssl::drivers {

struct V4l2OutputConfig {
  std::string device;  // "/dev/video11"
  int width = 640;
  int height = 480;
  // Announced to readers (VIDIOC_S_PARM timeperframe) when the device takes it; v4l2loopback
  // does. The writer, not this, sets the real pace: one write() is one captured frame.
  double frame_rate_hz = 20.0;
};

struct V4l2OutputCounters {
  std::uint64_t frames = 0;        // frames written whole
  std::uint64_t write_errors = 0;  // write() failed or wrote part of a frame
  int last_errno = 0;
};

// GREY (8-bit luma) frames, written with write(): v4l2loopback turns each write into one
// buffer for its readers, stamped when it arrives. For the simulator bridge (app/sim_bridge):
// it is what a camera is to the service, so the service's own V4l2Camera reads it unchanged.
class V4l2Output {
 public:
  // Opens the node and sets the output format; the error names the device and the ioctl.
  static Result<std::unique_ptr<V4l2Output>> open(const V4l2OutputConfig& config);

  // Writes one frame of the configured size (a row stride other than the width is repacked
  // into a buffer allocated at open()). Never blocks for long: v4l2loopback's write copies.
  Status write(ImageView<const std::uint8_t> frame);

  [[nodiscard]] const V4l2OutputCounters& counters() const { return counters_; }
  [[nodiscard]] const V4l2OutputConfig& config() const { return config_; }

 private:
  V4l2Output(UniqueFd fd, V4l2OutputConfig config);

  UniqueFd fd_;
  V4l2OutputConfig config_;
  std::vector<std::uint8_t> packed_;
  V4l2OutputCounters counters_;
};

}  // namespace ssl::drivers
