// GpioSection: auv-homing.yaml's `gpio:` (kill switch, leak sensor, lights, status LED).
#pragma once

#include <optional>

#include "drivers/gpiod_line.hpp"
#include "hal/vehicle/kill_switch.hpp"
#include "hal/vehicle/lights.hpp"

namespace ssl::config {

struct KillSwitchSection {
  drivers::GpioLineConfig line;
  hal::KillSwitchConfig behaviour;
};

struct LightSection {
  drivers::GpioLineConfig line;
  hal::LightsConfig pattern;
};

// GPIO lines (libgpiod). With hal: linux, kill_switch and leak are required: a vehicle
// without them must not run. lights and status_led are optional everywhere.
struct GpioSection {
  std::optional<KillSwitchSection> kill_switch;
  std::optional<drivers::GpioLineConfig> leak;
  std::optional<LightSection> lights;
  std::optional<LightSection> status_led;
};

}  // namespace ssl::config
