// Predicted and measured outline ellipses of circular patterns.
#include "geometry/outline_ellipse.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

namespace ssl::geometry {

std::optional<OutlineEllipse> predictOutline(const CameraModel& camera, const Eigen::Matrix3d& R,
                                             const Eigen::Vector3d& t,
                                             const Eigen::Vector3d& centre_target,
                                             double radius_m) {
  const Eigen::Vector3d c_cam = R * centre_target + t;
  // Small against the radius so the difference is the derivative, large enough that double
  // rounding does not matter (1e-3 R at R = 1 cm: 1e-5 m at metres of range).
  const double h = 1e-3 * radius_m;
  const Eigen::Vector3d pu = c_cam + h * R.col(0);
  const Eigen::Vector3d pv = c_cam + h * R.col(1);
  if (!(c_cam.z() > 0.0 && pu.z() > 0.0 && pv.z() > 0.0)) return std::nullopt;
  const auto p0 = camera.project(c_cam);
  const auto p1 = camera.project(pu);
  const auto p2 = camera.project(pv);
  if (!p0 || !p1 || !p2) return std::nullopt;
  Eigen::Matrix2d J;
  J.col(0) = (*p1 - *p0) * (radius_m / h);
  J.col(1) = (*p2 - *p0) * (radius_m / h);
  // J maps the unit circle onto the outline; J J^T = V diag(major^2, minor^2) V^T.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(J * J.transpose());
  const Eigen::Vector2d ev = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  OutlineEllipse e;
  e.centre_px = *p0;
  e.axes = eig.eigenvectors() * ev.asDiagonal() * eig.eigenvectors().transpose();
  e.major_px = ev.maxCoeff();
  if (!(e.major_px > 0.0)) return std::nullopt;
  return e;
}

Eigen::Matrix2d measuredAxes(const Landmark& l) {
  const double c = std::cos(double{l.axis_angle_rad});
  const double s = std::sin(double{l.axis_angle_rad});
  Eigen::Matrix2d V;
  V << c, -s, s, c;
  return V * Eigen::Vector2d(double{l.radius_px}, double{l.minor_px}).asDiagonal() * V.transpose();
}

double outlineError(const Landmark& l, const OutlineEllipse& predicted) {
  if (!(l.minor_px > 0.0F)) {
    return std::abs(double{l.radius_px} - predicted.major_px) / predicted.major_px;
  }
  return (measuredAxes(l) - predicted.axes).norm() / (std::numbers::sqrt2 * predicted.major_px);
}

}  // namespace ssl::geometry
