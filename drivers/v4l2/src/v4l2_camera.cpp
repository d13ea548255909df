// V4l2Camera: negotiation, mmap streaming, bad-buffer drops and reopen with back-off.
#include "drivers/v4l2_camera.hpp"

#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <ctime>
#include <utility>

#include "drivers/frame_conversion.hpp"
#include "drivers/sys_error.hpp"

namespace ssl::drivers {
namespace {

std::int64_t monoNs() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleepNs(std::int64_t ns) {
  if (ns <= 0) return;
  timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  while (::nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

// A frame's token for release(): the generation (which opening of the device) and the index.
constexpr int kIndexBits = 8;  // VIDEO_MAX_FRAME is 32
constexpr std::uint32_t kGenerationMask = (1u << 22) - 1;
int makeToken(std::uint32_t generation, std::uint32_t index) {
  return static_cast<int>(((generation & kGenerationMask) << kIndexBits) | index);
}

const std::vector<std::uint32_t> kDefaultFormats = {V4L2_PIX_FMT_GREY,   V4L2_PIX_FMT_NV12,
                                                    V4L2_PIX_FMT_YUV420, V4L2_PIX_FMT_YUYV,
                                                    V4L2_PIX_FMT_UYVY,   V4L2_PIX_FMT_MJPEG};

}  // namespace

struct V4l2Camera::Buffer {
  void* map = MAP_FAILED;
  std::size_t length = 0;
  Image<std::uint8_t> luma;  // packed and JPEG formats: what the consumer sees
  bool with_user = false;
  bool queued = false;
};

// The buffers of one opening of the device. A generation with frames still held by the
// consumer outlives its device (retired_) until they come back.
struct V4l2Camera::Generation {
  std::uint32_t id = 0;
  std::vector<Buffer> buffers;

  Generation() = default;
  Generation(const Generation&) = delete;
  Generation& operator=(const Generation&) = delete;
  ~Generation() {
    for (Buffer& b : buffers) {
      if (b.map != MAP_FAILED) ::munmap(b.map, b.length);
    }
  }
  [[nodiscard]] bool anyHeld() const {
    return std::any_of(buffers.begin(), buffers.end(), [](const Buffer& b) { return b.with_user; });
  }
};

Result<std::unique_ptr<V4l2Camera>> V4l2Camera::create(const V4l2CameraConfig& config) {
  if (config.width <= 0 || config.height <= 0) {
    return Error{"camera: width and height must be positive"};
  }
  if (config.buffer_count < 2 || config.buffer_count > 32) {
    return Error{"camera: buffer_count " + std::to_string(config.buffer_count) +
                 " is outside 2..32"};
  }
  if (!(config.frame_rate_hz > 0.0) || config.frame_rate_hz > 1000.0) {
    return Error{"camera: frame_rate_hz must be in (0, 1000]"};
  }
  if (config.reopen_initial_ns <= 0 || config.reopen_max_ns < config.reopen_initial_ns) {
    return Error{"camera: reopen back-off must satisfy 0 < initial <= max"};
  }
  for (const std::uint32_t f : config.pixel_formats) {
    if (lumaSource(f) == LumaSource::kUnsupported) {
      return Error{"camera: pixel format " + fourccText(f) +
                   " is not supported (GREY, NV12, NV21, NV16, NV61, YU12, YV12, 422P, YUYV, "
                   "YVYU, UYVY, VYUY, MJPG, JPEG are)"};
    }
  }
  std::unique_ptr<V4l2Camera> cam(new V4l2Camera(config));
  if (cam->config_.pixel_formats.empty()) {
    cam->config_.pixel_formats.assign(kDefaultFormats.begin(), kDefaultFormats.end());
  }
  if (Status s = cam->open(); !s.ok()) return s.error();
  return cam;
}

V4l2Camera::V4l2Camera(V4l2CameraConfig config) : config_(std::move(config)) {}

V4l2Camera::~V4l2Camera() {
  if (device_ && state_ == State::kStreaming) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    device_->ioctl(VIDIOC_STREAMOFF, &type);
  }
}

const V4l2Device* V4l2Camera::device() const { return device_ ? &*device_ : nullptr; }

hal::CameraFormat V4l2Camera::format() const {
  return {config_.width, config_.height, negotiated_.frame_rate_hz};
}

hal::CameraState V4l2Camera::state() const {
  return state_ == State::kDisconnected ? hal::CameraState::kDisconnected
                                        : hal::CameraState::kConnected;
}

Status V4l2Camera::open() {
  std::string path = config_.device_path;
  if (!config_.bus_info.empty()) {
    auto found = findCaptureDeviceByBusInfo(config_.bus_info);
    if (!found.ok()) return found.error();
    path = found.value();
  }
  auto opened = V4l2Device::open(path);
  if (!opened.ok()) return opened.error();
  V4l2Device dev = std::move(opened.value());
  const V4l2Capability& cap = dev.capability();
  const std::string who = "camera " + path + " (" + cap.card + ", " + cap.driver + ")";
  if (!cap.isVideoCapture() || !cap.hasStreaming()) {
    return Error{who + ": not a single-planar video capture device with mmap streaming"};
  }

  // --- Pixel format and size: the first preferred format the camera lists and keeps.
  std::vector<std::uint32_t> offered;
  v4l2_fmtdesc desc{};
  desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  for (; dev.ioctl(VIDIOC_ENUM_FMT, &desc) == 0; ++desc.index) offered.push_back(desc.pixelformat);
  std::string refusals;
  v4l2_format fmt{};
  bool accepted = false;
  for (const std::uint32_t want : config_.pixel_formats) {
    if (std::find(offered.begin(), offered.end(), want) == offered.end()) continue;
    fmt = {};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = static_cast<std::uint32_t>(config_.width);
    fmt.fmt.pix.height = static_cast<std::uint32_t>(config_.height);
    fmt.fmt.pix.pixelformat = want;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if (const int r = dev.ioctl(VIDIOC_S_FMT, &fmt); r < 0) {
      return Error{who + ": VIDIOC_S_FMT " + fourccText(want) + ": " + errnoText(-r) +
                   (r == -EBUSY ? " (another process is streaming from it)" : "")};
    }
    if (fmt.fmt.pix.pixelformat != want) {
      // Appended piecewise: `" " + std::string` trips GCC 12's -Wrestrict false positive at -O3
      // (PR 105651), which -Werror makes fatal in the release preset.
      refusals.append(" ").append(fourccText(want)).append(" became ");
      refusals.append(fourccText(fmt.fmt.pix.pixelformat)).append(";");
      continue;
    }
    if (fmt.fmt.pix.width != static_cast<std::uint32_t>(config_.width) ||
        fmt.fmt.pix.height != static_cast<std::uint32_t>(config_.height)) {
      refusals.append(" ").append(fourccText(want)).append(" only at ");
      refusals.append(std::to_string(fmt.fmt.pix.width)).append("x");
      refusals.append(std::to_string(fmt.fmt.pix.height)).append(";");
      continue;
    }
    accepted = true;
    break;
  }
  if (!accepted) {
    std::string wanted;
    for (const std::uint32_t f : config_.pixel_formats) wanted.append(" ").append(fourccText(f));
    std::string has;
    for (const std::uint32_t f : offered) has.append(" ").append(fourccText(f));
    return Error{who + ": refuses" + wanted + " at " + std::to_string(config_.width) + "x" +
                 std::to_string(config_.height) + " (it offers" + has + ";" + refusals + ")"};
  }
  const LumaSource luma = lumaSource(fmt.fmt.pix.pixelformat);
  if (Status s = checkFrameLayout(
          {luma, config_.width, config_.height, fmt.fmt.pix.bytesperline, fmt.fmt.pix.sizeimage});
      !s) {
    return Error{who + ": " + s.error().message};
  }

  // --- Frame rate: the camera may round it (vivid gives 25 for 30); format() tells.
  double rate_hz = 0.0;
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (dev.ioctl(VIDIOC_G_PARM, &parm) == 0 &&
      (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0) {
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator =
        static_cast<std::uint32_t>(std::lround(config_.frame_rate_hz * 1000.0));
    if (const int r = dev.ioctl(VIDIOC_S_PARM, &parm); r < 0) {
      return Error{who + ": VIDIOC_S_PARM: " + errnoText(-r)};
    }
    const v4l2_fract& tpf = parm.parm.capture.timeperframe;
    if (tpf.numerator != 0) rate_hz = static_cast<double>(tpf.denominator) / tpf.numerator;
  }

  // --- Controls, only those the configuration sets.
  const auto set_control = [&](std::uint32_t id, const char* name, std::int32_t value,
                               std::uint32_t auto_id, std::int32_t manual) -> Status {
    auto info = dev.queryControl(id);
    if (!info.ok() || info->disabled || info->read_only) {
      return Error{who + ": has no settable " + name +
                   " control; remove it from the configuration"};
    }
    if (value < info->minimum || value > info->maximum) {
      return Error{who + ": " + name + " " + std::to_string(value) + " is outside " +
                   std::to_string(info->minimum) + ".." + std::to_string(info->maximum)};
    }
    if (dev.queryControl(auto_id).ok()) (void)dev.setControl(auto_id, manual);  // auto off
    if (const int r = dev.setControl(id, value); r < 0) {
      return Error{who + ": setting " + name + ": " + errnoText(-r)};
    }
    return {};
  };
  if (config_.gain) {
    if (Status s = set_control(V4L2_CID_GAIN, "gain", *config_.gain, V4L2_CID_AUTOGAIN, 0); !s) {
      return s;
    }
  }
  if (config_.exposure_100us) {
    if (Status s = set_control(V4L2_CID_EXPOSURE_ABSOLUTE, "exposure", *config_.exposure_100us,
                               V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL);
        !s) {
      return s;
    }
  }

  // --- Buffers: request, map, and (for copies and decodes) a luma plane each.
  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(config_.buffer_count);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (const int r = dev.ioctl(VIDIOC_REQBUFS, &req); r < 0) {
    return Error{who + ": VIDIOC_REQBUFS: " + errnoText(-r)};
  }
  if (req.count < 2 || req.count > 32) {
    return Error{who + ": got " + std::to_string(req.count) + " buffers (2..32 needed)"};
  }
  auto gen = std::make_unique<Generation>();
  gen->id = ++generation_;
  gen->buffers.resize(req.count);
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (const int r = dev.ioctl(VIDIOC_QUERYBUF, &b); r < 0) {
      return Error{who + ": VIDIOC_QUERYBUF: " + errnoText(-r)};
    }
    Buffer& buf = gen->buffers[i];
    buf.length = b.length;
    buf.map = ::mmap(nullptr, b.length, PROT_READ, MAP_SHARED, dev.fd(), b.m.offset);
    if (buf.map == MAP_FAILED) return Error{who + ": mmap: " + errnoText(errno)};
    if (luma != LumaSource::kPlanar) buf.luma.reset(config_.width, config_.height);
  }
  if (luma == LumaSource::kJpeg && !jpeg_) {
    auto dec = MjpegDecoder::create();
    if (!dec.ok()) return dec.error();
    jpeg_.emplace(std::move(dec.value()));
  }

  // --- Start: every buffer queued, then STREAMON.
  device_.emplace(std::move(dev));
  current_ = std::move(gen);
  luma_ = luma;
  negotiated_ = {path,
                 device_->capability(),
                 fmt.fmt.pix.pixelformat,
                 fmt.fmt.pix.bytesperline,
                 fmt.fmt.pix.sizeimage,
                 rate_hz,
                 static_cast<int>(req.count),
                 luma == LumaSource::kPlanar};
  state_ = State::kStopped;
  if (Status s = start(); !s.ok()) {
    device_.reset();
    current_.reset();
    return Error{who + ": " + s.error().message};
  }
  return {};
}

int V4l2Camera::queue(std::uint32_t index) {
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = index;
  const int r = device_->ioctl(VIDIOC_QBUF, &b);
  if (r == 0) current_->buffers[index].queued = true;
  return r;
}

Status V4l2Camera::start() {
  if (state_ != State::kStopped || !device_) return Error{"camera: start() while not stopped"};
  for (std::uint32_t i = 0; i < current_->buffers.size(); ++i) {
    const Buffer& b = current_->buffers[i];
    if (b.with_user || b.queued) continue;
    if (const int r = queue(i); r < 0) return Error{"VIDIOC_QBUF: " + errnoText(-r)};
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (const int r = device_->ioctl(VIDIOC_STREAMON, &type); r < 0) {
    return Error{"VIDIOC_STREAMON: " + errnoText(-r)};
  }
  state_ = State::kStreaming;
  return {};
}

Status V4l2Camera::stop() {
  if (state_ != State::kStreaming) return Error{"camera: stop() while not streaming"};
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (const int r = device_->ioctl(VIDIOC_STREAMOFF, &type); r < 0) {
    return Error{"camera " + negotiated_.device_path + ": VIDIOC_STREAMOFF: " + errnoText(-r)};
  }
  // STREAMOFF takes back every queued buffer; held ones stay mapped and valid.
  for (Buffer& b : current_->buffers) b.queued = false;
  state_ = State::kStopped;
  return {};
}

void V4l2Camera::disconnect(int error) {
  ++stats_.disconnects;
  stats_.last_errno = error;
  if (device_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    device_->ioctl(VIDIOC_STREAMOFF, &type);  // fails on a vanished device; harmless
  }
  // Mappings survive close(): buffers the consumer holds stay readable until released.
  if (current_ && current_->anyHeld()) retired_.push_back(std::move(current_));
  current_.reset();
  device_.reset();
  state_ = State::kDisconnected;
  reopen_backoff_ns_ = config_.reopen_initial_ns;
  next_reopen_ns_ = monoNs() + reopen_backoff_ns_;
}

void V4l2Camera::tryReopen(std::int64_t now_ns) {
  if (now_ns < next_reopen_ns_) return;
  if (open().ok()) {
    ++counters_.reopen_count;
    return;
  }
  ++stats_.reopen_failures;
  reopen_backoff_ns_ = std::min(2 * reopen_backoff_ns_, config_.reopen_max_ns);
  next_reopen_ns_ = now_ns + reopen_backoff_ns_;
}

hal::IoResult V4l2Camera::deliver(Buffer& b, std::uint32_t index, const void* v4l2_buf,
                                  hal::CameraFrame& frame) {
  const auto& vb = *static_cast<const v4l2_buffer*>(v4l2_buf);
  const FrameLayout layout{luma_, config_.width, config_.height, negotiated_.bytesperline,
                           negotiated_.sizeimage};
  ImageView<const std::uint8_t> image;
  switch (convertFrame(layout, {vb.flags, vb.bytesused, static_cast<std::uint32_t>(b.length)},
                       static_cast<const std::uint8_t*>(b.map), b.luma.view(),
                       jpeg_ ? &*jpeg_ : nullptr, image)) {
    case FrameVerdict::kGood:
      break;
    case FrameVerdict::kErrorFlag:
      ++counters_.dropped_error_flag;
      return hal::IoResult::kWouldBlock;
    case FrameVerdict::kShort:
      ++counters_.dropped_short;
      return hal::IoResult::kWouldBlock;
    case FrameVerdict::kWrongSize:
      ++counters_.dropped_size;
      return hal::IoResult::kWouldBlock;
    case FrameVerdict::kCorrupt:
      ++stats_.dropped_corrupt;
      return hal::IoResult::kWouldBlock;
    case FrameVerdict::kUnsupported:
      return hal::IoResult::kError;
  }
  // Monotonic buffer timestamps are the driver's capture time; others (COPY from an M2M
  // device, UNKNOWN) are replaced by the dequeue time, the best we have.
  std::int64_t t_ns = 0;
  if ((vb.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
    t_ns = static_cast<std::int64_t>(vb.timestamp.tv_sec) * 1'000'000'000 +
           static_cast<std::int64_t>(vb.timestamp.tv_usec) * 1000;
  } else {
    t_ns = monoNs();
  }
  frame.image = image;
  frame.sequence = vb.sequence;
  frame.t_capture_ns = t_ns;
  frame.buffer_index = makeToken(current_->id, index);
  b.with_user = true;
  ++counters_.frames_ok;
  return hal::IoResult::kOk;
}

// Called with a buffer just dequeued: while the driver has a newer one ready, the older goes
// back to the camera unread (before any conversion: a skipped MJPEG frame costs no decode).
// Non-blocking: the fd is O_NONBLOCK, so "nothing newer" is EAGAIN at once. Any other error
// ends the skip; the next DQBUF meets it again and handles it.
void V4l2Camera::skipToNewest(void* v4l2_buf) {
  auto& b = *static_cast<v4l2_buffer*>(v4l2_buf);
  for (;;) {
    v4l2_buffer next{};
    next.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    next.memory = V4L2_MEMORY_MMAP;
    if (device_->ioctl(VIDIOC_DQBUF, &next) != 0) return;
    if (next.index >= current_->buffers.size()) return;
    current_->buffers[next.index].queued = false;
    if (const int q = queue(b.index); q < 0) stats_.last_errno = -q;  // shows at the next DQBUF
    ++stats_.dropped_stale;
    b = next;
  }
}

hal::IoResult V4l2Camera::acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) {
  std::int64_t now_ns = monoNs();
  const std::int64_t deadline_ns = now_ns + std::max<std::int64_t>(timeout_ns, 0);
  bool poll_error = false;
  for (;;) {
    if (state_ == State::kStopped) return hal::IoResult::kError;
    if (state_ == State::kDisconnected) {
      tryReopen(now_ns);
      if (state_ == State::kDisconnected) {
        if (now_ns >= deadline_ns) return hal::IoResult::kWouldBlock;
        sleepNs(std::min(deadline_ns, next_reopen_ns_) - now_ns);
        now_ns = monoNs();
        continue;
      }
    }
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    const int r = device_->ioctl(VIDIOC_DQBUF, &b);
    if (r == 0 && b.index < current_->buffers.size()) {
      current_->buffers[b.index].queued = false;
      if (config_.newest_frame) skipToNewest(&b);
      Buffer& buf = current_->buffers[b.index];
      const hal::IoResult d = deliver(buf, b.index, &b, frame);
      if (d == hal::IoResult::kOk) return d;
      // Dropped: straight back to the camera.
      if (const int q = queue(b.index); q < 0) disconnect(-q);
      now_ns = monoNs();
      continue;
    }
    if (r == -EAGAIN) {
      const std::int64_t left_ns = deadline_ns - now_ns;
      if (left_ns <= 0) return hal::IoResult::kWouldBlock;
      if (poll_error) {
        // POLLERR and still nothing to dequeue: no buffer is queued (the consumer holds
        // them all). Wait out the timeout rather than spin.
        sleepNs(left_ns);
        return hal::IoResult::kWouldBlock;
      }
      pollfd p{device_->fd(), POLLIN, 0};
      timespec ts{static_cast<time_t>(left_ns / 1'000'000'000),
                  static_cast<long>(left_ns % 1'000'000'000)};
      const int n = retryOnEintr([&] { return ::ppoll(&p, 1, &ts, nullptr); });
      now_ns = monoNs();
      if (n == 0) return hal::IoResult::kWouldBlock;
      // POLLERR also comes with a dead device or a failed stream: DQBUF says which.
      poll_error = n > 0 && (p.revents & POLLIN) == 0;
      continue;
    }
    // ENODEV: unplugged. EIO/EPIPE: the stream failed (vb2_queue_error); a reopen restarts
    // it. Anything else is a bug of ours or the driver's, not fixed by reopening.
    if (r == -ENODEV || r == -EIO || r == -EPIPE) {
      disconnect(-r);
      now_ns = monoNs();
      continue;
    }
    stats_.last_errno = -r;
    return hal::IoResult::kError;
  }
}

void V4l2Camera::release(const hal::CameraFrame& frame) {
  if (frame.buffer_index < 0) return;
  const auto token = static_cast<std::uint32_t>(frame.buffer_index);
  const std::uint32_t gen = token >> kIndexBits;
  const std::uint32_t index = token & ((1u << kIndexBits) - 1);
  if (current_ && (current_->id & kGenerationMask) == gen && index < current_->buffers.size()) {
    Buffer& b = current_->buffers[index];
    if (!b.with_user) return;  // released twice: ignore
    b.with_user = false;
    if (state_ != State::kStreaming) return;  // start() queues it
    // A failure here (ENODEV) shows again at the next DQBUF, which handles it.
    if (const int q = queue(index); q < 0) stats_.last_errno = -q;
    return;
  }
  for (auto it = retired_.begin(); it != retired_.end(); ++it) {
    if (((*it)->id & kGenerationMask) != gen || index >= (*it)->buffers.size()) continue;
    (*it)->buffers[index].with_user = false;
    ++stats_.stale_releases;
    if (!(*it)->anyHeld()) retired_.erase(it);  // unmaps
    return;
  }
}

}  // namespace ssl::drivers
