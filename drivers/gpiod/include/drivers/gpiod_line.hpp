// GpiodInput / GpiodOutput: hal::GpioInput / hal::GpioOutput on the GPIO character device.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "base/result.hpp"
#include "hal/gpio.hpp"
#include "hal/gpio_debouncer.hpp"

namespace ssl::drivers {

enum class GpioBias : std::uint8_t { kAsIs, kDisabled, kPullUp, kPullDown };

// Where a line is and how to drive it, as the configuration gives it.
struct GpioLineConfig {
  // The chip: "gpiochip0", "/dev/gpiochip0", its label ("gpio-sim.0-node0") or its number.
  std::string chip;
  // The line: by name when set (the device tree's or gpio-sim's line name), else by offset.
  std::string line_name;
  int offset = -1;
  bool active_low = false;  // the logical level is the inverse of the electrical one
  GpioBias bias = GpioBias::kAsIs;
  std::int64_t debounce_ns = 0;         // inputs: how long a new level must hold to count
  bool initial_active = false;          // outputs: the level driven from the moment of the request
  std::string consumer = "ssl-homing";  // shown by gpioinfo as the line's user
};

class LineRequest;  // the libgpiod part (gpiod_v1.cpp), kept apart for a libgpiod v2 port

// An input with both-edge events, debounced in user space (hal::GpioDebouncer) on the
// kernel's event timestamps (CLOCK_MONOTONIC). libgpiod v1 has neither kernel debounce nor
// event sequence numbers; an edge lost in the kernel's 16-event queue shows as two edges of
// the same direction in a row and is counted in event_overflow.
class GpiodInput final : public hal::GpioInput {
 public:
  // Errors name the chip and line and say why (no such chip or line, line busy, EPERM).
  static Result<std::unique_ptr<GpiodInput>> open(const GpioLineConfig& config);
  ~GpiodInput() override;
  GpiodInput(const GpiodInput&) = delete;
  GpiodInput& operator=(const GpiodInput&) = delete;

  hal::IoResult poll(std::int64_t now_ns, hal::GpioEvent& event) override;
  hal::IoResult read(bool& active) override;
  [[nodiscard]] hal::GpioInputCounters counters() const override;

  // Sleeps until the kernel has an edge for us or timeout_ns passed (kOk: an edge).
  hal::IoResult waitEdge(std::int64_t timeout_ns);
  [[nodiscard]] int eventFd() const;  // for an owner's epoll set

 private:
  GpiodInput(std::unique_ptr<LineRequest> line, std::int64_t debounce_ns, bool level);
  hal::IoResult drainKernelEvents();

  std::unique_ptr<LineRequest> line_;
  hal::GpioDebouncer debouncer_;
  bool last_raw_level_;
  std::uint64_t lost_edges_ = 0;
};

class GpiodOutput final : public hal::GpioOutput {
 public:
  static Result<std::unique_ptr<GpiodOutput>> open(const GpioLineConfig& config);
  ~GpiodOutput() override;
  GpiodOutput(const GpiodOutput&) = delete;
  GpiodOutput& operator=(const GpiodOutput&) = delete;

  hal::IoResult set(bool active) override;
  [[nodiscard]] bool get() const override { return level_; }

 private:
  GpiodOutput(std::unique_ptr<LineRequest> line, bool level);

  std::unique_ptr<LineRequest> line_;
  bool level_;
};

}  // namespace ssl::drivers
