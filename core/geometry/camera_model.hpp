// CameraModel: the pinhole camera of OpenCV / ROS camera_info with plumb_bob or equidistant
// (fish-eye) distortion: project, unproject, undistort, rescale and crop.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>

#include "base/result.hpp"

namespace ssl::geometry {

// Pixel (0, 0) is the centre of the top-left pixel (OpenCV convention): u = fx x + cx.
struct CameraIntrinsics {
  int width = 0;    // px, of the image the intrinsics were calibrated for
  int height = 0;   // px
  double fx = 0.0;  // px per unit of normalised x
  double fy = 0.0;  // px per unit of normalised y
  double cx = 0.0;  // px, principal point
  double cy = 0.0;  // px
};

// camera_info's distortion_model.
enum class DistortionModel {
  kNone,         // ideal pinhole, no coefficients
  kPlumbBob,     // OpenCV radial-tangential: k1, k2, p1, p2, k3
  kEquidistant,  // OpenCV fisheye / ROS "equidistant": k1, k2, k3, k4 on the incidence angle
};

// The math. A point p_cam = (x, y, z) (x right, y down, z forward) maps to pixel
// (fx xd + cx, fy yd + cy), where (xd, yd) is the distorted normalised point:
//  - plumb_bob: (x', y') = (x / z, y / z), r^2 = x'^2 + y'^2,
//      xd = x' (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x' y' + p2 (r^2 + 2 x'^2),
//      yd = y' (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y'^2) + 2 p2 x' y';
//  - equidistant: theta = angle between p_cam and the optical axis,
//      theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8),
//      (xd, yd) = theta_d (x, y) / |(x, y)|.
// Neither polynomial has a closed-form inverse, so unproject() inverts it with Newton's method
// (on (x', y') for plumb_bob, on theta for equidistant) and reports failure when the residual
// does not fall below 1e-10 (normalised units) within 20 iterations.
//
// The field-of-view limit. A calibrated polynomial is only a fit: beyond some radius it
// typically folds back (d r_d / d r <= 0), so several directions map to the same pixel and the
// image there is not this camera's. create() scans for the smallest radius (plumb_bob:
// r = tan(angle); equidistant: theta) at which the radial derivative stops being positive, and
// every method refuses (std::nullopt) points beyond it rather than returning a wrong answer.
// maxFieldAngle_rad() is that limit as an angle from the optical axis: < pi / 2 for the pinhole
// models (pi / 2 when the polynomial never folds), < pi for equidistant (pi when it never folds).
//
// Every method but create() and scaled() is noexcept and allocates nothing.
class CameraModel {
 public:
  static constexpr int kMaxCoefficients = 5;
  static constexpr double kConvergenceTolerance = 1e-10;  // normalised units
  static constexpr int kMaxIterations = 20;

  // Checks the intrinsics (width, height > 0; fx, fy finite and > 0; cx, cy finite) and the
  // coefficients (all finite; none: 0, plumb_bob: 5 or 4 meaning k3 = 0, equidistant: 4). The
  // error message names the offending field. The 8-coefficient rational model is refused.
  static Result<CameraModel> create(const CameraIntrinsics& intrinsics, DistortionModel model,
                                    std::span<const double> coefficients);

  // Pixel of a point in the camera frame; nullopt for the origin, non-finite input, points
  // behind the camera (pinhole models: z <= 0) and points outside the valid field of view
  // (see above; equidistant accepts any direction whose angle from the axis is below the
  // limit, including z <= 0). The pixel may lie outside the image.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_cam) const noexcept;

  // Unit bearing (camera frame) of a pixel; nullopt outside the valid field of view or when
  // the distortion could not be inverted to the tolerance.
  [[nodiscard]] std::optional<Eigen::Vector3d> unproject(
      const Eigen::Vector2d& pixel) const noexcept;

  // The pixel an ideal pinhole camera with the same fx, fy, cx, cy would see; nullopt where
  // unproject() fails or the bearing is not in front of the camera (equidistant, theta >= 90°).
  [[nodiscard]] std::optional<Eigen::Vector2d> undistortPoint(
      const Eigen::Vector2d& pixel) const noexcept;

  // The same camera at another resolution (binning, resizing): fx, cx scale with the width
  // ratio, fy, cy with the height ratio, c' = (c + 0.5) s - 0.5 (pixel centres). Refused when
  // the size is not positive or the aspect ratio changes by more than 1%.
  [[nodiscard]] Result<CameraModel> scaled(int new_width, int new_height) const;

  // The same camera for a crop whose top-left pixel is (roi_x, roi_y) of this camera's image:
  // the principal point moves to (cx - roi_x, cy - roi_y). width and height are kept (those of
  // the full frame: the crop's size is the caller's), so scaled() still refers to the sensor.
  [[nodiscard]] CameraModel shifted(int roi_x, int roi_y) const noexcept;

  [[nodiscard]] const CameraIntrinsics& intrinsics() const noexcept { return intrinsics_; }
  [[nodiscard]] DistortionModel model() const noexcept { return model_; }
  // The coefficients in camera_info order; plumb_bob always has 5 (k3 = 0 added when 4 given).
  [[nodiscard]] std::span<const double> coefficients() const noexcept {
    return {coefficients_.data(), static_cast<std::size_t>(coefficient_count_)};
  }
  // Largest angle from the optical axis (exclusive) this model accepts, see above.
  // NOLINTNEXTLINE(readability-identifier-naming): the unit suffix is part of the name.
  [[nodiscard]] double maxFieldAngle_rad() const noexcept { return max_field_angle_rad_; }

 private:
  CameraModel() = default;

  // Radial distortion r -> r_d (plumb_bob without tangential terms: r * (1 + k1 r^2 + ...);
  // equidistant: theta -> theta_d) and its derivative.
  [[nodiscard]] double radialDistortion(double r) const noexcept;
  [[nodiscard]] double radialDerivative(double r) const noexcept;
  // Finds the limit described above; sets max_radius_, max_distorted_radius_ and the angle.
  void computeFieldOfView() noexcept;

  [[nodiscard]] Eigen::Vector2d distortPlumbBob(const Eigen::Vector2d& xy) const noexcept;
  [[nodiscard]] std::optional<Eigen::Vector3d> unprojectPlumbBob(
      const Eigen::Vector2d& xy_d) const noexcept;
  [[nodiscard]] std::optional<Eigen::Vector3d> unprojectEquidistant(
      const Eigen::Vector2d& xy_d) const noexcept;

  CameraIntrinsics intrinsics_{};
  DistortionModel model_ = DistortionModel::kNone;
  std::array<double, kMaxCoefficients> coefficients_{};
  int coefficient_count_ = 0;
  // Valid region, exclusive: undistorted normalised radius (pinhole models) or theta
  // (equidistant), and its image under the radial distortion. Infinite when unlimited.
  double max_radius_ = 0.0;
  double max_distorted_radius_ = 0.0;
  double max_field_angle_rad_ = 0.0;
};

}  // namespace ssl::geometry
