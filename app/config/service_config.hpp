// ServiceConfig: auv-homing's one configuration file (hardware, camera, target, threads, gains).
#pragma once

#include <string>
#include <vector>

#include "base/result.hpp"
#include "config/file_security.hpp"
#include "config/service/camera_section.hpp"
#include "config/service/can_section.hpp"
#include "config/service/gpio_section.hpp"
#include "config/service/hal_kind.hpp"
#include "config/service/sim_section.hpp"
#include "config/service/telemetry_section.hpp"
#include "config/service/threads_section.hpp"
#include "config/service/vision_section.hpp"
#include "config/tuning_file.hpp"
#include "control/controller_config.hpp"
#include "target/target.hpp"
#include "tracking/tracker_config.hpp"

namespace ssl::config {

struct ServiceConfig {
  std::string path;  // the file this came from
  HalKind hal = HalKind::kSim;
  CameraSection camera;
  // The target file (absolute); empty: TargetGeometry::defaultA3() ("target: default"), or,
  // with hal: sim and no `target` key, the simulated world's target.
  std::string target_path;
  TargetGeometry target = TargetGeometry::defaultA3();
  // hal: sim without a `target` key: the target is the simulated world's (the mission's, not
  // a calibration the service could get wrong), so a run on another world takes that one's.
  bool target_from_sim = false;
  VisionSection vision;
  CanSection can;
  GpioSection gpio;
  ThreadsSection threads;
  tracking::TrackerConfig tracker;
  control::ControllerConfig controller;
  // can.params_file's saved tuning (loadServiceConfig reads it; parseServiceConfig does not):
  // applied over `controller` by the service, which keeps `controller` for the ranges.
  TuningValues tuning;
  TelemetrySection telemetry;
  SimSection sim;
};

// Loads and validates the configuration. Every error names the file, the line and the field
// ("auv-homing.yaml:12: can.node_id: must be in 1..125, got 200"); an error inside a file it
// refers to (calibration, target, simulator files) names that field, then that file's own
// error ("auv-homing.yaml:9: camera.calibration: cam.yaml:3: camera_matrix: ..."). Unknown
// and duplicate keys are refused at every level. Relative paths are resolved against the
// directory of `path`. The format, with what is required and the defaults, is documented in
// config/auv-homing.yaml (simulator) and config/auv-homing-vehicle.yaml (vehicle):
//
//   hal: sim | linux                               # required
//   camera: {device | bus_info, width, height, frame_rate_hz, pixel_format, buffer_count,
//            exposure_100us, gain, calibration, extrinsics: {translation_m, mount_rpy_deg}}
//   target: default | PATH
//   vision: {full_frame_every, roi_size_px, roi_radius_scale, min_confidence_for_roi}
//   can: {interface, node_id, heartbeat_ms, receive_buffer_bytes, bus_off_restart_ms,
//         thrusters: {...}, imu: {...}, depth: {...}, collision: {...}}
//   gpio: {kill_switch: {chip, line, active_low, bias, debounce_ms, kill_when_active,
//          latching}, leak: {...}, lights: {chip, line, active_low, blink_on_ms, ...},
//          status_led: {...}}
//   threads: {lock_memory, require_rt, vision: {sched, priority, cpu}, tracker, control,
//             can, telemetry}
//   tracker: {every field of tracking::TrackerConfig}
//   controller: {config/controller_yaml.hpp's format}
//   telemetry: {path, rate_hz}
//   sim: {vehicle, world, seed, realtime, duration_s}
//
// With can.params_file set, loadServiceConfig also reads that file's saved tuning
// (config/tuning_file.hpp): an error there is "path: can.params_file: params.yaml:3: ...".
//
// Cross-checks: the calibration's image size equals camera width x height (a calibration is
// never rescaled); can.thrusters.count equals the allocation's thruster count; with hal: sim,
// the allocation (when given) has the simulated vehicle's thruster count and the camera size
// is the simulated camera's. What hal: linux requires: camera (device, calibration,
// extrinsics), target, can (interface, node_id), gpio (kill_switch, leak), controller (with
// its allocation). What hal: sim requires: sim (vehicle, world); the camera model, extrinsics,
// target and allocation default to the simulated ones.
Result<ServiceConfig> loadServiceConfig(const std::string& path);

// The same from text; `name` is used in messages and `base_dir` resolves relative paths.
Result<ServiceConfig> parseServiceConfig(const std::string& text, const std::string& name,
                                         const std::string& base_dir);

// Every file `c` was read from: the configuration itself (field ""), camera.calibration,
// target, and with hal: sim sim.vehicle, sim.world and the files the world names (field
// "sim.world"). What auv-homing checks with checkTrustedFiles() before it starts.
std::vector<InputFile> inputFiles(const ServiceConfig& c);

// "sim" / "linux".
const char* halName(HalKind hal);

}  // namespace ssl::config
