// Target pose (or bearing and range) in the camera frame from the landmarks of one frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "base/result.hpp"
#include "geometry/camera_model.hpp"
#include "geometry/circle_pose.hpp"
#include "geometry/pose_refinement.hpp"
#include "target/landmark.hpp"
#include "target/target.hpp"

namespace ssl::geometry {

// One full-pose hypothesis. A target-frame point maps into the camera frame as
//   X_cam = R(q_cam_target) X_target + t_cam_target,
// so t_cam_target is the target origin (the centroid of the pattern centres) in metres.
struct PoseCandidate {
  Eigen::Quaterniond q_cam_target = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_cam_target = Eigen::Vector3d::Zero();
  double reprojection_px = 0.0;  // mean distance, projected vs detected centre (px)
  double radius_error = 0.0;     // mean |measured - predicted| / predicted apparent radius
  // Mean relative difference of the measured outline ellipses from the predicted ones
  // (axes and orientation; the radius error alone where no ellipse was measured).
  double shape_error = 0.0;
  double cost = 0.0;  // reprojection_px + kShapeWeightPx * shape_error
  // Refined by pose_refinement.hpp (all centres and outlines), and the covariance of the
  // pose error there: rotation vector in the camera frame (rad), then translation (m).
  // Identity when not refined.
  bool refined = false;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

struct PoseOptions {
  // Refine every P3P root by Levenberg-Marquardt on the centres and outlines (~10 us per
  // candidate); off gives the raw P3P roots, for comparison.
  bool refine = true;
  RefinementNoise noise{};
};

struct PoseEstimate {
  // How many landmarks the estimate rests on: 0 none, 1 range from one radius, 2 range from
  // two radii and their separation, 3 full pose (candidates) from P3P.
  int landmark_case = 0;
  // Unit bearing in the camera frame and range (m) to the target: to the target origin of the
  // best candidate in case 3; to the observed pattern (case 1) or the mean of the two
  // observed patterns (case 2) otherwise, which is within the target's size of the origin.
  Eigen::Vector3d bearing_cam = Eigen::Vector3d::Zero();
  double range_m = 0.0;
  double range_sigma_m = 0.0;  // 1-sigma of range_m
  // Full-pose candidates, best (lowest cost) first. Case 3: the physically plausible P3P
  // solutions (both assignments of the two small patterns, every root). Case 2, when both
  // landmarks have a measured outline: poses from the two patterns' circle poses (both
  // assignments of the pattern seen, both sections of each circle), refined on the two
  // centres and outlines; the third pattern's absence leaves the mirror ambiguity to the
  // ranking and to later frames, as P3P's does. The range and bearing fields stay those of
  // the radii and separation in case 2 (they need no outline).
  std::array<PoseCandidate, 8> candidates{};
  int num_candidates = 0;
  // Case 1, when the landmark's outline was measured: the lone pattern's centre and plane,
  // two-fold (circle_pose.hpp); the rotation about the plane's normal is not observable.
  CirclePoses circle{};
  PatternRole circle_role = PatternRole::kLarge;  // the pattern the circle was taken for
};

// Weight of the outline shape error in the candidate cost (px per unit relative error).
// With exact centres every P3P solution reprojects the three centres perfectly, so the
// reprojection term cannot choose between them; the outlines can: their sizes (fx R / depth)
// measure each pattern's depth, and their shapes the tilt direction (a tilted circle's minor
// axis lies along the tilt), which separates roots that differ in tilt axis but hardly in
// depth. 20 px: a 5% shape error (typical of the detector's outline) weighs as much as a
// 1 px centre error.
inline constexpr double kShapeWeightPx = 20.0;

// Estimates what the landmarks allow (see PoseEstimate::landmark_case):
//  - a large and two small landmarks (the strongest of each role): full pose by P3P on the
//    three centres, the smalls tried in both assignments; solutions are kept only when every
//    centre is in front of the camera and the printed face looks at the camera (the target's
//    +z, into the sheet, points away from it), which rejects the mirrored assignment; falls
//    back to one landmark (the large) when a centre cannot be unprojected or nothing survives;
//  - two landmarks with known roles (large + small or small + small): range from both radii
//    and from their angular separation, fused by inverse variance, and full-pose candidates
//    from their outlines (see PoseEstimate::candidates);
//  - otherwise the strongest landmark with a known role, else the strongest taken as large:
//    range from its angular radius, and its circle pose.
// Writes `out` completely. Errors: a target without a large pattern (or a small one when a
// small landmark is used), or a single landmark whose radius or bearing cannot be measured.
// Allocates nothing on success; no exceptions.
Status estimatePose(const CameraModel& camera, const TargetGeometry& target,
                    const LandmarkList& landmarks, PoseEstimate& out,
                    const PoseOptions& options = {});

}  // namespace ssl::geometry
