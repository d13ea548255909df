// MotionDelta: the vehicle's own motion between two filter steps, with its uncertainty.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ssl::tracking {

// How the vehicle moved from the previous step (frame "prev") to this one (frame "curr").
// Both are vehicle frames: x forward, y right, z down (the NED body frame of ArduSub and
// Fossen). The pose of the current vehicle frame in the previous one is
//   X_prev = R(q_prev_curr) X_curr + t_prev_curr_m,
// so a point fixed in the water (the target) moves, in vehicle coordinates, as
//   X_curr = R(q_prev_curr)^T (X_prev - t_prev_curr_m).
// Typical sources: q_prev_curr = q_world_prev^-1 q_world_curr from the IMU's attitude (or the
// integrated gyro); t_prev_curr_m from the depth change (world z rotated into the previous
// frame) and the commanded or estimated horizontal velocity times dt_s.
struct MotionDelta {
  double dt_s = 0.0;  // time between the two steps, >= 0
  Eigen::Quaterniond q_prev_curr = Eigen::Quaterniond::Identity();  // attitude change
  Eigen::Vector3d t_prev_curr_m = Eigen::Vector3d::Zero();          // translation, previous frame
  // 1-sigma of the attitude change's error, per axis, as a small rotation (rad). Applied on
  // the right: R_true = R(q_prev_curr) Exp(n), n ~ N(0, sigma^2 I).
  double rotation_sigma_rad = 0.0;
  // 1-sigma of t_prev_curr_m's error along each axis of the previous frame (m).
  Eigen::Vector3d translation_sigma_m = Eigen::Vector3d::Zero();
};

}  // namespace ssl::tracking
