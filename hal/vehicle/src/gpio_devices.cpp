// KillSwitch, LeakSensor and Lights: small state machines over the GPIO interfaces.
#include "hal/vehicle/kill_switch.hpp"
#include "hal/vehicle/leak_sensor.hpp"
#include "hal/vehicle/lights.hpp"

namespace ssl::hal {

KillSwitch::KillSwitch(GpioInput& line, const KillSwitchConfig& config, std::int64_t now_ns)
    : line_(line), config_(config) {
  bool active = false;
  if (line_.read(active) != IoResult::kOk) {
    ++counters_.read_errors;
    apply(true, now_ns);
    return;
  }
  apply(active == config_.kill_when_active, now_ns);
}

void KillSwitch::apply(bool kill_position, std::int64_t t_ns) {
  kill_position_ = kill_position;
  if (kill_position && !killed_) {
    killed_ = true;
    killed_at_ns_ = t_ns;
    ++counters_.kills;
  } else if (!kill_position && killed_ && !config_.latching) {
    killed_ = false;
  }
}

void KillSwitch::poll(std::int64_t now_ns) {
  GpioEvent e;
  for (;;) {
    const IoResult r = line_.poll(now_ns, e);
    if (r == IoResult::kWouldBlock) break;
    if (r == IoResult::kError) {
      ++counters_.read_errors;
      apply(true, now_ns);  // cannot tell: stop the vehicle
      return;
    }
    const bool active = e.edge == GpioEdge::kRising;
    apply(active == config_.kill_when_active, e.t_ns);
  }
}

bool KillSwitch::reset(std::int64_t now_ns) {
  bool active = false;
  if (line_.read(active) != IoResult::kOk) {
    ++counters_.read_errors;
    apply(true, now_ns);
    return false;
  }
  kill_position_ = active == config_.kill_when_active;
  if (kill_position_) return false;
  killed_ = false;
  return true;
}

LeakSensor::LeakSensor(GpioInput& line, std::int64_t now_ns) : line_(line) {
  bool active = false;
  if (line_.read(active) != IoResult::kOk) {
    ++read_errors_;
    fault_ = true;
  } else if (active) {
    detect(now_ns);
  }
}

void LeakSensor::detect(std::int64_t t_ns) {
  if (!leak_) {
    leak_ = true;
    leak_at_ns_ = t_ns;
  }
}

void LeakSensor::poll(std::int64_t now_ns) {
  GpioEvent e;
  for (;;) {
    const IoResult r = line_.poll(now_ns, e);
    if (r == IoResult::kWouldBlock) break;
    if (r == IoResult::kError) {
      ++read_errors_;
      fault_ = true;
      return;
    }
    if (e.edge == GpioEdge::kRising) detect(e.t_ns);
  }
  fault_ = false;
}

void Lights::setMode(LightMode mode, std::int64_t now_ns) {
  mode_ = mode;
  phase_start_ns_ = now_ns;
  written_ok_ = false;  // force a write
  poll(now_ns);
}

void Lights::drive(bool on) {
  if (written_ok_ && on == wanted_) return;
  wanted_ = on;
  written_ok_ = line_.set(on) == IoResult::kOk;
  if (!written_ok_) ++write_errors_;
}

void Lights::poll(std::int64_t now_ns) {
  switch (mode_) {
    case LightMode::kOff:
      drive(false);
      return;
    case LightMode::kOn:
      drive(true);
      return;
    case LightMode::kBlink: {
      const std::int64_t period = config_.blink_on_ns + config_.blink_off_ns;
      const std::int64_t phase = period > 0 ? (now_ns - phase_start_ns_) % period : 0;
      drive(phase < config_.blink_on_ns);
      return;
    }
  }
}

}  // namespace ssl::hal
