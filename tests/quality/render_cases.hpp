// Shared helpers of the detection tests: render a target at a pose and score the detections.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <string>

#include "render/target_renderer.hpp"
#include "ssl/detector.hpp"
#include "ssl/target.hpp"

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
};

// The image of a circle of `radius_m` centred at `centre_target` (target plane z = 0):
// a conic fitted to projected points (exact for exact points), as semi-axes and angle.
inline void outlineEllipse(const render::PinholeIntrinsics& cam, const Eigen::Isometry3d& T,
                           const Eigen::Vector2d& centre_target, double radius_m, Truth& out) {
  constexpr int kN = 72;
  Eigen::Matrix<double, kN, 2> pts;
  for (int i = 0; i < kN; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / kN;
    const Eigen::Vector3d c = T * Eigen::Vector3d(centre_target.x() + radius_m * std::cos(a),
                                                  centre_target.y() + radius_m * std::sin(a), 0.0);
    pts(i, 0) = cam.fx * c.x() / c.z() + cam.cx;
    pts(i, 1) = cam.fy * c.y() / c.z() + cam.cy;
  }
  // Centred and scaled to ~1 for conditioning.
  const Eigen::RowVector2d mean = pts.colwise().mean();
  const double scale = (pts.rowwise() - mean).cwiseAbs().maxCoeff();
  Eigen::Matrix<double, kN, 6> D;
  for (int i = 0; i < kN; ++i) {
    const double x = (pts(i, 0) - mean(0)) / scale;
    const double y = (pts(i, 1) - mean(1)) / scale;
    D.row(i) << x * x, x * y, y * y, x, y, 1.0;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(D, Eigen::ComputeFullV);
  const Eigen::VectorXd k = svd.matrixV().col(5);
  Eigen::Matrix2d Q;
  Q << k(0), 0.5 * k(1), 0.5 * k(1), k(2);
  const Eigen::Vector2d c0 = Q.ldlt().solve(Eigen::Vector2d(-0.5 * k(3), -0.5 * k(4)));
  const double f0 = c0.dot(Q * c0) + k(3) * c0.x() + k(4) * c0.y() + k(5);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(Q);
  // Eigenvalues ascending: the smaller (in magnitude, same sign as -f0) is the major axis.
  const double l0 = eig.eigenvalues()(0);
  const double l1 = eig.eigenvalues()(1);
  const double a0 = std::sqrt(-f0 / l0) * scale;
  const double a1 = std::sqrt(-f0 / l1) * scale;
  const bool first_major = a0 >= a1;
  out.major_px = first_major ? a0 : a1;
  out.minor_px = first_major ? a1 : a0;
  const Eigen::Vector2d dir = eig.eigenvectors().col(first_major ? 0 : 1);
  double angle = std::atan2(dir.y(), dir.x());
  if (angle < 0.0) angle += 3.14159265358979323846;
  if (angle >= 3.14159265358979323846) angle -= 3.14159265358979323846;
  out.axis_angle_rad = angle;
}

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
