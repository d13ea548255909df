// auv-homing.yaml's `sim:`: the simulator's files (loaded and checked with hal: sim), seed, pacing.
#include <limits>
#include <utility>

#include "config/service/section_readers.hpp"
#include "sim_io/sim_yaml.hpp"

namespace ssl::config::service_sections {

yaml::Fail readSim(const yaml::Section& root, const Context& ctx, SimSection* out) {
  yaml::Section s;
  if (auto f = root.open("sim", {"vehicle", "world", "seed", "realtime", "duration_s"}, &s)) {
    return f;
  }
  if (ctx.simHal()) {
    if (auto f = s.require({"vehicle", "world"})) return f;
  }
  if (auto f = readPath(s, "vehicle", ctx.base_dir, &out->vehicle_path)) return f;
  if (auto f = readPath(s, "world", ctx.base_dir, &out->world_path)) return f;
  if (auto f =
          s.integer<std::uint64_t>("seed", 0, std::numeric_limits<long long>::max(), &out->seed)) {
    return f;
  }
  if (auto f = s.boolean("realtime", &out->realtime)) return f;
  if (auto f = s.real("duration_s", &out->duration_s, yaml::Range::nonNegative())) return f;
  if (!ctx.simHal()) return std::nullopt;  // the vehicle does not read the simulator's files
  Result<sim::VehicleConfig> vehicle = sim_io::loadVehicleYaml(out->vehicle_path);
  if (!vehicle) return s.bad("vehicle", vehicle.error().message);
  Result<sim::WorldConfig> world = sim_io::loadWorldYaml(out->world_path);
  if (!world) return s.bad("world", world.error().message);
  sim::SimConfig both{std::move(vehicle).value(), std::move(world).value()};
  if (auto e = sim::validateSimConfig(both)) {
    return yaml::Failure{s.line(),
                         "sim: " + out->vehicle_path + " with " + out->world_path + ": " + *e};
  }
  out->config = std::move(both);
  return std::nullopt;
}

}  // namespace ssl::config::service_sections
