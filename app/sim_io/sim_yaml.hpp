// Loading the simulator's vehicle and world descriptions from YAML (sim/config/*.yaml).
#pragma once

#include <string>

#include "base/result.hpp"
#include "sim/sim_world.hpp"

namespace ssl::sim_io {

// The vehicle file (sim/config/starbug.yaml): name, body, nose_m, thrusters (1 to 8, in
// command order), imu, depth, collision, camera. body and thrusters are required, with all
// their fields; the sensor and camera sections and their fields are optional (defaults of
// the structs in sim/*.hpp). Angles are in degrees in the file (`heading_deg`,
// `gyro_noise_deg_s`), radians in the structs. Unknown and duplicate keys are refused.
// Errors name the file, the line and the field: "starbug.yaml:12: body.mass_kg: must be > 0,
// got -1".
Result<sim::VehicleConfig> loadVehicleYaml(const std::string& path);
Result<sim::VehicleConfig> parseVehicleYaml(const std::string& text, const std::string& name);

// The world file (sim/config/tank.yaml): step_ms, environment, optics, current, start,
// target (geometry: a3-default | a1-long-range, or geometry_file: a target YAML, relative to
// this file's folder; position_m, heading_deg, pitch_deg, roll_deg, present_at_start, sway),
// schedule (list of {t_s, action: remove | replace | move, by_m | to: {position_m,
// heading_deg, pitch_deg, roll_deg}, duration_s}), distractors (list of {kind:
// single_circle | ring_texture, position_m, heading_deg, pitch_deg, roll_deg, radius_m}),
// background_image (a PGM or PNG, relative to this file's folder). target.position_m is
// required; everything else is optional. `base_dir` resolves the relative paths ("" for
// the working directory).
Result<sim::WorldConfig> loadWorldYaml(const std::string& path);
Result<sim::WorldConfig> parseWorldYaml(const std::string& text, const std::string& name,
                                        const std::string& base_dir);

// Both files, then validateSimConfig (the checks across them, e.g. sensor rates against
// the integration step), whose message is prefixed with the world file's name.
Result<sim::SimConfig> loadSimConfig(const std::string& vehicle_path,
                                     const std::string& world_path);

}  // namespace ssl::sim_io
