// KillSwitch: the vehicle's kill switch on a GPIO input (fails safe: unknown means killed).
#pragma once

#include <cstdint>

#include "hal/gpio.hpp"

namespace ssl::hal {

struct KillSwitchConfig {
  // The driver reports the logical level (active-low lines inverted in its configuration);
  // here "active" is the kill position unless inverted. A magnetic key that must stay in
  // place to run is kill_when_active = false (removing it deactivates the line).
  bool kill_when_active = true;
  // Once killed, stay killed until reset() (with the switch back in the run position).
  bool latching = true;
};

struct KillSwitchCounters {
  std::uint64_t kills = 0;        // transitions to killed
  std::uint64_t read_errors = 0;  // poll()/read() failures (each one kills)
};

class KillSwitch {
 public:
  // Reads the line at once; an unreadable line starts killed.
  KillSwitch(GpioInput& line, const KillSwitchConfig& config, std::int64_t now_ns);

  // Consumes the line's debounced edges. Never blocks.
  void poll(std::int64_t now_ns);
  [[nodiscard]] bool killed() const { return killed_; }
  [[nodiscard]] std::int64_t killedAtNs() const { return killed_at_ns_; }
  // Clears a latched kill if the switch is in the run position now; false otherwise.
  bool reset(std::int64_t now_ns);
  [[nodiscard]] const KillSwitchCounters& counters() const { return counters_; }

 private:
  void apply(bool kill_position, std::int64_t t_ns);

  GpioInput& line_;
  KillSwitchConfig config_;
  bool killed_ = false;
  bool kill_position_ = false;
  std::int64_t killed_at_ns_ = 0;
  KillSwitchCounters counters_;
};

}  // namespace ssl::hal
