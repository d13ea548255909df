// Startup: the configuration a run uses, as its files, a recording and the flags say.
#pragma once

#include <optional>

#include "base/result.hpp"
#include "command_line.hpp"
#include "config/service_config.hpp"
#include "recording/recording_manifest.hpp"
#include "service_params.hpp"

namespace ssl::auv_homing {

struct Startup {
  // The file's configuration with the flags' overrides (--world, --vehicle, --lockstep,
  // --duration, --seed, --telemetry) and, for a replay, the recording's simulator files.
  config::ServiceConfig config;
  // The service's parameters: the configuration's, with hal: sim the simulated vehicle's.
  auv_homing::ServiceParams params;
  // --replay: the recording's manifest (assembleReplayHal takes it over).
  std::optional<recording::Manifest> manifest;
  bool sim = false;        // hal: sim (also when replaying a recording of the simulator)
  bool replaying = false;  // --replay
  // One thread steps the HAL and the service in turn (the simulator's lock-step, a replay as
  // fast as possible), deterministic; otherwise the service runs its threads in real time.
  bool lockstep = false;
};

// Reads the configuration `options` names (with --replay and no --config: the one the
// recording was made with), after checking that the files which say what the service does
// are writable by root or their owner only (--insecure-files, with hal: sim only: warnings on
// stderr instead). Applies the overrides; a replay's configuration differing from the
// recorded one is a warning on stderr. A replay never requires real-time scheduling or
// mlockall. The error's message is what auv-homing prints after "auv-homing: ".
Result<Startup> loadStartup(const Options& options);

}  // namespace ssl::auv_homing
