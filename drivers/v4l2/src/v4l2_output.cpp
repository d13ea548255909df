#include "drivers/v4l2_output.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <utility>

#include "drivers/sys_error.hpp"

namespace ssl::drivers {

V4l2Output::V4l2Output(UniqueFd fd, V4l2OutputConfig config)
    : fd_(std::move(fd)),
      config_(std::move(config)),
      packed_(static_cast<std::size_t>(config_.width) * static_cast<std::size_t>(config_.height)) {}

Result<std::unique_ptr<V4l2Output>> V4l2Output::open(const V4l2OutputConfig& config) {
  const std::string& path = config.device;
  if (config.width <= 0 || config.height <= 0) {
    return Error{"video output " + path + ": size " + std::to_string(config.width) + "x" +
                 std::to_string(config.height)};
  }
  UniqueFd fd(::open(path.c_str(), O_RDWR | O_CLOEXEC));
  if (!fd.valid()) return Error{"video output " + path + ": open: " + errnoText(errno)};
  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  f.fmt.pix.width = static_cast<std::uint32_t>(config.width);
  f.fmt.pix.height = static_cast<std::uint32_t>(config.height);
  f.fmt.pix.pixelformat = V4L2_PIX_FMT_GREY;
  f.fmt.pix.field = V4L2_FIELD_NONE;
  f.fmt.pix.bytesperline = static_cast<std::uint32_t>(config.width);
  f.fmt.pix.sizeimage = static_cast<std::uint32_t>(config.width * config.height);
  if (retryOnEintr([&] { return ::ioctl(fd.get(), VIDIOC_S_FMT, &f); }) != 0) {
    return Error{"video output " + path + ": VIDIOC_S_FMT GREY " + std::to_string(config.width) +
                 "x" + std::to_string(config.height) + ": " + errnoText(errno)};
  }
  if (f.fmt.pix.pixelformat != V4L2_PIX_FMT_GREY ||
      f.fmt.pix.width != static_cast<std::uint32_t>(config.width) ||
      f.fmt.pix.height != static_cast<std::uint32_t>(config.height)) {
    return Error{"video output " + path + ": the device changed the GREY " +
                 std::to_string(config.width) + "x" + std::to_string(config.height) +
                 " format to " + std::to_string(f.fmt.pix.width) + "x" +
                 std::to_string(f.fmt.pix.height)};
  }
  if (config.frame_rate_hz > 0.0) {
    // The rate readers see in VIDIOC_G_PARM. Not every output device has one: not an error.
    v4l2_streamparm p{};
    p.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    p.parm.output.timeperframe.numerator = 1000;
    p.parm.output.timeperframe.denominator =
        static_cast<std::uint32_t>(std::lround(config.frame_rate_hz * 1000.0));
    (void)retryOnEintr([&] { return ::ioctl(fd.get(), VIDIOC_S_PARM, &p); });
  }
  return std::unique_ptr<V4l2Output>(new V4l2Output(std::move(fd), config));
}

Status V4l2Output::write(ImageView<const std::uint8_t> frame) {
  if (frame.width != config_.width || frame.height != config_.height) {
    ++counters_.write_errors;
    return Error{"video output " + config_.device + ": frame " + std::to_string(frame.width) + "x" +
                 std::to_string(frame.height) + ", the format is " + std::to_string(config_.width) +
                 "x" + std::to_string(config_.height)};
  }
  const std::uint8_t* bytes = frame.data;
  const auto row = static_cast<std::size_t>(config_.width);
  if (static_cast<std::size_t>(frame.stride) != row) {
    for (int y = 0; y < frame.height; ++y) {
      std::memcpy(packed_.data() + static_cast<std::size_t>(y) * row, frame.row(y), row);
    }
    bytes = packed_.data();
  }
  const std::size_t size = packed_.size();
  const ssize_t n = retryOnEintr([&] { return ::write(fd_.get(), bytes, size); });
  if (n != static_cast<ssize_t>(size)) {
    ++counters_.write_errors;
    counters_.last_errno = n < 0 ? errno : 0;
    return Error{"video output " + config_.device + ": write: " +
                 (n < 0 ? errnoText(errno)
                        : "wrote " + std::to_string(n) + " of " + std::to_string(size) + " bytes")};
  }
  ++counters_.frames;
  return {};
}

}  // namespace ssl::drivers
