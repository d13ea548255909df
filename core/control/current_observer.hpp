// CurrentObserver: the horizontal water current (level world frame, NED) estimated from where
// a fixed target says the vehicle goes against where the thrust and a nominal model say it
// should go through the water; the vehicle's position relative to the target, dead-reckoned
// when the target is not seen.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "base/result.hpp"

namespace ssl::control {

// The nominal vehicle model and the filter's noise (controller.current in the configuration).
// The model is the horizontal part of Fossen's: in the water-relative body velocity
// (u_r, v_r), M_u u_r' = X + M_v r v_r - (d_u + q_u |u_r|) u_r and
// M_v v_r' = Y - M_u r u_r - (d_v + q_v |v_r|) v_r, driven by the achieved surge and sway
// forces. The defaults are the simulated Starbug's (sim/config/starbug.yaml: mass 26 kg plus
// its added mass, its linear and quadratic damping): a vehicle's own values belong in its
// configuration file.
struct CurrentObserverConfig {
  bool enabled = true;
  double surge_mass_kg = 28.6;            // rigid-body + added mass along x
  double sway_mass_kg = 52.0;             // along y
  double surge_linear_damping = 6.0;      // N per m/s
  double sway_linear_damping = 25.0;      // N per m/s
  double surge_quadratic_damping = 22.0;  // N per (m/s)^2
  double sway_quadratic_damping = 90.0;   // N per (m/s)^2
  // The current as a random walk: its rate of change (m/s per sqrt(s)). Gusts of a few
  // seconds are not followed; the mean of a tidal current is.
  double current_walk_m_s_sqrt_s = 0.01;
  // The model's velocity error (m/s per sqrt(s) on the position): what the nominal model
  // misses (thruster gains, drag), and how fast the dead-reckoned position loses certainty.
  double model_walk_m_s_sqrt_s = 0.05;
  // The tracker's position error, sigma = position_sigma_m + position_sigma_per_m x range.
  double position_sigma_m = 0.05;
  double position_sigma_per_m = 0.03;
  double initial_sigma_m_s = 0.3;  // the current's sigma before any sighting
  double max_current_m_s = 1.0;    // the estimate is bounded to this speed
  // The controller feeds the current forward (LOST, SEARCH) once its sigma is below this.
  double use_below_sigma_m_s = 0.1;

  // The first problem found, naming the field under `prefix` ("current.sway_mass_kg: ...").
  [[nodiscard]] Status validate(const char* prefix) const;
};

// A 4-state Kalman filter: x = (p_n, p_e, c_n, c_e): the vehicle's horizontal position relative
// to the target (world, NED, m) and the current (m/s). predict() runs every control step with
// the heading and the wrench the thrusters produced over it; update() takes each new tracker
// estimate. Without updates the position is dead-reckoned and the current held, their sigmas
// growing. Bad input (NaN, an estimate far from the prediction) is refused; a run of refused
// estimates (the target moved, a different target) re-seats the position, keeping the
// current. No allocation, no exceptions.
class CurrentObserver {
 public:
  CurrentObserver() = default;
  explicit CurrentObserver(const CurrentObserverConfig& config) : config_(config) { reset(); }

  // Forgets everything (no position; the current 0 with initial_sigma_m_s).
  void reset();

  // Advances dt_s with the heading (rad, NED), the yaw rate (rad/s) and the surge and sway
  // forces (N, body) applied over the interval. Non-finite input: the model's velocity held,
  // nothing integrated.
  void predict(double dt_s, double yaw_rad, double yaw_rate_rad_s, double surge_n, double sway_n);

  // A tracker estimate: the target in the level vehicle frame (x forward, y right; m) at heading
  // yaw_rad. Returns false if refused (non-finite, or an outlier).
  bool update(const Eigen::Vector2d& p_level_target_m, double yaw_rad);

  // True once a target has been seen (the position is relative to it).
  [[nodiscard]] bool hasPosition() const { return has_position_; }
  // The current (world NED, m/s) and its sigma (the larger axis' standard deviation).
  [[nodiscard]] Eigen::Vector2d current() const { return x_.tail<2>(); }
  [[nodiscard]] double currentSigma() const;
  // The current if its sigma is below use_below_sigma_m_s and the observer is enabled, else 0:
  // what the controller feeds forward.
  [[nodiscard]] Eigen::Vector2d usableCurrent() const;
  [[nodiscard]] bool currentUsable() const {
    return config_.enabled && has_position_ && currentSigma() < config_.use_below_sigma_m_s;
  }
  // The target from the vehicle (world NED, m): measured, or dead-reckoned since.
  [[nodiscard]] Eigen::Vector2d targetFromVehicle() const { return -x_.head<2>(); }
  // The vehicle's position relative to the target (world NED, m).
  [[nodiscard]] Eigen::Vector2d position() const { return x_.head<2>(); }
  [[nodiscard]] double positionSigma() const;
  // The model's water-relative body velocity (u_r, v_r; m/s).
  [[nodiscard]] Eigen::Vector2d waterVelocity() const { return v_r_; }
  [[nodiscard]] int rejected() const { return rejected_total_; }
  [[nodiscard]] const CurrentObserverConfig& config() const { return config_; }

  // The body force (surge, sway; N) that holds the water-relative body velocity v_r_body
  // against the model's drag in steady state (no acceleration).
  [[nodiscard]] Eigen::Vector2d dragForce(const Eigen::Vector2d& v_r_body_m_s) const;
  // The steady surge speed through the water (m/s) that force surge_n gives.
  [[nodiscard]] double surgeSpeedFor(double surge_n) const;

 private:
  CurrentObserverConfig config_;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
  Eigen::Vector2d v_r_ = Eigen::Vector2d::Zero();
  bool has_position_ = false;
  int rejected_in_row_ = 0;
  int rejected_total_ = 0;
};

}  // namespace ssl::control
