// CameraModel: plumb_bob / equidistant projection, Newton inversion and field-of-view limit.
#include "geometry/camera_model.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace ssl::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Angular step of the monotonicity scan: fine enough that no fold of a calibrated polynomial
// fits between two samples, coarse enough to cost ~16k (pinhole) or ~31k (fish-eye)
// polynomial evaluations once at create().
constexpr double kScanStepRad = 1e-4;
constexpr int kBisections = 60;
// Newton stops early below this residual (well under kConvergenceTolerance, so the accepted
// solution is accurate to rounding, not merely to the tolerance).
constexpr double kStopTolerance = 1e-15;

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

std::string describe(double v) { return std::to_string(v); }

Result<int> expectedCoefficientCount(DistortionModel model, std::size_t given) {
  const std::string got = ", got " + std::to_string(given);
  switch (model) {
    case DistortionModel::kNone:
      if (given == 0) return 0;
      return Error{"distortion_coefficients: model none takes 0 coefficients" + got};
    case DistortionModel::kPlumbBob:
      if (given == 5 || given == 4) return 5;
      if (given == 8) {
        return Error{
            "distortion_coefficients: 8 coefficients is OpenCV's rational model, which is not "
            "supported (plumb_bob takes 5: k1, k2, p1, p2, k3)"};
      }
      return Error{"distortion_coefficients: plumb_bob takes 5 (k1, k2, p1, p2, k3) or 4 (k3 = 0)" +
                   got};
    case DistortionModel::kEquidistant:
      if (given == 4) return 4;
      return Error{"distortion_coefficients: equidistant takes 4 (k1, k2, k3, k4)" + got};
  }
  return Error{"distortion_model: unknown value"};
}

}  // namespace

Result<CameraModel> CameraModel::create(const CameraIntrinsics& intrinsics, DistortionModel model,
                                        std::span<const double> coefficients) {
  if (intrinsics.width <= 0) {
    return Error{"width: must be > 0, got " + std::to_string(intrinsics.width)};
  }
  if (intrinsics.height <= 0) {
    return Error{"height: must be > 0, got " + std::to_string(intrinsics.height)};
  }
  if (!positiveFinite(intrinsics.fx)) {
    return Error{"fx: must be finite and > 0, got " + describe(intrinsics.fx)};
  }
  if (!positiveFinite(intrinsics.fy)) {
    return Error{"fy: must be finite and > 0, got " + describe(intrinsics.fy)};
  }
  if (!std::isfinite(intrinsics.cx))
    return Error{"cx: must be finite, got " + describe(intrinsics.cx)};
  if (!std::isfinite(intrinsics.cy))
    return Error{"cy: must be finite, got " + describe(intrinsics.cy)};

  Result<int> count = expectedCoefficientCount(model, coefficients.size());
  if (!count) return count.error();
  for (std::size_t i = 0; i < coefficients.size(); ++i) {
    if (!std::isfinite(coefficients[i])) {
      return Error{"distortion_coefficients[" + std::to_string(i) + "]: must be finite, got " +
                   describe(coefficients[i])};
    }
  }

  CameraModel camera;
  camera.intrinsics_ = intrinsics;
  camera.model_ = model;
  camera.coefficient_count_ = *count;
  for (std::size_t i = 0; i < coefficients.size(); ++i) camera.coefficients_[i] = coefficients[i];
  camera.computeFieldOfView();
  return camera;
}

double CameraModel::radialDistortion(double r) const noexcept {
  const double r2 = r * r;
  const auto& k = coefficients_;
  switch (model_) {
    case DistortionModel::kNone:
      return r;
    case DistortionModel::kPlumbBob:
      return r * (1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4])));
    case DistortionModel::kEquidistant:
      return r * (1.0 + r2 * (k[0] + r2 * (k[1] + r2 * (k[2] + r2 * k[3]))));
  }
  return r;
}

double CameraModel::radialDerivative(double r) const noexcept {
  const double r2 = r * r;
  const auto& k = coefficients_;
  switch (model_) {
    case DistortionModel::kNone:
      return 1.0;
    case DistortionModel::kPlumbBob:
      return 1.0 + r2 * (3.0 * k[0] + r2 * (5.0 * k[1] + r2 * 7.0 * k[4]));
    case DistortionModel::kEquidistant:
      return 1.0 + r2 * (3.0 * k[0] + r2 * (5.0 * k[1] + r2 * (7.0 * k[2] + r2 * 9.0 * k[3])));
  }
  return 1.0;
}

void CameraModel::computeFieldOfView() noexcept {
  if (model_ == DistortionModel::kNone) {
    max_radius_ = kInf;
    max_distorted_radius_ = kInf;
    max_field_angle_rad_ = std::numbers::pi / 2.0;
    return;
  }
  // Pinhole models parametrise by r = tan(angle) (angle < 90°), equidistant by the angle.
  const bool pinhole = model_ == DistortionModel::kPlumbBob;
  const double angle_limit_rad = pinhole ? std::numbers::pi / 2.0 : std::numbers::pi;
  const auto radius_at = [pinhole](double angle_rad) {
    return pinhole ? std::tan(angle_rad) : angle_rad;
  };

  double previous_rad = 0.0;
  for (int i = 1;; ++i) {
    const double angle_rad = i * kScanStepRad;
    if (angle_rad >= angle_limit_rad) break;
    if (radialDerivative(radius_at(angle_rad)) > 0.0) {
      previous_rad = angle_rad;
      continue;
    }
    // The derivative is > 0 at previous_rad and <= 0 at angle_rad: bisect for the boundary
    // and keep the side where it is still positive.
    double lo = radius_at(previous_rad);
    double hi = radius_at(angle_rad);
    for (int b = 0; b < kBisections; ++b) {
      const double mid = 0.5 * (lo + hi);
      (radialDerivative(mid) > 0.0 ? lo : hi) = mid;
    }
    max_radius_ = lo;
    max_distorted_radius_ = radialDistortion(lo);
    max_field_angle_rad_ = pinhole ? std::atan(lo) : lo;
    return;
  }
  // Monotonic over the whole geometric range.
  max_radius_ = pinhole ? kInf : angle_limit_rad;
  max_distorted_radius_ = pinhole ? kInf : radialDistortion(angle_limit_rad);
  max_field_angle_rad_ = angle_limit_rad;
}

Eigen::Vector2d CameraModel::distortPlumbBob(const Eigen::Vector2d& xy) const noexcept {
  const auto& k = coefficients_;
  const double x = xy.x();
  const double y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  const double p1 = k[2];
  const double p2 = k[3];
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_cam) const noexcept {
  if (!p_cam.allFinite()) return std::nullopt;
  Eigen::Vector2d xy_d;
  if (model_ == DistortionModel::kEquidistant) {
    const double r = std::hypot(p_cam.x(), p_cam.y());
    // r == 0 with z <= 0 is the origin or the direction straight behind: no defined pixel.
    if (r == 0.0 && !(p_cam.z() > 0.0)) return std::nullopt;
    const double theta = std::atan2(r, p_cam.z());
    if (!(theta < max_radius_)) return std::nullopt;
    xy_d = r > 0.0 ? Eigen::Vector2d(p_cam.head<2>() * (radialDistortion(theta) / r))
                   : Eigen::Vector2d::Zero();
  } else {
    if (!(p_cam.z() > 0.0)) return std::nullopt;
    const Eigen::Vector2d xy = p_cam.head<2>() / p_cam.z();
    if (!(xy.norm() < max_radius_)) return std::nullopt;  // also rejects an overflow to inf
    xy_d = model_ == DistortionModel::kPlumbBob ? distortPlumbBob(xy) : xy;
  }
  const Eigen::Vector2d pixel(intrinsics_.fx * xy_d.x() + intrinsics_.cx,
                              intrinsics_.fy * xy_d.y() + intrinsics_.cy);
  if (!pixel.allFinite()) return std::nullopt;
  return pixel;
}

std::optional<Eigen::Vector3d> CameraModel::unprojectPlumbBob(
    const Eigen::Vector2d& xy_d) const noexcept {
  const auto& k = coefficients_;
  const double p1 = k[2];
  const double p2 = k[3];
  Eigen::Vector2d xy = xy_d;  // the distortion is close to the identity near the axis
  double residual_norm = kInf;
  for (int it = 0;; ++it) {
    const Eigen::Vector2d residual = distortPlumbBob(xy) - xy_d;
    residual_norm = residual.norm();
    if (!(residual_norm > kStopTolerance) || it == kMaxIterations) break;
    const double x = xy.x();
    const double y = xy.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
    const double g = 2.0 * (k[0] + r2 * (2.0 * k[1] + r2 * 3.0 * k[4]));  // d radial / d r2 * 2
    Eigen::Matrix2d jacobian;
    jacobian(0, 0) = radial + g * x * x + 2.0 * p1 * y + 6.0 * p2 * x;
    jacobian(0, 1) = g * x * y + 2.0 * p1 * x + 2.0 * p2 * y;
    jacobian(1, 0) = jacobian(0, 1);
    jacobian(1, 1) = radial + g * y * y + 6.0 * p1 * y + 2.0 * p2 * x;
    const double det = jacobian.determinant();
    if (!(std::abs(det) > std::numeric_limits<double>::min())) return std::nullopt;
    xy -= jacobian.inverse() * residual;
    if (!xy.allFinite()) return std::nullopt;
  }
  if (!(residual_norm < kConvergenceTolerance)) return std::nullopt;
  // A root beyond the fold is another branch of the polynomial, not this camera.
  if (!(xy.norm() < max_radius_)) return std::nullopt;
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
}

std::optional<Eigen::Vector3d> CameraModel::unprojectEquidistant(
    const Eigen::Vector2d& xy_d) const noexcept {
  const double theta_d = xy_d.norm();
  if (theta_d == 0.0) return Eigen::Vector3d::UnitZ();
  if (!(theta_d < max_distorted_radius_)) return std::nullopt;
  // theta -> theta_d is increasing on [0, max_radius_), so the root is bracketed there: Newton,
  // falling back to bisection whenever a step would leave the bracket.
  double lo = 0.0;
  double hi = max_radius_;
  double theta = theta_d < hi ? theta_d : 0.5 * hi;
  double residual = kInf;
  for (int it = 0;; ++it) {
    residual = radialDistortion(theta) - theta_d;
    if (!(std::abs(residual) > kStopTolerance) || it == kMaxIterations) break;
    (residual < 0.0 ? lo : hi) = theta;
    const double next = theta - residual / radialDerivative(theta);
    theta = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
  }
  if (!(std::abs(residual) < kConvergenceTolerance)) return std::nullopt;
  const double s = std::sin(theta) / theta_d;
  return Eigen::Vector3d(xy_d.x() * s, xy_d.y() * s, std::cos(theta));
}

std::optional<Eigen::Vector3d> CameraModel::unproject(const Eigen::Vector2d& pixel) const noexcept {
  if (!pixel.allFinite()) return std::nullopt;
  const Eigen::Vector2d xy_d((pixel.x() - intrinsics_.cx) / intrinsics_.fx,
                             (pixel.y() - intrinsics_.cy) / intrinsics_.fy);
  switch (model_) {
    case DistortionModel::kNone:
      return Eigen::Vector3d(xy_d.x(), xy_d.y(), 1.0).normalized();
    case DistortionModel::kPlumbBob:
      return unprojectPlumbBob(xy_d);
    case DistortionModel::kEquidistant:
      return unprojectEquidistant(xy_d);
  }
  return std::nullopt;
}

std::optional<Eigen::Vector2d> CameraModel::undistortPoint(
    const Eigen::Vector2d& pixel) const noexcept {
  const std::optional<Eigen::Vector3d> bearing = unproject(pixel);
  if (!bearing || !(bearing->z() > 0.0)) return std::nullopt;
  const Eigen::Vector2d ideal(intrinsics_.fx * bearing->x() / bearing->z() + intrinsics_.cx,
                              intrinsics_.fy * bearing->y() / bearing->z() + intrinsics_.cy);
  if (!ideal.allFinite()) return std::nullopt;
  return ideal;
}

Result<CameraModel> CameraModel::scaled(int new_width, int new_height) const {
  if (new_width <= 0 || new_height <= 0) {
    return Error{"scaled: size must be positive, got " + std::to_string(new_width) + "x" +
                 std::to_string(new_height)};
  }
  const double sx = static_cast<double>(new_width) / intrinsics_.width;
  const double sy = static_cast<double>(new_height) / intrinsics_.height;
  if (std::abs(sx / sy - 1.0) > 0.01) {
    return Error{"scaled: " + std::to_string(intrinsics_.width) + "x" +
                 std::to_string(intrinsics_.height) + " -> " + std::to_string(new_width) + "x" +
                 std::to_string(new_height) + " changes the aspect ratio by more than 1%"};
  }
  CameraIntrinsics k = intrinsics_;
  k.width = new_width;
  k.height = new_height;
  k.fx *= sx;
  k.fy *= sy;
  k.cx = (k.cx + 0.5) * sx - 0.5;
  k.cy = (k.cy + 0.5) * sy - 0.5;
  return create(k, model_, coefficients());
}

CameraModel CameraModel::shifted(int roi_x, int roi_y) const noexcept {
  CameraModel camera = *this;
  camera.intrinsics_.cx -= roi_x;
  camera.intrinsics_.cy -= roi_y;
  return camera;
}

}  // namespace ssl::geometry
