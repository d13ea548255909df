// TrackEstimate: what the tracker reports each step (pose, covariance, confidence, ROI hints).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "target/target.hpp"

namespace ssl::tracking {

enum class TrackStatus : std::uint8_t {
  kNoTarget,   // never initialised (or reset): the pose fields are meaningless
  kTentative,  // drawn from a frame's landmarks, not yet confirmed by later frames
  kTracking,   // confirmed, last support less than loss_timeout_s ago
  kLost,       // was tracking, no support for loss_timeout_s: back to search
};

const char* toString(TrackStatus status);

// Where the detector should look for one pattern in the next frame.
struct RoiHint {
  PatternRole role = PatternRole::kLarge;
  // False when the pattern is predicted behind the camera, outside the camera model's field
  // of view, or its centre outside the image (then the other fields are not meaningful).
  bool in_image = false;
  // Predicted centre, full-frame pixels (OpenCV convention: (0, 0) is the centre of the
  // top-left pixel), the weighted mean over the particles that project.
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  // 1-sigma spread of the predicted centre over the particles (px, RMS of both axes): an
  // ROI of half-size max(50, 3 sigma + radius) holds the pattern with high probability.
  double sigma_px = 0.0;
  // Predicted apparent outer radius (px): fx * radius_m / depth of the centre.
  double radius_px = 0.0;
};

struct TrackEstimate {
  TrackStatus status = TrackStatus::kNoTarget;
  // Time of the last update() (frame time, ns); predictions after it are included.
  std::int64_t t_ns = 0;
  // Target pose in the vehicle frame (x forward, y right, z down):
  //   X_vehicle = R(q_vehicle_target) X_target + t_vehicle_target_m,
  // t_vehicle_target_m being the target origin, the centroid of the three pattern centres.
  // Rotation: Markley's weighted quaternion average; position: the weighted mean.
  Eigen::Quaterniond q_vehicle_target = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_vehicle_target_m = Eigen::Vector3d::Zero();
  // Weighted covariance over the particles of (position (m), rotation error (rad)), the
  // rotation error being the rotation vector of q_mean^-1 q_particle (target frame, on the
  // right): rows/cols 0-2 position, 3-5 rotation.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  // Range to the target origin (m), |t_vehicle_target_m|.
  double range_m = 0.0;
  // In [0, 1]: 0 without a target; else max(0, 1 - time_since_support_s / loss_timeout_s)
  // times exp(-1/2 (sigma / (confidence_relative_sigma * range))^2), sigma the RMS of the
  // position standard deviations. 1 means supported just now and tightly converged. A
  // kTentative track's value is further scaled by (supported updates + 1) /
  // (confirm_updates + 1); kLost gives 0.
  double confidence = 0.0;
  // Patterns (0-3) that a landmark of the last update supports: more than half of the
  // posterior particle mass explains a landmark with the pattern (its probability of having
  // been detected, given the particle, summed over the associations), and so did at least
  // 10% of the predicted mass (the weights before that update), so that a landmark that only
  // stray particles explain (clutter met by a spreading cloud) does not count.
  int num_supported = 0;
  // Time since an update last had num_supported >= 1 (s); 0 without a target.
  double time_since_support_s = 0.0;
  // Effective sample size after the last update, over the particle count, in (0, 1].
  double ess_fraction = 0.0;
  // One per pattern, in the order of TargetGeometry::patterns.
  std::array<RoiHint, 3> roi{};
};

}  // namespace ssl::tracking
