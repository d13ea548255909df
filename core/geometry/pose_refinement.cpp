// Levenberg-Marquardt refinement of a pose from pattern centres and outline ellipses.
#include "geometry/pose_refinement.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "geometry/outline_ellipse.hpp"

namespace ssl::geometry {
namespace {

constexpr int kResidualsPerPattern = 5;
constexpr int kResiduals = 3 * kResidualsPerPattern;
using Residuals = Eigen::Matrix<double, kResiduals, 1>;
using Jacobian = Eigen::Matrix<double, kResiduals, 6>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

constexpr int kMaxIterations = 20;

// Whitened residuals; false if a pattern leaves the camera model at this pose.
bool residuals(const CameraModel& camera, std::span<const PatternObservation> patterns,
               const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const RefinementNoise& noise,
               Residuals& r) {
  r.setZero();  // the rows of absent patterns (two-pattern poses) stay 0
  for (std::size_t i = 0; i < patterns.size(); ++i) {
    const PatternObservation& p = patterns[i];
    const auto e = predictOutline(camera, R, t, p.centre_target, p.radius_m);
    if (!e) return false;
    const Landmark& l = p.landmark;
    const auto k = static_cast<Eigen::Index>(i) * kResidualsPerPattern;
    r(k) = (e->centre_px.x() - double{l.x}) / noise.centre_px;
    r(k + 1) = (e->centre_px.y() - double{l.y}) / noise.centre_px;
    // Scaled by the measured size (a constant), so the residual is smooth in the pose; the
    // Frobenius norm counts the off-diagonal twice, hence the sqrt(2).
    const double scale = noise.outline_rel * std::numbers::sqrt2 * double{l.radius_px};
    if (l.radius_px > 0.0F && l.minor_px > 0.0F) {
      const Eigen::Matrix2d d = e->axes - measuredAxes(l);
      r(k + 2) = d(0, 0) / scale;
      r(k + 3) = d(1, 1) / scale;
      r(k + 4) = std::numbers::sqrt2 * d(0, 1) / scale;
    } else if (l.radius_px > 0.0F) {
      r(k + 2) = (e->major_px - double{l.radius_px}) / (noise.outline_rel * double{l.radius_px});
      r(k + 3) = 0.0;
      r(k + 4) = 0.0;
    } else {
      r.segment<3>(k + 2).setZero();
    }
  }
  return r.allFinite();
}

void applyStep(const Vector6& d, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
               Eigen::Matrix3d& R_out, Eigen::Vector3d& t_out) {
  const Eigen::Vector3d w = d.head<3>();
  const double angle = w.norm();
  R_out = angle > 0.0 ? Eigen::Matrix3d(Eigen::AngleAxisd(angle, w / angle) * R) : R;
  t_out = t + d.tail<3>();
}

}  // namespace

RefinementResult refinePose(const CameraModel& camera,
                            const std::array<PatternObservation, 3>& patterns, Eigen::Matrix3d& R,
                            Eigen::Vector3d& t, const RefinementNoise& noise) {
  return refinePose(camera, std::span<const PatternObservation>(patterns), R, t, noise);
}

RefinementResult refinePose(const CameraModel& camera, std::span<const PatternObservation> patterns,
                            Eigen::Matrix3d& R, Eigen::Vector3d& t, const RefinementNoise& noise) {
  RefinementResult out;
  if (patterns.size() < 2 || patterns.size() > 3) return out;
  Residuals r;
  if (!residuals(camera, patterns, R, t, noise, r)) return out;
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  Jacobian J;
  Matrix6 H = Matrix6::Identity();
  for (int it = 0; it < kMaxIterations; ++it) {
    out.iterations = it + 1;
    // Forward differences: 1e-7 rad and 1e-7 of the range are far above double rounding of
    // the projections and far below any step that matters.
    const double range = std::max(t.norm(), 1e-3);
    bool jac_ok = true;
    for (int k = 0; k < 6 && jac_ok; ++k) {
      const double h = k < 3 ? 1e-7 : 1e-7 * range;
      Vector6 d = Vector6::Zero();
      d(k) = h;
      Eigen::Matrix3d Rk;
      Eigen::Vector3d tk;
      applyStep(d, R, t, Rk, tk);
      Residuals rk;
      jac_ok = residuals(camera, patterns, Rk, tk, noise, rk);
      J.col(k) = (rk - r) / h;
    }
    if (!jac_ok) break;
    H = J.transpose() * J;
    const Vector6 g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Matrix6 A = H;
      A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
      const Vector6 step = -A.ldlt().solve(g);
      if (!step.allFinite()) break;
      Eigen::Matrix3d R1;
      Eigen::Vector3d t1;
      applyStep(step, R, t, R1, t1);
      Residuals r1;
      if (residuals(camera, patterns, R1, t1, noise, r1) && r1.squaredNorm() < cost) {
        const double gain = cost - r1.squaredNorm();
        R = R1;
        t = t1;
        r = r1;
        cost = r1.squaredNorm();
        lambda = std::max(lambda * 0.1, 1e-9);
        improved = true;
        if (gain < 1e-10 * (1.0 + cost)) it = kMaxIterations;  // converged
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  // Keep R orthonormal after many small rotations.
  R = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  out.ok = true;
  out.chi2 = cost;
  const Eigen::LDLT<Matrix6> ldlt(H);
  const Matrix6 cov = ldlt.solve(Matrix6::Identity());
  if (cov.allFinite()) out.covariance = cov;
  return out;
}

}  // namespace ssl::geometry
