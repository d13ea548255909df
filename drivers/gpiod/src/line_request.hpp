// LineRequest: one requested GPIO line, the only code that knows the libgpiod API.
#pragma once

#include <cstdint>
#include <memory>

#include "base/result.hpp"
#include "drivers/gpiod_line.hpp"

namespace ssl::drivers {

// A raw edge as the kernel timestamped it; `active` is the logical level after the edge.
struct RawEdge {
  bool active = false;
  std::int64_t t_ns = 0;  // CLOCK_MONOTONIC
};

// Implemented on libgpiod 1.6 (gpiod_v1.cpp). A libgpiod 2 port rewrites that file only:
// gpiod_request_lines() with a line config, gpiod_edge_event_buffer, and kernel debounce
// (GPIO_V2_LINE_ATTR_ID_DEBOUNCE) if wanted.
class LineRequest {
 public:
  static Result<std::unique_ptr<LineRequest>> requestInput(const GpioLineConfig& config);
  static Result<std::unique_ptr<LineRequest>> requestOutput(const GpioLineConfig& config);
  ~LineRequest();
  LineRequest(const LineRequest&) = delete;
  LineRequest& operator=(const LineRequest&) = delete;

  // Logical level: 1, 0, or -errno.
  [[nodiscard]] int value() const;
  // 0 or -errno.
  int setValue(bool active);
  // The edge events' descriptor (inputs), readable when edges are pending.
  [[nodiscard]] int eventFd() const;
  // Takes the pending edges without waiting (at most `max`); count, or -errno.
  int readEdges(RawEdge* out, int max);

  struct Impl;  // libgpiod's handles, defined in gpiod_v1.cpp

 private:
  explicit LineRequest(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ssl::drivers
