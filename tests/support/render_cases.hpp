// Shared helpers of the detection tests: render a target at a pose and score the detections.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <string>

#include "detect/detector.hpp"
#include "render/target_renderer.hpp"
#include "target/target.hpp"

namespace ssl::testing {

struct Truth {
  double u = 0.0;  // projected pattern centre (px)
  double v = 0.0;
  double radius_px = 0.0;  // fx * R / depth of the centre
  PatternRole role = PatternRole::kLarge;
  // The exact outline: the ellipse the circle projects to (conic fitted to 72 projected
  // points of it): semi-axes (px) and the major axis direction (rad in [0, pi)).
  double major_px = 0.0;
  double minor_px = 0.0;
  double axis_angle_rad = 0.0;
  // The outline ellipse's own centre (px), which perspective moves off the projected centre
  // (u, v) towards the nearer side of a tilted circle.
  double ellipse_u = 0.0;
  double ellipse_v = 0.0;
};

// The image of a circle of `radius_m` centred at `centre_target` (target plane z = 0):
// a conic fitted to projected points (exact for exact points), as semi-axes and angle.
// Compiled once in render_cases.cpp: its JacobiSVD took ~40 s to compile in each of the
// seven test files that include this header.
void outlineEllipse(const render::PinholeIntrinsics& cam, const Eigen::Isometry3d& T,
                    const Eigen::Vector2d& centre_target, double radius_m, Truth& out);

inline std::array<Truth, 3> projectPatterns(const TargetGeometry& t,
                                            const render::PinholeIntrinsics& cam,
                                            const Eigen::Isometry3d& T_cam_target) {
  std::array<Truth, 3> out{};
  for (std::size_t i = 0; i < 3 && i < t.patterns.size(); ++i) {
    const Pattern& p = t.patterns[i];
    const Eigen::Vector3d c = T_cam_target * Eigen::Vector3d(p.centre_m.x(), p.centre_m.y(), 0.0);
    out[i] = Truth{cam.fx * c.x() / c.z() + cam.cx, cam.fy * c.y() / c.z() + cam.cy,
                   cam.fx * p.radius_m / c.z(), p.role};
    outlineEllipse(cam, T_cam_target, p.centre_m, p.radius_m, out[i]);
  }
  return out;
}

// The detection nearest to a pattern within `tol_px`, or nullptr.
inline const Landmark* match(const LandmarkList& lm, const Truth& t, double tol_px) {
  const Landmark* best = nullptr;
  double best_d = tol_px;
  for (const Landmark& l : lm) {
    const double d = std::hypot(double{l.x} - t.u, double{l.y} - t.v);
    if (d <= best_d) {
      best_d = d;
      best = &l;
    }
  }
  return best;
}

inline LandmarkRole expectedRole(PatternRole r) {
  return r == PatternRole::kLarge ? LandmarkRole::kLarge : LandmarkRole::kSmall;
}

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace ssl::testing
