// GpioDebouncer: turns raw line edges into debounced GpioEvents (pure; drivers, sim and mock).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/gpio.hpp"

namespace ssl::hal {

// A raw edge is confirmed when the line keeps its new level for debounce_ns; an edge
// superseded sooner, or one that brings the line back to the level it already had, is a
// bounce. Every raw edge ends up counted once: events() + bounces() + (pending ? 1 : 0).
// libgpiod v1 has no kernel debounce, so this runs in user space on the kernel's edge
// timestamps. Fixed memory: confirmed events wait in a ring of kQueueCapacity.
class GpioDebouncer {
 public:
  static constexpr std::size_t kQueueCapacity = 16;

  GpioDebouncer(std::int64_t debounce_ns, bool initial_level)
      : debounce_ns_(debounce_ns), stable_(initial_level), raw_(initial_level) {}

  // A raw edge: the line's logical level became `level` at t_ns. Edges come in time order.
  void rawEdge(bool level, std::int64_t t_ns);

  // Confirms what has been stable long enough by now_ns and pops the oldest event.
  bool poll(std::int64_t now_ns, GpioEvent& event);

  [[nodiscard]] bool level() const { return stable_; }  // debounced level
  [[nodiscard]] std::uint64_t events() const { return events_; }
  [[nodiscard]] std::uint64_t bounces() const { return bounces_; }
  [[nodiscard]] std::uint64_t overflow() const { return overflow_; }  // events lost, ring full

 private:
  void confirm(std::int64_t now_ns);

  std::int64_t debounce_ns_;
  bool stable_;
  bool raw_;
  bool pending_ = false;
  std::int64_t raw_t_ns_ = 0;
  std::array<GpioEvent, kQueueCapacity> queue_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t events_ = 0;
  std::uint64_t bounces_ = 0;
  std::uint64_t overflow_ = 0;
};

}  // namespace ssl::hal
