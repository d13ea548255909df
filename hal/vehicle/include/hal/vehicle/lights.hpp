// Lights: a GPIO output driven on, off or blinking (the lamps, the status LED).
#pragma once

#include <cstdint>

#include "hal/gpio.hpp"

namespace ssl::hal {

enum class LightMode : std::uint8_t { kOff, kOn, kBlink };

struct LightsConfig {
  std::int64_t blink_on_ns = 250'000'000;
  std::int64_t blink_off_ns = 750'000'000;
};

class Lights {
 public:
  Lights(GpioOutput& line, const LightsConfig& config) : line_(line), config_(config) {}

  // Takes effect at once (a blink starts with its on phase at now_ns).
  void setMode(LightMode mode, std::int64_t now_ns);
  // Advances the blink pattern. Never blocks; a failed write is retried next poll.
  void poll(std::int64_t now_ns);
  [[nodiscard]] LightMode mode() const { return mode_; }
  [[nodiscard]] std::uint64_t writeErrors() const { return write_errors_; }

 private:
  void drive(bool on);

  GpioOutput& line_;
  LightsConfig config_;
  LightMode mode_ = LightMode::kOff;
  std::int64_t phase_start_ns_ = 0;
  bool wanted_ = false;
  bool written_ok_ = false;
  std::uint64_t write_errors_ = 0;
};

}  // namespace ssl::hal
