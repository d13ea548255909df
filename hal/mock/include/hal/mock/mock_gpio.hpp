// MockGpioInput / MockGpioOutput: scriptable GPIO lines (edges, bounce, failures) for tests.
#pragma once

#include <cstdint>

#include "hal/gpio.hpp"
#include "hal/gpio_debouncer.hpp"

namespace ssl::hal::mock {

// Raw edges go through the same GpioDebouncer the Linux driver uses.
class MockGpioInput final : public GpioInput {
 public:
  MockGpioInput(std::int64_t debounce_ns, bool initial_level)
      : debouncer_(debounce_ns, initial_level) {}

  // The line's logical level becomes `level` at t_ns (time order).
  void rawEdge(bool level, std::int64_t t_ns) { debouncer_.rawEdge(level, t_ns); }
  // A bouncy transition to `level`: `bounces` extra back-and-forth edges spaced by
  // spacing_ns, starting at t_ns; the line settles at `level`.
  void bouncyEdge(bool level, std::int64_t t_ns, int bounces, std::int64_t spacing_ns);
  // Edges the kernel lost (its event queue overflowed).
  void loseEdges(std::uint64_t n) { lost_ += n; }
  void setFailing(bool failing) { failing_ = failing; }

  IoResult poll(std::int64_t now_ns, GpioEvent& event) override;
  IoResult read(bool& active) override;
  [[nodiscard]] GpioInputCounters counters() const override {
    return {debouncer_.events(), debouncer_.bounces(), lost_ + debouncer_.overflow()};
  }

 private:
  GpioDebouncer debouncer_;
  std::uint64_t lost_ = 0;
  bool failing_ = false;
};

class MockGpioOutput final : public GpioOutput {
 public:
  IoResult set(bool active) override;
  [[nodiscard]] bool get() const override { return level_; }

  void setFailing(bool failing) { failing_ = failing; }
  [[nodiscard]] std::uint64_t sets() const { return sets_; }  // successful set()s
  [[nodiscard]] std::uint64_t transitions() const { return transitions_; }

 private:
  bool level_ = false;
  bool failing_ = false;
  std::uint64_t sets_ = 0;
  std::uint64_t transitions_ = 0;
};

}  // namespace ssl::hal::mock
