// The outline ellipse of a circular pattern: predicted from a pose, compared with a measured one.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "geometry/camera_model.hpp"
#include "target/landmark.hpp"

namespace ssl::geometry {

// A pattern's outline in the image as the symmetric "axes" matrix V diag(major, minor) V^T
// (V: the axis directions). Unlike (major, minor, angle) it is continuous through the circle
// case, where the direction is undefined, so differences of it make a smooth residual.
struct OutlineEllipse {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  Eigen::Matrix2d axes = Eigen::Matrix2d::Zero();
  double major_px = 0.0;
};

// The predicted outline of a circle of radius_m centred at centre_target (target plane z = 0)
// for the pose X_cam = R X_target + t: the centre's projection and the image of the circle
// under the projection linearised at the centre (the second-order terms are ~(R / depth)^2
// relative: < 1e-3 for a pattern spanning under 2 degrees). Works through any CameraModel,
// distortion included. nullopt if the centre is behind the camera or outside the model.
std::optional<OutlineEllipse> predictOutline(const CameraModel& camera, const Eigen::Matrix3d& R,
                                             const Eigen::Vector3d& t,
                                             const Eigen::Vector3d& centre_target, double radius_m);

// The axes matrix of a landmark's measured outline (major = radius_px). Requires minor_px > 0.
Eigen::Matrix2d measuredAxes(const Landmark& l);

// Relative difference between a landmark's measured outline and a predicted one: the
// Frobenius distance of their axes matrices over sqrt(2) predicted major, i.e. the relative
// radius error for two circles. Landmarks without a measured minor axis compare radii only.
double outlineError(const Landmark& l, const OutlineEllipse& predicted);

}  // namespace ssl::geometry
