// LeakSensor: water ingress detector on a GPIO input; a leak latches, a dead line alarms.
#pragma once

#include <cstdint>

#include "hal/gpio.hpp"

namespace ssl::hal {

// The line is active when water bridges the probe. A leak never clears by itself (water
// does not leave the hull): it latches until the process restarts. A line that cannot be
// read is a fault, reported with the leak in alarm(): the failsafe cannot rule a leak out.
class LeakSensor {
 public:
  LeakSensor(GpioInput& line, std::int64_t now_ns);

  void poll(std::int64_t now_ns);
  [[nodiscard]] bool leak() const { return leak_; }
  [[nodiscard]] std::int64_t leakAtNs() const { return leak_at_ns_; }
  [[nodiscard]] bool fault() const { return fault_; }  // last poll()/read() failed
  [[nodiscard]] bool alarm() const { return leak_ || fault_; }
  [[nodiscard]] std::uint64_t readErrors() const { return read_errors_; }

 private:
  void detect(std::int64_t t_ns);

  GpioInput& line_;
  bool leak_ = false;
  bool fault_ = false;
  std::int64_t leak_at_ns_ = 0;
  std::uint64_t read_errors_ = 0;
};

}  // namespace ssl::hal
