// The pose of one circle from its image ellipse: 3-D centre and plane normal, two-fold.
#pragma once

#include <Eigen/Core>
#include <array>

#include "base/result.hpp"
#include "geometry/camera_model.hpp"
#include "target/landmark.hpp"

namespace ssl::geometry {

// One solution. The normal is the target's +z: it points away from the camera, into the
// sheet (normal_cam . centre_cam > 0), as landmark_pose.hpp's face check expects.
struct CirclePose {
  Eigen::Vector3d centre_cam = Eigen::Vector3d::Zero();  // the circle's centre (m)
  Eigen::Vector3d normal_cam = Eigen::Vector3d::UnitZ();
};

// The image of a circle fixes its centre and its plane up to a reflection about the line of
// sight (the cone through the ellipse has two families of circular sections), as WhyCon's
// circular markers use: `count` is 2, or 1 when the two coincide (the circle seen within
// kSameNormalRad of head-on, where the tilt direction is undefined and so is the ambiguity).
struct CirclePoses {
  std::array<CirclePose, 2> solutions{};
  int count = 0;
};

inline constexpr double kSameNormalRad = 1e-3;

// From a landmark's measured outline (centre, major radius_px, minor_px, axis_angle_rad) and
// the printed circle's radius. Method: 12 points of the pixel ellipse are unprojected through
// the camera model (distortion included), a conic is fitted to them in a frame centred on the
// ellipse centre's ray and scaled to the ellipse (so the fit is conditioned alike for a 5 px
// and a 300 px outline), lifted to the cone r^T Q r = 0, and Q's eigen-decomposition gives
// the two circular sections (Q ~ diag(l1, l2, l3), l1 >= l2 > 0 > l3: the planes
// sqrt(l1 - l2) x = +-sqrt(l2 - l3) z cut the cone in circles); each is scaled to radius_m.
// The centre is the circle's, not the ray of the ellipse's centre: the perspective bias of
// the ellipse centre (up to ~1 px at 60 deg tilt and 1 m for the large pattern) is removed.
// Errors: no measured minor axis, a ray outside the camera model, a degenerate cone.
// No allocation (fixed-size Eigen), no exceptions.
Status circlePoses(const CameraModel& camera, const Landmark& landmark, double radius_m,
                   CirclePoses& out);

}  // namespace ssl::geometry
