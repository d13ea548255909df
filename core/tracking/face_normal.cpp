// faceNormalOf: the face normal from the estimate's rotation and its covariance.
#include "tracking/face_normal.hpp"

#include <cmath>
#include <limits>

namespace ssl::tracking {

FaceNormal faceNormalOf(const TrackEstimate& estimate) {
  FaceNormal f;
  const bool has_pose =
      estimate.status == TrackStatus::kTracking || estimate.status == TrackStatus::kTentative;
  const double tilt_var = estimate.covariance(3, 3) + estimate.covariance(4, 4);
  const Eigen::Vector3d n = -(estimate.q_vehicle_target.normalized() * Eigen::Vector3d::UnitZ());
  if (!has_pose || !n.allFinite() || !std::isfinite(tilt_var) || tilt_var < 0.0) {
    f.sigma_rad = std::numeric_limits<double>::infinity();
    return f;
  }
  f.n_vehicle = n;
  f.sigma_rad = std::sqrt(tilt_var);
  return f;
}

}  // namespace ssl::tracking
