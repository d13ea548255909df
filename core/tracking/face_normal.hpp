// faceNormalOf: the target's printed face as the controller steers by it (its outward normal
// in the vehicle frame and how well the tracker knows it).
#pragma once

#include <Eigen/Core>

#include "tracking/track_estimate.hpp"

namespace ssl::tracking {

struct FaceNormal {
  // Unit, vehicle frame (x forward, y right, z down): from the face towards the side it is
  // printed on, -R(q_vehicle_target) z_target (the target's z points into the sheet). A
  // vehicle squarely in front of the target reads (-1, 0, 0).
  Eigen::Vector3d n_vehicle = Eigen::Vector3d::Zero();
  // 1-sigma spread of its direction over the particles (rad): the RMS of the rotation
  // covariance's tilt block, the rotations about the target's x and y (a rotation about its
  // z, the normal itself, does not move it). Infinite when the estimate has no target.
  double sigma_rad = 0.0;
};

// For estimates with status kTentative or kTracking; others give a zero normal and an
// infinite sigma. Allocates nothing.
FaceNormal faceNormalOf(const TrackEstimate& estimate);

}  // namespace ssl::tracking
