// The status LED (gpio.status_led) shows what the service is doing, readable from the
// surface or the tank side: steady while it holds the target, blinking while it looks for
// it, dark when it has stopped.
#pragma once

#include "control/homing_controller.hpp"
#include "hal/vehicle/lights.hpp"

namespace ssl::auv_homing {

constexpr hal::LightMode statusLightMode(control::HomingState state) {
  switch (state) {
    case control::HomingState::kAlign:
    case control::HomingState::kHome:
    case control::HomingState::kDocked:
      return hal::LightMode::kOn;  // the target is held
    case control::HomingState::kSearch:
    case control::HomingState::kLost:
      return hal::LightMode::kBlink;  // running, looking for it
    case control::HomingState::kSafe:
      break;
  }
  return hal::LightMode::kOff;  // SAFE: thrusters stopped (as after the service exits)
}

}  // namespace ssl::auv_homing
