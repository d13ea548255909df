// ServiceConfig: auv-homing's one configuration file (hardware, camera, target, threads, gains).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "auv_homing/thread_policy.hpp"
#include "base/result.hpp"
#include "config/file_security.hpp"
#include "control/controller_config.hpp"
#include "drivers/gpiod_line.hpp"
#include "drivers/socketcan_bus.hpp"
#include "drivers/v4l2_camera.hpp"
#include "geometry/camera_model.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/vehicle/collision_sensor.hpp"
#include "hal/vehicle/depth_sensor.hpp"
#include "hal/vehicle/imu.hpp"
#include "hal/vehicle/kill_switch.hpp"
#include "hal/vehicle/lights.hpp"
#include "hal/vehicle/thrusters.hpp"
#include "sim/sim_world.hpp"
#include "ssl/target.hpp"
#include "tracking/tracker_config.hpp"

namespace ssl::config {

// Which implementation of the HAL the service runs on (chosen at run time, never by #ifdef).
enum class HalKind : std::uint8_t {
  kSim,    // the simulator (sim/): desktop runs, tests, the README's main job
  kLinux,  // the vehicle: V4L2 camera, SocketCAN, libgpiod lines
};

struct CameraSection {
  // The V4L2 device as drivers::V4l2Camera takes it: path or bus_info, width, height,
  // pixel formats (best first), frame rate, buffer count, exposure, gain. With hal: sim,
  // width and height are the simulated camera's.
  drivers::V4l2CameraConfig device;
  // The calibration file (absolute once loaded); empty with hal: sim when the model is the
  // simulated camera's own (no `calibration` key).
  std::string calibration_path;
  // The camera model the detector and the pose use. Always set when loadServiceConfig
  // succeeds (CameraModel has no default state, hence the optional).
  std::optional<geometry::CameraModel> model;
  // X_vehicle = T_vehicle_cam X_cam (config/extrinsics_yaml.hpp); with hal: sim and no
  // `extrinsics`, the simulated camera's mount.
  Eigen::Isometry3d T_vehicle_cam = Eigen::Isometry3d::Identity();
};

// ROI scheduling: a full-frame detection at least every full_frame_every frames and whenever
// the tracker is lost or its confidence is below min_confidence_for_roi; otherwise one square
// ROI per predicted landmark, of side max(roi_size_px, roi_radius_scale x predicted radius).
struct VisionSection {
  int full_frame_every = 10;
  int roi_size_px = 100;
  double roi_radius_scale = 3.0;
  double min_confidence_for_roi = 0.3;
  bool drop_repeated_frames = true;
  int helper_threads = 0;  // threads sharing a full frame's coarse response with vision
};

// The CAN bus and the DroneCAN devices on it (hal/vehicle/*.hpp).
struct CanSection {
  drivers::SocketCanConfig bus;    // interface ("can0"), receive buffer, bus-off restart
  hal::dronecan::NodeConfig node;  // our node id (1..125) and heartbeat
  hal::ThrustersConfig thrusters;  // count = the allocation's thruster count unless given
  hal::ImuConfig imu;
  hal::DepthConfig depth;
  hal::CollisionConfig collision;
  // The collision node reports volts; the controller's threshold is in ADC counts.
  double collision_counts_per_volt = 1023.0 / 3.3;  // a 10-bit ADC on 3.3 V
};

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

struct ThreadsSection {
  service::ThreadPolicy vision{"vision"};
  // Every helper thread's (vision.helper_threads).
  service::ThreadPolicy vision_helper{"vision_helper"};
  service::ThreadPolicy tracker{"tracker"};
  service::ThreadPolicy control{"control"};
  service::ThreadPolicy can{"can"};
  service::ThreadPolicy telemetry{"telemetry"};
  bool lock_memory = true;  // mlockall at start-up
  // true: refuse to start when a thread policy or mlockall cannot be applied; false: log
  // what could not be done and carry on (a desktop, unprivileged).
  bool require_rt = false;
};

struct TelemetrySection {
  std::string path;      // CSV (absolute once loaded; strftime patterns allowed); empty: none
  double rate_hz = 0.0;  // rows per second; the controller's rate (1 / period_s) when absent
};

struct SimSection {
  std::string vehicle_path;  // sim/config/starbug.yaml style (absolute once loaded)
  std::string world_path;    // a scenario (sim/config/tank.yaml style)
  // Both files, loaded and checked together (sim::io::loadSimConfig's rules) with hal: sim;
  // with hal: linux the section's keys are checked but its files are not read.
  std::optional<sim::SimConfig> config;
  std::uint64_t seed = 1;
  bool realtime = true;     // paced against the wall clock; false: lock-step, as fast as it goes
  double duration_s = 0.0;  // simulated time to run; 0: until stopped
};

struct ServiceConfig {
  std::string path;  // the file this came from
  HalKind hal = HalKind::kSim;
  CameraSection camera;
  // The target file (absolute); empty: TargetGeometry::defaultA3() ("target: default"), or,
  // with hal: sim and no `target` key, the simulated world's target.
  std::string target_path;
  TargetGeometry target = TargetGeometry::defaultA3();
  VisionSection vision;
  CanSection can;
  GpioSection gpio;
  ThreadsSection threads;
  tracking::TrackerConfig tracker;
  control::ControllerConfig controller;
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
