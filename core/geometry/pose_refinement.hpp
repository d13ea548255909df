// Maximum-likelihood refinement of a target pose from the centres and outlines of its patterns.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>

#include "geometry/camera_model.hpp"
#include "target/landmark.hpp"

namespace ssl::geometry {

// One pattern as the refinement sees it: where it is on the target and the landmark seen.
struct PatternObservation {
  Eigen::Vector3d centre_target = Eigen::Vector3d::Zero();  // target plane, z = 0 (m)
  double radius_m = 0.0;
  Landmark landmark;  // centre (px), outline (radius_px, minor_px, axis_angle_rad)
};

// Measurement noise the residuals are whitened with. The ratio is what matters for the
// estimate; the values set the covariance. Centres: the detector's error grows with tilt
// (RMS 0.05 px head-on, up to 0.9 px at 60 degrees: architecture.md), 0.5 px covers it.
// Outlines: the 16-ray ellipse fit's axes are good to a few percent, with a bias at high
// tilt. 0.05 was the best of 0.025, 0.05, 0.1, 0.2 on the rendered 1-3 m, 0-60 degree set
// (landmark_pose_test: 82.1% within 2% / 3 degrees, worst range 2.39%; 0.025: 82.1% and
// 3.08%; 0.1: 78.6% and 2.16%).
struct RefinementNoise {
  double centre_px = 0.5;
  double outline_rel = 0.05;
};

struct RefinementResult {
  bool ok = false;
  int iterations = 0;
  double chi2 = 0.0;  // sum of squared whitened residuals at the solution
  // Covariance of the pose error (rotation vector in the camera frame, rad; then translation,
  // m): (J^T J)^-1 of the whitened residuals. Large along directions the data do not fix.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

// Levenberg-Marquardt on the pose X_cam = R X_target + t from a starting pose (a P3P root):
// minimises the centres' reprojection error and the outlines' difference (axes matrices, see
// outline_ellipse.hpp), 5 residuals per pattern (3 where no minor axis was measured). Three
// centres alone fix the pose exactly (P3P) and leave nothing to average, and near head-on
// they fix the tilt badly (the P3P roots merge); the outlines add the depths (sizes) and the
// tilt direction (shapes). Updates R and t in place only when the cost decreased.
// No allocation (fixed-size Eigen), no exceptions.
RefinementResult refinePose(const CameraModel& camera,
                            const std::array<PatternObservation, 3>& patterns, Eigen::Matrix3d& R,
                            Eigen::Vector3d& t, const RefinementNoise& noise = {});
// The same on two or three patterns (not ok for another count). Two patterns with their
// outlines give 10 residuals for the 6 unknowns: the outlines fix each pattern's depth and
// plane, the two centres the rotation about the plane's normal (landmark_pose's case 2).
RefinementResult refinePose(const CameraModel& camera, std::span<const PatternObservation> patterns,
                            Eigen::Matrix3d& R, Eigen::Vector3d& t,
                            const RefinementNoise& noise = {});

}  // namespace ssl::geometry
