// HalBundle: the HAL a run is assembled on (the simulator, a recording or the vehicle's drivers).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "base/result.hpp"
#include "config/service_config.hpp"
#include "hal/clock.hpp"
#include "hal/vehicle/kill_switch.hpp"
#include "homing_service.hpp"
#include "recording/recording_manifest.hpp"
#include "recording/replay_hal.hpp"
#include "sim/hal/sim_hal.hpp"

namespace ssl::auv_homing {

// The lock-step tick (runLockstep's default; a recording keeps the one it was made with).
inline constexpr std::int64_t kLockstepTickNs = 2'000'000;

// Whatever one kind of HAL is made of (the world, the drivers, the recording): the bundle's
// pointers point into it, and it lives as long as the bundle.
struct HalStorage {
  HalStorage() = default;
  HalStorage(const HalStorage&) = delete;
  HalStorage& operator=(const HalStorage&) = delete;
  virtual ~HalStorage() = default;
};

// The HAL behind the service's interfaces, whichever kind it is, and what the run needs of
// it. Declared before the service (and the recording taps), which must not outlive it.
struct HalBundle {
  auv_homing::ServiceIo io;           // the camera, the CAN bus, the GPIO lines
  const hal::Clock* clock = nullptr;  // the service's time
  std::string can_interface;          // the bus's name in a recording ("sim0", "replay0", "can0")
  std::int64_t lockstep_tick_ns = kLockstepTickNs;
  // Set by the kind that has one (else null), for the run modes and the reports:
  sim::SimHal* sim = nullptr;                    // hal: sim: the world and its HAL side
  recording::ReplayHal* replay = nullptr;        // --replay
  recording::PacedClock* paced_clock = nullptr;  // --replay at the recorded pace
  std::unique_ptr<HalStorage> storage;

  // The simulated world (hal: sim; a replay has none): the truth the telemetry logs.
  [[nodiscard]] const sim::SimWorld* world() const {
    return sim != nullptr ? &sim->world() : nullptr;
  }
};

// hal: sim: the world of config.sim, its CAN nodes and camera (sim_hal_assembly.cpp). In
// lock-step the clock is the world's time; in real time the steady clock.
Result<HalBundle> assembleSimHal(const config::ServiceConfig& config, bool lockstep);

// --replay: the recording in `dir` in place of the HAL (replay_hal_assembly.cpp), as fast as
// possible in lock-step, else at the recorded pace. No GPIO was recorded: the kill switch
// reads "run" (as `kill_switch` defines it) and the leak sensor "dry".
Result<HalBundle> assembleReplayHal(const std::string& dir, recording::Manifest manifest,
                                    const hal::KillSwitchConfig& kill_switch, bool lockstep);

// hal: linux: the V4L2 camera, the SocketCAN bus and the GPIO lines of `config`
// (linux_hal_assembly.cpp).
Result<HalBundle> assembleLinuxHal(const config::ServiceConfig& config);

}  // namespace ssl::auv_homing
