// V4l2Device: open + QUERYCAP, the ioctl choke point, controls, the bus-info lookup.
#include "drivers/v4l2_device.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "drivers/sys_error.hpp"

namespace ssl::drivers {
namespace {

std::string fixedString(const unsigned char* s, std::size_t n) {
  const auto* c = reinterpret_cast<const char*>(s);
  return {c, strnlen(c, n)};
}

V4l2ControlInfo toInfo(const v4l2_queryctrl& q) {
  V4l2ControlInfo i;
  i.id = q.id;
  i.name = fixedString(q.name, sizeof q.name);
  i.type = q.type;
  i.minimum = q.minimum;
  i.maximum = q.maximum;
  i.step = q.step;
  i.default_value = q.default_value;
  i.disabled = (q.flags & V4L2_CTRL_FLAG_DISABLED) != 0;
  i.read_only = (q.flags & V4L2_CTRL_FLAG_READ_ONLY) != 0;
  return i;
}

}  // namespace

bool V4l2Capability::isVideoCapture() const { return (caps & V4L2_CAP_VIDEO_CAPTURE) != 0; }
bool V4l2Capability::hasStreaming() const { return (caps & V4L2_CAP_STREAMING) != 0; }

Result<V4l2Device> V4l2Device::open(const std::string& path) {
  UniqueFd fd(retryOnEintr([&] { return ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC); }));
  if (!fd.valid()) return Error{"camera " + path + ": open: " + errnoText(errno)};
  V4l2Device dev(path, std::move(fd));
  v4l2_capability cap{};
  if (const int r = dev.ioctl(VIDIOC_QUERYCAP, &cap); r < 0) {
    return Error{"camera " + path + ": VIDIOC_QUERYCAP: " + errnoText(-r) +
                 " (not a V4L2 device?)"};
  }
  dev.caps_.driver = fixedString(cap.driver, sizeof cap.driver);
  dev.caps_.card = fixedString(cap.card, sizeof cap.card);
  dev.caps_.bus_info = fixedString(cap.bus_info, sizeof cap.bus_info);
  // capabilities covers every node of the physical device; device_caps is this node's.
  dev.caps_.caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  return dev;
}

int V4l2Device::ioctl(unsigned long request, void* arg) const {
  const int r = retryOnEintr([&] { return ::ioctl(fd_.get(), request, arg); });
  return r < 0 ? -errno : 0;
}

Result<V4l2ControlInfo> V4l2Device::queryControl(std::uint32_t id) const {
  v4l2_queryctrl q{};
  q.id = id;
  if (const int r = ioctl(VIDIOC_QUERYCTRL, &q); r < 0) {
    return Error{"camera " + path_ + ": control " + std::to_string(id) + ": " + errnoText(-r)};
  }
  return toInfo(q);
}

Result<V4l2ControlInfo> V4l2Device::findControl(std::string_view name) const {
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (ioctl(VIDIOC_QUERYCTRL, &q) == 0) {
    if (fixedString(q.name, sizeof q.name) == name) return toInfo(q);
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  return Error{"camera " + path_ + ": no control named '" + std::string(name) + "'"};
}

int V4l2Device::getControl(std::uint32_t id, std::int32_t& value) const {
  v4l2_control c{};
  c.id = id;
  const int r = ioctl(VIDIOC_G_CTRL, &c);
  if (r == 0) value = c.value;
  return r;
}

int V4l2Device::setControl(std::uint32_t id, std::int32_t value) const {
  v4l2_control c{};
  c.id = id;
  c.value = value;
  return ioctl(VIDIOC_S_CTRL, &c);
}

Result<std::string> findCaptureDeviceByBusInfo(const std::string& bus_info) {
  std::vector<std::string> nodes;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("video", 0) == 0) nodes.push_back(e.path().string());
  }
  std::sort(nodes.begin(), nodes.end());
  std::string seen;
  for (const std::string& node : nodes) {
    auto dev = V4l2Device::open(node);
    if (!dev.ok()) continue;
    const V4l2Capability& c = dev->capability();
    // A UVC camera has a capture node and a metadata node with the same bus_info.
    if (c.bus_info == bus_info && c.isVideoCapture()) return node;
    seen += (seen.empty() ? "" : ", ") + node + " (" + c.bus_info + ")";
  }
  return Error{"camera with bus info '" + bus_info + "': not found among " +
               (seen.empty() ? std::string("no /dev/video* nodes") : seen)};
}

}  // namespace ssl::drivers
