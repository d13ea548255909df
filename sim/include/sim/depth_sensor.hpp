// DepthSensor: absolute pressure at the sensor's depth, with noise and resolution.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "sim/random.hpp"
#include "sim/sensor_samples.hpp"
#include "sim/vehicle_model.hpp"
#include "sim/vehicle_params.hpp"

namespace ssl::sim {

// Defaults: a 30-bar piezo-resistive sensor (0.2 mbar resolution) sampled at 20 Hz.
struct DepthParams {
  double rate_hz = 20.0;
  double noise_pa = 30.0;       // white noise, 1 sigma (~3 mm of water)
  double resolution_pa = 20.0;  // readings are multiples of this; 0 for none
  // Where the sensor is, body frame (relative to the CG).
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

std::optional<std::string> validateDepth(const DepthParams& params);

// Pressure = surface pressure + rho g max(depth of the sensor, 0), plus noise, quantised;
// depth_m converts it back with the same rho, g and surface pressure.
class DepthSensor {
 public:
  DepthSensor() = default;
  DepthSensor(const DepthParams& params, const EnvironmentParams& env, std::uint64_t seed);

  DepthSample sample(std::int64_t t_ns, const VehicleState& state);
  [[nodiscard]] const DepthParams& params() const { return params_; }

 private:
  DepthParams params_;
  EnvironmentParams env_;
  Rng rng_{1};
};

}  // namespace ssl::sim
