// Minimal absolute pose from three bearing/point pairs: the Lambda Twist P3P solver.
#pragma once

#include <Eigen/Core>
#include <array>

namespace ssl::geometry {

// One candidate camera pose. A world point X_world maps into the camera frame as
//   X_cam = R_cam_world * X_world + t_cam_world
// (R_cam_world is a proper rotation, t_cam_world in the same length unit as the world points).
struct P3PSolution {
  Eigen::Matrix3d R_cam_world;
  Eigen::Vector3d t_cam_world;
};

// Solves the perspective-three-point problem with Lambda Twist (Persson & Nordberg, ECCV 2018).
//
// Inputs: bearings_cam[i] is the unit direction, in the camera frame, from the camera centre
// towards points_world[i] (non-unit inputs are normalised). Every returned solution satisfies
//   bearings_cam[i] * lambda_i == R_cam_world * points_world[i] + t_cam_world, lambda_i > 0,
// i.e. the points lie in front of the camera along their bearings (no other cheirality test).
//
// Output: writes up to four solutions to out[0..n) and returns n in 0..4; entries past n are
// left untouched. Only real, finite, positive-depth solutions are returned, and solutions whose
// depths agree to ~1e-9 (relative) are reported once. The order carries no meaning: with exact
// data the true pose is one of them; picking it needs a fourth point or a prior.
//
// Degenerate and ill-conditioned inputs:
//  - collinear (or coincident) world points: the pose is not determined; returns 0.
//  - two identical bearings: the depth equations degenerate; returns 0 or few solutions.
//  - camera centre on or near the "danger cylinder" (the cylinder through the three points
//    whose axis is normal to their plane): two solutions merge, the problem's Jacobian becomes
//    singular and accuracy drops in proportion; solutions there may be missed or duplicated.
//  - very small angles between bearings (far-away, small triangles) lose accuracy as well.
//
// Cost: no allocation, no exceptions, fixed-size Eigen only; well under a microsecond.
int solveP3P(const std::array<Eigen::Vector3d, 3>& bearings_cam,
             const std::array<Eigen::Vector3d, 3>& points_world, std::array<P3PSolution, 4>& out);

}  // namespace ssl::geometry
