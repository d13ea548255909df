// Loading the homing controller's configuration (gains, limits, thrusters, failsafes) from YAML.
#pragma once

#include <string>

#include "base/result.hpp"
#include "control/controller_config.hpp"

namespace ssl::config {

// Parses a controller configuration and runs ControllerConfig::validate(). Errors name the
// file, the line and the field: "controller.yaml:12: search.depths_m[2]: must be within ...".
// Every key is optional (the ControllerConfig default stays) except `allocation`; unknown
// keys are refused. The format (data/config/controller-example.yaml has every key):
//
//   period_s: 0.05
//   target: {min_confidence: 0.5, max_age_s: 0.5}
//   search: {yaw_rate_rad_s: 0.2, depths_m: [1.0, 2.0], depth_step: full_turn}  # or timer
//   align: {tolerance_rad: 0.087, dwell_s: 1.0}
//   home: {standoff_m: 2.0}          # 0: dock
//   docked: {collision_threshold_adc: 300, action: hold}   # stop | hold | back_off
//   yaw_pid: {kp: 8, ki: 1.5, kd: 6, output_min: -10, output_max: 10, anti_windup: clamp}
//   allocation:
//     thrusters:        # one entry per thruster (1..8), either its geometry...
//       - {position_m: [0.3, 0.2, 0.0], direction: [0.707, -0.707, 0], max_thrust_n: 25}
//       # ...or its wrench at command +1: {wrench: [X, Y, Z, K, M, N]}
//     weights: [1, 1, 1, 1, 1, 1]
//     axis_priority: {surge: 2, sway: 2, heave: 1, roll: 0, pitch: 0, yaw: 0}
//   failsafe: {imu_timeout_s: 0.5, sensor_silent_action: stop}   # stop | surface
Result<control::ControllerConfig> parseControllerYaml(const std::string& text,
                                                      const std::string& name);
Result<control::ControllerConfig> loadControllerYaml(const std::string& path);

}  // namespace ssl::config
