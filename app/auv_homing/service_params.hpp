// ServiceParams: everything the homing service is built from, as the configuration file's sections.
#pragma once

#include "config/service_config.hpp"
#include "control/controller_config.hpp"
#include "control/target_identification.hpp"
#include "detect/detector.hpp"
#include "hal/vehicle/kill_switch.hpp"
#include "hal/vehicle/lights.hpp"
#include "node_services.hpp"
#include "target/target.hpp"
#include "tracking/tracker_config.hpp"

namespace ssl::auv_homing {

// Target identification (scenario E): see control/target_identification.hpp.
using IdentificationConfig = control::IdentificationConfig;

// Everything the service is built from. The sections are the configuration file's own types
// (config::ServiceConfig holds them, loadServiceConfig checks them), so the service takes them
// as loaded, with nothing renamed or copied field by field; tests fill them in code.
struct ServiceParams {
  // The service reads camera.model (required: create() refuses a service without one) and
  // camera.T_vehicle_cam (X_vehicle = T_vehicle_cam X_cam); camera.device and
  // camera.calibration_path are the driver's and the loader's.
  config::CameraSection camera;
  TargetGeometry target = TargetGeometry::defaultA3();
  detect::DetectorConfig detector;
  // ROI scheduling (issue 6): a full frame at least every full_frame_every frames and whenever
  // the tracker is not tracking with at least min_confidence_for_roi; otherwise one square ROI
  // per pattern the tracker predicts in the image, of side max(roi_size_px, roi_radius_scale x
  // predicted radius + 4 sigma), clipped to the frame.
  // drop_repeated_frames: a frame bit-identical to the one before (base/image_digest.hpp) is a
  // frozen camera or pipeline, not a new view: it is dropped and counted (frozen_frames), so a
  // frozen camera reads as a silent one and the failsafe acts on it.
  // helper_threads: threads for a full frame's coarse response (HelperPool; runThreads starts
  // them, the lock-step runner does not: it computes the same rows itself). 0: none, the
  // default: a helper needs a core of its own (ssl-bench: a full frame in 0.73 of the time with
  // an idle second core), and on the 2-core desktop, where the simulator takes the other core,
  // service-bench measured no gain in latency.
  config::VisionSection vision;
  IdentificationConfig identification;
  tracking::TrackerConfig tracker;
  control::ControllerConfig controller;
  // Saved live tuning (can.params_file) to apply over `controller`, which stays the
  // configuration's: the tunables' ranges and defaults (node_services.hpp) come from it.
  config::TuningValues tuning;
  // The DroneCAN node and the devices on the bus (can.node, can.thrusters, can.imu, can.depth,
  // can.collision) and can.collision_counts_per_volt: the collision node reports volts
  // (hal/vehicle/collision_sensor.hpp), the controller's threshold is in ADC counts (counts =
  // volts x this; a 10-bit ADC on 3.3 V: 1023 / 3.3). can.bus is the driver's.
  config::CanSection can;
  hal::KillSwitchConfig kill_switch;  // the configuration's gpio.kill_switch.behaviour
  hal::LightsConfig status_led;       // gpio.status_led's blink pattern
  // What GetNodeInfo reports (the build's version, the machine's id): main fills it in.
  NodeIdentity identity;
  // Horizontal motion the tracker assumes between frames when it has no velocity estimate:
  // zero, with this 1-sigma speed (m/s) on each horizontal axis.
  double motion_speed_sigma_m_s = 0.3;
};

// The service's parameters as the configuration gives them. What is not in the file
// (identification, motion_speed_sigma_m_s, the detector but for its kernel arithmetic, which is
// vision.arithmetic) keeps its default.
ServiceParams serviceParamsOf(const config::ServiceConfig& config);

}  // namespace ssl::auv_homing
