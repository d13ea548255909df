// The start-up's configuration: file trust, the recording's and the flags' overrides, the params.
#include "startup.hpp"

#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "config/file_security.hpp"
#include "sim/hal/sim_vehicle_nodes.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace ssl::auv_homing {

Result<Startup> loadStartup(const Options& o) {
  Startup s;
  // A replay reads its manifest first: it names the configuration the run used.
  if (!o.replay_dir.empty()) {
    Result<recording::Manifest> m = recording::loadManifest(o.replay_dir);
    if (!m) return m.error().withContext("replay");
    s.manifest = std::move(m).value();
  }
  s.replaying = s.manifest.has_value();
  const std::string config_path =
      s.replaying && !o.config_given && !s.manifest->header.config_path.empty()
          ? s.manifest->header.config_path
          : o.config;
  // The files that say what the service does must be writable by root or its own user only
  // (sshd's StrictModes): the configuration before it is parsed, then the files it names.
  const config::FileTrust trust = config::processFileTrust();
  std::vector<std::string> untrusted;  // what --insecure-files let through
  auto trusted = [&](const std::vector<config::InputFile>& files) -> Status {
    for (const config::InputFile& f : files) {
      if (Status st = config::checkTrustedFiles({f}, trust); !st) {
        if (!o.insecure_files) return st.error().withContext("refusing to start");
        untrusted.push_back(st.error().message);
      }
    }
    return Status::okStatus();
  };
  if (Status st = trusted({{"", config_path}}); !st) return st.error();
  Result<config::ServiceConfig> loaded = config::loadServiceConfig(config_path);
  if (!loaded) return loaded.error();
  s.config = std::move(loaded).value();
  config::ServiceConfig& cfg = s.config;
  s.sim = cfg.hal == config::HalKind::kSim;
  if (o.insecure_files && !s.sim) {
    return Error{"--insecure-files is for development on the simulator; refused with hal: linux (" +
                 cfg.path + ")"};
  }

  // The simulator's files: the flags', or a replay's recorded ones (they define the camera
  // model, the target and the thrusters).
  std::string vehicle_file = o.vehicle;
  std::string world_file = o.world;
  if (s.replaying && s.sim) {
    if (vehicle_file.empty()) vehicle_file = s.manifest->header.sim_vehicle_path;
    if (world_file.empty()) world_file = s.manifest->header.sim_world_path;
  }
  if (s.sim && (!world_file.empty() || !vehicle_file.empty())) {
    Result<sim::SimConfig> sc =
        sim_io::loadSimConfig(vehicle_file.empty() ? cfg.sim.vehicle_path : vehicle_file,
                              world_file.empty() ? cfg.sim.world_path : world_file);
    if (!sc) return sc.error();
    cfg.sim.config = *sc;
    if (!world_file.empty()) cfg.sim.world_path = world_file;
    if (!vehicle_file.empty()) cfg.sim.vehicle_path = vehicle_file;
  }
  {
    std::vector<config::InputFile> named = config::inputFiles(cfg);
    if (!named.empty() && named.front().field.empty()) named.erase(named.begin());  // checked
    if (Status st = trusted(named); !st) return st.error();
    for (const std::string& m : untrusted) {
      std::cerr << "auv-homing: warning (--insecure-files): " << m << "\n";
    }
  }
  if (s.replaying) {
    const Result<std::uint64_t> h = recording::hashFile(cfg.path);
    if (h && *h != s.manifest->header.config_hash) {
      std::cerr << "auv-homing: replay: warning: " << cfg.path
                << " is not the configuration the recording was made with (its bytes differ): "
                   "the outputs may differ\n";
    }
  }

  // The flags' overrides.
  if (o.lockstep >= 0) cfg.sim.realtime = o.lockstep == 0;
  if (o.duration_s >= 0.0) cfg.sim.duration_s = o.duration_s;
  if (o.seed >= 0.0) cfg.sim.seed = static_cast<std::uint64_t>(o.seed);
  if (!o.telemetry.empty()) cfg.telemetry.path = o.telemetry == "none" ? "" : o.telemetry;

  s.params = auv_homing::serviceParamsOf(cfg);
  if (s.sim) {
    // The service runs on its own configuration, as on the vehicle (issue 16): the simulator is
    // the world it may be wrong about. Only the wiring must agree: the simulated nodes' ids are
    // SimHal's defaults (assembleSimHal builds it with them).
    if (!cfg.sim.config) return Error{cfg.path + ": hal: sim without a simulated vehicle"};
    if (cfg.target_from_sim) s.params.target = cfg.sim.config->world.target;  // the mission's
    if (Status st = auv_homing::checkSimWiring(s.params, *cfg.sim.config, sim::SimNodesConfig{});
        !st) {
      return st.error().withContext(cfg.path);
    }
    for (const std::string& d : auv_homing::simDifferences(s.params, *cfg.sim.config)) {
      std::cerr << "auv-homing: warning: " << cfg.path << ": " << d << " (" << cfg.sim.vehicle_path
                << ", " << cfg.sim.world_path << ")\n";
    }
  }
  s.lockstep =
      s.replaying ? (o.as_fast_as_possible || o.lockstep == 1) : (s.sim && !cfg.sim.realtime);
  if (s.replaying) {
    // A replay is a desktop tool: real-time scheduling is used where allowed, never required.
    cfg.threads.require_rt = false;
    cfg.threads.lock_memory = false;
  }
  return s;
}

}  // namespace ssl::auv_homing
