// HalKind: which implementation of the HAL auv-homing runs on (`hal:`).
#pragma once

#include <cstdint>

namespace ssl::config {

// Which implementation of the HAL the service runs on (chosen at run time, never by #ifdef).
enum class HalKind : std::uint8_t {
  kSim,    // the simulator (sim/): desktop runs, tests, the README's main job
  kLinux,  // the vehicle: V4L2 camera, SocketCAN, libgpiod lines
};

}  // namespace ssl::config
