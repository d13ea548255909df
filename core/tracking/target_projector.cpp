// TargetProjector: pattern centres through the extrinsics and the camera model, detectability.
#include "tracking/target_projector.hpp"

#include <algorithm>
#include <cmath>

namespace ssl::tracking {

Result<TargetProjector> TargetProjector::create(const geometry::CameraModel& camera,
                                                const TargetGeometry& target,
                                                const Eigen::Isometry3d& T_vehicle_cam,
                                                const TrackerConfig& config) {
  if (const auto bad = validateTarget(target)) return Error{"target: " + *bad};
  const Eigen::Matrix3d R = T_vehicle_cam.linear();
  const Eigen::Vector3d t = T_vehicle_cam.translation();
  if (!R.allFinite() || !t.allFinite()) {
    return Error{"T_vehicle_cam: not finite"};
  }
  // A rotation: orthonormal and right-handed (a mirrored camera axis is a classic mistake).
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > 1e-6 || R.determinant() < 0.0) {
    return Error{"T_vehicle_cam: rotation is not a proper rotation (|R^T R - I| = " +
                 std::to_string(orthogonality) + ", det = " + std::to_string(R.determinant()) +
                 ")"};
  }
  TargetProjector p(camera);
  // validateTarget guarantees exactly three patterns.
  for (std::size_t i = 0; i < 3; ++i) {
    const Pattern& pat = target.patterns[i];
    p.target_.centre_target_m[i] = Eigen::Vector3d(pat.centre_m.x(), pat.centre_m.y(), 0.0);
    p.target_.radius_m[i] = pat.radius_m;
    p.target_.role[i] = pat.role;
  }
  p.T_vehicle_cam_ = T_vehicle_cam;
  p.R_cam_vehicle_ = R.transpose();
  p.t_cam_vehicle_ = -(R.transpose() * t);
  const geometry::CameraIntrinsics& in = camera.intrinsics();
  p.fx_ = in.fx;
  p.u_min_ = config.edge_margin_px;
  p.v_min_ = config.edge_margin_px;
  p.u_max_ = in.width - 1.0 - config.edge_margin_px;
  p.v_max_ = in.height - 1.0 - config.edge_margin_px;
  p.cos_max_view_ = std::cos(config.max_view_angle_rad);
  p.detection_probability_ = config.detection_probability;
  p.min_radius_px_ = config.min_detectable_radius_px;
  p.marginal_ = config.marginal_detectability;
  p.outlines_ = config.outline_sigma > 0.0;
  return p;
}

bool TargetProjector::outlineShape(const Eigen::Matrix3d& R_cam_target,
                                   const Eigen::Vector3d& p_cam, const Eigen::Vector2d& centre_px,
                                   Eigen::Matrix2d& shape) const noexcept {
  // J: the image of the sheet's unit x and y at the centre (2 x 2), so the outline is
  // {J u : |u| = 1}. Pinhole: the projection's derivative, exact; with distortion, the
  // difference of two more projections (distortion stretches the outline too).
  Eigen::Matrix2d J;
  if (camera_.model() == geometry::DistortionModel::kNone) {
    const double iz = 1.0 / p_cam.z();
    const geometry::CameraIntrinsics& in = camera_.intrinsics();
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d d = R_cam_target.col(k);
      J(0, k) = in.fx * iz * (d.x() - p_cam.x() * iz * d.z());
      J(1, k) = in.fy * iz * (d.y() - p_cam.y() * iz * d.z());
    }
  } else {
    const double h = 1e-3 * p_cam.norm();
    for (int k = 0; k < 2; ++k) {
      const auto q = camera_.project(p_cam + h * R_cam_target.col(k));
      if (!q) return false;
      J.col(k) = (*q - centre_px) / h;
    }
  }
  // The axes matrix is sqrt(J J^T) (closed form for 2 x 2: (A + sqrt(det) I) / sqrt(tr + 2
  // sqrt(det))); over its larger eigenvalue, the major axis.
  const Eigen::Matrix2d A = J * J.transpose();
  const double det = std::max(0.0, A.determinant());
  const double sd = std::sqrt(det);
  const double denom = std::sqrt(A.trace() + 2.0 * sd);
  if (!(denom > 0.0)) return false;
  const Eigen::Matrix2d S = (A + sd * Eigen::Matrix2d::Identity()) / denom;
  const double half_tr = 0.5 * S.trace();
  const double major = half_tr + std::sqrt(std::max(0.0, half_tr * half_tr - S.determinant()));
  if (!(major > 0.0)) return false;
  shape = S / major;
  return shape.allFinite();
}

void TargetProjector::project(const Eigen::Quaterniond& q_vehicle_target,
                              const Eigen::Vector3d& t_vehicle_target_m,
                              ProjectedTarget& out) const noexcept {
  const Eigen::Matrix3d R_cam_target = R_cam_vehicle_ * q_vehicle_target.toRotationMatrix();
  const Eigen::Vector3d t_cam_target = R_cam_vehicle_ * t_vehicle_target_m + t_cam_vehicle_;
  // The printed face is seen when the target's +z (into the sheet) points away from the
  // camera: cos(view angle) = z_target . (pattern direction).
  const Eigen::Vector3d z_target_cam = R_cam_target.col(2);
  for (std::size_t i = 0; i < 3; ++i) {
    ProjectedPattern& o = out[i];
    const Eigen::Vector3d p_cam = R_cam_target * target_.centre_target_m[i] + t_cam_target;
    o.depth_m = p_cam.z();
    o.role = target_.role[i];
    o.projects = false;
    o.detect_probability = 0.0;
    const auto px = p_cam.z() > 0.0 ? camera_.project(p_cam) : std::nullopt;
    if (!px) continue;
    o.projects = true;
    o.centre_px = *px;
    o.radius_px = fx_ * target_.radius_m[i] / p_cam.z();
    o.log_radius = std::log(o.radius_px);
    o.has_shape = outlines_ && outlineShape(R_cam_target, p_cam, o.centre_px, o.shape);
    const bool in_image = o.centre_px.x() >= u_min_ && o.centre_px.x() <= u_max_ &&
                          o.centre_px.y() >= v_min_ && o.centre_px.y() <= v_max_;
    const double cos_view = z_target_cam.dot(p_cam) / p_cam.norm();
    if (!in_image || !(cos_view > 0.0)) continue;  // off the image, or seen from behind
    // Beyond the limits (too small, too oblique) detection is marginal, not impossible: see
    // TrackerConfig::marginal_detectability.
    double ramp = std::clamp(2.0 * (o.radius_px / min_radius_px_ - 1.0), 0.0, 1.0);
    if (cos_view < cos_max_view_) ramp = 0.0;
    o.detect_probability = detection_probability_ * (marginal_ + (1.0 - marginal_) * ramp);
  }
}

}  // namespace ssl::tracking
