// TargetProjector: where a target pose (vehicle frame) puts the three patterns in the image.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "base/result.hpp"
#include "geometry/camera_model.hpp"
#include "target/target.hpp"
#include "tracking/tracker_config.hpp"

namespace ssl::tracking {

// One pattern as a particle predicts it.
struct ProjectedPattern {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // full-frame pixel
  double radius_px = 0.0;   // fx * radius_m / depth (camera z) of the centre
  double log_radius = 0.0;  // log(radius_px), when projects
  // The outline's axes matrix over its major axis (the circle's image under the projection
  // linearised at the centre), when projects and the tracker uses outlines.
  Eigen::Matrix2d shape = Eigen::Matrix2d::Identity();
  bool has_shape = false;
  double depth_m = 0.0;  // camera z of the centre
  PatternRole role = PatternRole::kLarge;
  bool projects = false;  // in front and inside the camera model's field of view
  // Probability that the detector reports it: 0 when its centre is off the image (edge
  // margin) or its back faces the camera; else detection_probability, times
  // marginal_detectability when it is seen beyond max_view_angle_rad or smaller than
  // min_detectable_radius_px, ramping up to 1 at 1.5 times that radius.
  double detect_probability = 0.0;
};

using ProjectedTarget = std::array<ProjectedPattern, 3>;

// The target's patterns, fixed-size, in TargetGeometry order.
struct TargetModel {
  std::array<Eigen::Vector3d, 3> centre_target_m{};  // z = 0
  std::array<double, 3> radius_m{};
  std::array<PatternRole, 3> role{};
};

// Holds the camera, the extrinsics and the target; project() allocates nothing.
//
// Frames. Vehicle: x forward, y right, z down. Camera: OpenCV, x right, y down, z forward
// (so a forward-looking camera has R_vehicle_cam = [[0,0,1],[1,0,0],[0,1,0]]). Target: x
// right, y down on the sheet, z into the sheet, origin at the centroid of the pattern centres.
// T_vehicle_cam maps camera coordinates to vehicle ones: X_vehicle = T_vehicle_cam X_cam.
class TargetProjector {
 public:
  // Errors: invalid target (validateTarget's message), non-finite or non-rigid extrinsics.
  static Result<TargetProjector> create(const geometry::CameraModel& camera,
                                        const TargetGeometry& target,
                                        const Eigen::Isometry3d& T_vehicle_cam,
                                        const TrackerConfig& config);

  // The patterns of the target at (q_vehicle_target, t_vehicle_target_m).
  void project(const Eigen::Quaterniond& q_vehicle_target,
               const Eigen::Vector3d& t_vehicle_target_m, ProjectedTarget& out) const noexcept;

  [[nodiscard]] const geometry::CameraModel& camera() const noexcept { return camera_; }
  [[nodiscard]] const TargetModel& target() const noexcept { return target_; }
  [[nodiscard]] const Eigen::Matrix3d& R_cam_vehicle() const noexcept { return R_cam_vehicle_; }
  [[nodiscard]] const Eigen::Vector3d& t_cam_vehicle() const noexcept { return t_cam_vehicle_; }
  [[nodiscard]] const Eigen::Isometry3d& T_vehicle_cam() const noexcept { return T_vehicle_cam_; }

 private:
  explicit TargetProjector(const geometry::CameraModel& camera) : camera_(camera) {}

  // The outline's shape (axes over major) of a pattern centred at p_cam (camera frame) on a
  // sheet of orientation R_cam_target; false when it cannot be computed.
  bool outlineShape(const Eigen::Matrix3d& R_cam_target, const Eigen::Vector3d& p_cam,
                    const Eigen::Vector2d& centre_px, Eigen::Matrix2d& shape) const noexcept;

  geometry::CameraModel camera_;
  TargetModel target_{};
  Eigen::Isometry3d T_vehicle_cam_ = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R_cam_vehicle_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_cam_vehicle_ = Eigen::Vector3d::Zero();
  double fx_ = 0.0;
  double u_min_ = 0.0, u_max_ = 0.0, v_min_ = 0.0, v_max_ = 0.0;  // centre bounds (px)
  double cos_max_view_ = 0.0;
  double detection_probability_ = 0.0;
  double min_radius_px_ = 0.0;
  double marginal_ = 0.0;
  bool outlines_ = false;  // compute ProjectedPattern::shape
};

}  // namespace ssl::tracking
