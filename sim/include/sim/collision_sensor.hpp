// The frontal collision sensor: a sprung bumper on the nose, its ADC reading and its contact.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>

#include "sim/random.hpp"
#include "sim/sensor_samples.hpp"
#include "sim/vehicle_model.hpp"

namespace ssl::sim {

// The bumper protrudes `travel_m` ahead of the nose. The ADC reads `baseline_adc` (plus
// noise) while nothing touches it and rises linearly with its compression to `full_scale_adc`
// when the nose itself reaches the board: with the defaults (20 + 1003 c / 0.03) it crosses
// the controller's threshold of 300 at 2.2 cm.
struct CollisionParams {
  double rate_hz = 50.0;
  double baseline_adc = 20.0;
  double noise_adc = 4.0;  // 1 sigma
  double full_scale_adc = 1023.0;
  double travel_m = 0.03;
  // Mechanics: the bumper's spring (N/m of compression) and, once the nose is at the board,
  // the hull's contact stiffness (N/m of penetration) and the damping of the approach speed
  // (N s/m, only while compressed; contact never pulls).
  double bumper_stiffness_n_m = 30.0;
  double hull_stiffness_n_m = 3000.0;
  double contact_damping_n_s_m = 150.0;
  // The board the target is printed on extends this far beyond the sheet on each side.
  double board_margin_m = 0.05;
};

std::optional<std::string> validateCollision(const CollisionParams& params);

// The nose against the target board (a rectangle in the target's z = 0 plane, printed face
// seen from z < 0).
struct NoseContact {
  // Distance of the nose in front of the board's face (m; < 0 once through the face), valid
  // when `over_board`: the nose is over the board's rectangle and less than 0.2 m behind it.
  double distance_m = 0.0;
  bool over_board = false;
  double compression_m = 0.0;               // bumper compression, [0, travel]
  Vector6d wrench_body = Vector6d::Zero();  // on the vehicle: force, moment about the CG
};

// The board's extent in the target frame: x in [x0, x1], y in [y0, y1].
struct BoardExtent {
  double x0_m = 0.0, x1_m = 0.0, y0_m = 0.0, y1_m = 0.0;
};

NoseContact noseContact(const VehicleState& state, const Eigen::Vector3d& nose_body_m,
                        const Eigen::Isometry3d& T_world_target, const BoardExtent& board,
                        const CollisionParams& params);

class CollisionSensor {
 public:
  CollisionSensor() = default;
  CollisionSensor(const CollisionParams& params, std::uint64_t seed);

  CollisionSample sample(std::int64_t t_ns, double compression_m);
  [[nodiscard]] const CollisionParams& params() const { return params_; }

 private:
  CollisionParams params_;
  Rng rng_{1};
};

}  // namespace ssl::sim
