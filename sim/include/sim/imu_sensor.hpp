// ImuSensor: attitude, gyro and accelerometer samples from the true state, with noise and bias.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "sim/random.hpp"
#include "sim/sensor_samples.hpp"
#include "sim/vehicle_model.hpp"

namespace ssl::sim {

// Defaults: a MEMS AHRS of the class small AUVs carry.
struct ImuParams {
  double rate_hz = 100.0;
  // White noise on roll and pitch (rad) and on heading (rad).
  double attitude_noise_rad = 0.003;
  double heading_noise_rad = 0.008;
  // Heading offset drawn once per run (rad, sigma): a compass is never exactly calibrated.
  double heading_bias_sigma_rad = 0.02;
  // Gyro: white noise per sample (rad/s), turn-on bias (sigma, rad/s, drawn once per run)
  // and bias random walk (rad/s per sqrt(s)).
  double gyro_noise_rad_s = 0.003;
  double gyro_bias_sigma_rad_s = 0.002;
  double gyro_bias_walk_rad_s_sqrt_s = 1e-4;
  // A known, fixed gyro bias (rad/s, body axes) added to the drawn one: a model-mismatch test's
  // uncalibrated gyro. The attitude solution does not integrate it (the AHRS's own filter is
  // taken as correcting its attitude; what sees it is whatever reads the rates).
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  // Accelerometer: white noise per sample (m/s^2) and turn-on bias (sigma, m/s^2).
  double accel_noise_m_s2 = 0.02;
  double accel_bias_sigma_m_s2 = 0.03;
};

std::optional<std::string> validateImu(const ImuParams& params);

// The IMU sits at the CG (no lever-arm terms). Not thread-safe; allocates nothing.
class ImuSensor {
 public:
  ImuSensor() = default;
  ImuSensor(const ImuParams& params, std::uint64_t seed);

  // The sample at time t_ns for the true `state`, `nu_dot` (body-frame acceleration from
  // VehicleModel::forces) and gravity g. Advances the bias random walk by the time since
  // the previous sample.
  ImuSample sample(std::int64_t t_ns, const VehicleState& state, const Vector6d& nu_dot,
                   double gravity_m_s2);

  [[nodiscard]] const ImuParams& params() const { return params_; }
  [[nodiscard]] const Eigen::Vector3d& gyroBias() const { return gyro_bias_rad_s_; }
  [[nodiscard]] const Eigen::Vector3d& accelBias() const { return accel_bias_m_s2_; }
  [[nodiscard]] double headingBiasRad() const { return heading_bias_rad_; }

 private:
  ImuParams params_;
  Rng rng_{1};
  Eigen::Vector3d gyro_bias_rad_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2_ = Eigen::Vector3d::Zero();
  double heading_bias_rad_ = 0.0;
  std::optional<std::int64_t> last_t_ns_;
};

}  // namespace ssl::sim
