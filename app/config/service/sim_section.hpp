// SimSection: auv-homing.yaml's `sim:` (the simulator's files, seed, pacing).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "sim/sim_world.hpp"

namespace ssl::config {

struct SimSection {
  std::string vehicle_path;  // sim/config/starbug.yaml style (absolute once loaded)
  std::string world_path;    // a scenario (sim/config/tank.yaml style)
  // Both files, loaded and checked together (sim_io::loadSimConfig's rules) with hal: sim;
  // with hal: linux the section's keys are checked but its files are not read.
  std::optional<sim::SimConfig> config;
  std::uint64_t seed = 1;
  bool realtime = true;     // paced against the wall clock; false: lock-step, as fast as it goes
  double duration_s = 0.0;  // simulated time to run; 0: until stopped
};

}  // namespace ssl::config
