// LineRequest on libgpiod 1.6 (Debian bookworm): chip lookup, line lookup, requests, events.
#include <gpiod.h>
#include <poll.h>

#include <cerrno>

#include "drivers/sys_error.hpp"
#include "line_request.hpp"

namespace ssl::drivers {

struct LineRequest::Impl {
  gpiod_chip* chip = nullptr;
  gpiod_line* line = nullptr;  // owned by the chip
  ~Impl() {
    if (line != nullptr) gpiod_line_release(line);
    if (chip != nullptr) gpiod_chip_close(chip);
  }
};

namespace {

std::string where(const GpioLineConfig& c) {
  return "GPIO " + c.chip + " line " +
         (c.line_name.empty() ? std::to_string(c.offset) : "'" + c.line_name + "'");
}

int requestFlags(const GpioLineConfig& c) {
  int flags = c.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  switch (c.bias) {
    case GpioBias::kAsIs:
      break;
    case GpioBias::kDisabled:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE;
      break;
    case GpioBias::kPullUp:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP;
      break;
    case GpioBias::kPullDown:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
      break;
  }
  return flags;
}

// Opens the chip and finds the line (not yet requested).
Result<std::unique_ptr<LineRequest::Impl>> findLine(const GpioLineConfig& c) {
  auto impl = std::make_unique<LineRequest::Impl>();
  if (c.chip.empty()) return Error{where(c) + ": no chip given"};
  impl->chip = gpiod_chip_open_lookup(c.chip.c_str());
  if (impl->chip == nullptr) {
    return Error{where(c) + ": cannot open the chip: " + errnoText(errno)};
  }
  if (!c.line_name.empty()) {
    impl->line = gpiod_chip_find_line(impl->chip, c.line_name.c_str());
    if (impl->line == nullptr) {
      return Error{where(c) + ": the chip (" + gpiod_chip_label(impl->chip) +
                   ") has no line of that name"};
    }
  } else {
    if (c.offset < 0 || static_cast<unsigned>(c.offset) >= gpiod_chip_num_lines(impl->chip)) {
      return Error{where(c) + ": offset out of range (the chip has " +
                   std::to_string(gpiod_chip_num_lines(impl->chip)) + " lines)"};
    }
    impl->line = gpiod_chip_get_line(impl->chip, static_cast<unsigned>(c.offset));
    if (impl->line == nullptr) return Error{where(c) + ": " + errnoText(errno)};
  }
  return impl;
}

Error requestError(const GpioLineConfig& c, gpiod_line* line, int error) {
  std::string msg = where(c) + ": request refused: " + errnoText(error);
  if (error == EBUSY && gpiod_line_consumer(line) != nullptr) {
    msg += std::string(" (in use by '") + gpiod_line_consumer(line) + "')";
  }
  return Error{msg};
}

}  // namespace

LineRequest::LineRequest(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LineRequest::~LineRequest() = default;

Result<std::unique_ptr<LineRequest>> LineRequest::requestInput(const GpioLineConfig& c) {
  auto found = findLine(c);
  if (!found.ok()) return found.error();
  auto impl = std::move(found.value());
  if (gpiod_line_request_both_edges_events_flags(impl->line, c.consumer.c_str(), requestFlags(c)) !=
      0) {
    const int e = errno;
    Error err = requestError(c, impl->line, e);
    impl->line = nullptr;  // not requested: nothing to release
    return err;
  }
  return std::unique_ptr<LineRequest>(new LineRequest(std::move(impl)));
}

Result<std::unique_ptr<LineRequest>> LineRequest::requestOutput(const GpioLineConfig& c) {
  auto found = findLine(c);
  if (!found.ok()) return found.error();
  auto impl = std::move(found.value());
  if (gpiod_line_request_output_flags(impl->line, c.consumer.c_str(), requestFlags(c),
                                      c.initial_active ? 1 : 0) != 0) {
    const int e = errno;
    Error err = requestError(c, impl->line, e);
    impl->line = nullptr;
    return err;
  }
  return std::unique_ptr<LineRequest>(new LineRequest(std::move(impl)));
}

int LineRequest::value() const {
  const int v = gpiod_line_get_value(impl_->line);
  return v < 0 ? -errno : v;
}

int LineRequest::setValue(bool active) {
  return gpiod_line_set_value(impl_->line, active ? 1 : 0) == 0 ? 0 : -errno;
}

int LineRequest::eventFd() const { return gpiod_line_event_get_fd(impl_->line); }

int LineRequest::readEdges(RawEdge* out, int max) {
  // gpiod_line_event_read_multiple() blocks on an empty queue: look first.
  pollfd p{eventFd(), POLLIN, 0};
  const int ready = retryOnEintr([&] { return ::poll(&p, 1, 0); });
  if (ready < 0) return -errno;
  if (ready == 0) return 0;
  constexpr int kBatch = 16;  // the kernel's v1 event queue holds 16
  gpiod_line_event events[kBatch];
  const int n = gpiod_line_event_read_multiple(impl_->line, events, max < kBatch ? max : kBatch);
  if (n < 0) return -errno;
  for (int i = 0; i < n; ++i) {
    // ACTIVE_LOW requests get logical edge types from the kernel already.
    out[i].active = events[i].event_type == GPIOD_LINE_EVENT_RISING_EDGE;
    out[i].t_ns =
        static_cast<std::int64_t>(events[i].ts.tv_sec) * 1'000'000'000 + events[i].ts.tv_nsec;
  }
  return n;
}

}  // namespace ssl::drivers
