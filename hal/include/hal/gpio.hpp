// GpioInput / GpioOutput: the interfaces of single digital lines (libgpiod, simulator, mock).
#pragma once

#include <cstdint>

#include "hal/io_result.hpp"

namespace ssl::hal {

enum class GpioEdge : std::uint8_t { kRising, kFalling };

// A debounced edge of a logical level (active-low lines are already inverted by the driver,
// so kRising always means "became active").
struct GpioEvent {
  GpioEdge edge = GpioEdge::kRising;
  std::int64_t t_ns = 0;  // time of the raw edge that started the stable level, CLOCK_MONOTONIC
};

struct GpioInputCounters {
  std::uint64_t events = 0;          // debounced edges delivered by poll()
  std::uint64_t bounces = 0;         // raw edges rejected by the debounce filter
  std::uint64_t event_overflow = 0;  // raw edges lost by the driver (kernel queue overflow)
};

class GpioInput {
 public:
  virtual ~GpioInput() = default;

  // Non-blocking: returns the next debounced edge in `event` (kOk), or kWouldBlock. An edge
  // is confirmed once the line has kept its new level for the debounce period, so `now_ns`
  // (CLOCK_MONOTONIC) is passed in to let a quiet line confirm a pending edge.
  virtual IoResult poll(std::int64_t now_ns, GpioEvent& event) = 0;

  // The current debounced logical level (true = active).
  virtual IoResult read(bool& active) = 0;

  [[nodiscard]] virtual GpioInputCounters counters() const = 0;
};

class GpioOutput {
 public:
  virtual ~GpioOutput() = default;

  // Drives the line to the logical level (true = active). Non-blocking.
  virtual IoResult set(bool active) = 0;

  // The level last set successfully.
  [[nodiscard]] virtual bool get() const = 0;
};

}  // namespace ssl::hal
