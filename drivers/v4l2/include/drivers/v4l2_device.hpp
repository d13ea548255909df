// V4l2Device: an open V4L2 node with one ioctl choke point, its capabilities and controls.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "base/result.hpp"
#include "drivers/unique_fd.hpp"

namespace ssl::drivers {

// VIDIOC_QUERYCAP, with the node's own capabilities (device_caps) where the driver gives them.
struct V4l2Capability {
  std::string driver;    // "uvcvideo", "vivid", "unicam"
  std::string card;      // the camera's name
  std::string bus_info;  // "usb-0000:00:14.0-1", "platform:vivid-000": stable across replugs
  std::uint32_t caps = 0;

  [[nodiscard]] bool isVideoCapture() const;  // single-planar capture (V4L2_CAP_VIDEO_CAPTURE)
  [[nodiscard]] bool hasStreaming() const;    // V4L2_CAP_STREAMING (mmap buffers)
};

// One control as VIDIOC_QUERYCTRL describes it.
struct V4l2ControlInfo {
  std::uint32_t id = 0;
  std::string name;
  std::uint32_t type = 0;  // V4L2_CTRL_TYPE_*
  std::int32_t minimum = 0;
  std::int32_t maximum = 0;
  std::int32_t step = 0;
  std::int32_t default_value = 0;
  bool disabled = false;
  bool read_only = false;
};

// As libcamera's V4L2Device: every ioctl goes through ioctl(), which returns 0 or -errno and
// logs nothing; the caller, who knows what it was doing, builds the message. No exceptions.
class V4l2Device {
 public:
  // Opens non-blocking and queries the capabilities.
  static Result<V4l2Device> open(const std::string& path);

  // 0, or -errno (EINTR retried).
  int ioctl(unsigned long request, void* arg) const;

  [[nodiscard]] const V4l2Capability& capability() const { return caps_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int fd() const { return fd_.get(); }

  // Controls (start-up and diagnostics; they allocate names).
  [[nodiscard]] Result<V4l2ControlInfo> queryControl(std::uint32_t id) const;
  [[nodiscard]] Result<V4l2ControlInfo> findControl(std::string_view name) const;
  [[nodiscard]] int getControl(std::uint32_t id, std::int32_t& value) const;  // 0 or -errno
  [[nodiscard]] int setControl(std::uint32_t id, std::int32_t value) const;   // 0 or -errno

 private:
  V4l2Device(std::string path, UniqueFd fd) : path_(std::move(path)), fd_(std::move(fd)) {}
  std::string path_;
  UniqueFd fd_;
  V4l2Capability caps_;
};

// The capture node whose bus_info is `bus_info` among /dev/video*: a USB camera keeps its
// bus_info (the port) when it comes back as another /dev/videoN after a replug.
[[nodiscard]] Result<std::string> findCaptureDeviceByBusInfo(const std::string& bus_info);

}  // namespace ssl::drivers
