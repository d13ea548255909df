// ParticleFilter::estimate: mean pose, covariance, ROI hints and confidence of the particles.
#include <algorithm>
#include <cmath>

#include "tracking/particle_filter.hpp"
#include "tracking/quaternion_mean.hpp"

namespace ssl::tracking {
namespace {

// Rotation vector of a unit quaternion, the shorter way round (Log of SO(3)).
Eigen::Vector3d rotationVector(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // first order; exact to 1e-36 here
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

}  // namespace

void ParticleFilter::estimate(TrackEstimate& out) const noexcept {
  out = TrackEstimate{};
  out.status = status_;
  out.t_ns = last_update_ns_;
  const TargetModel& target = projector_.target();
  for (std::size_t i = 0; i < 3; ++i) out.roi[i].role = target.role[i];
  if (status_ == TrackStatus::kNoTarget) return;

  const std::size_t n = particles_.size();
  QuaternionMean qmean;
  Eigen::Vector3d t_mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    qmean.add(particles_[k].q_vehicle_target, weights_[k]);
    t_mean += weights_[k] * particles_[k].t_vehicle_target_m;
  }
  const Eigen::Quaterniond q_mean = qmean.mean();
  const Eigen::Quaterniond q_mean_inv = q_mean.conjugate();

  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  RoiSums sums = roi_sums_;
  const bool project = !roi_sums_valid_;
  if (project) sums = RoiSums{};
  ProjectedTarget projected;
  std::array<PatternPixel, 3> px;
  for (std::size_t k = 0; k < n; ++k) {
    const Particle& p = particles_[k];
    const double w = weights_[k];
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = p.t_vehicle_target_m - t_mean;
    e.tail<3>() = rotationVector(q_mean_inv * p.q_vehicle_target);
    cov.noalias() += w * e * e.transpose();
    if (!project) continue;
    projector_.project(p.q_vehicle_target, p.t_vehicle_target_m, projected);
    for (std::size_t i = 0; i < 3; ++i) {
      px[i] = PatternPixel{projected[i].centre_px, projected[i].radius_px, projected[i].projects};
    }
    sums.add(px, w);
  }
  out.q_vehicle_target = q_mean;
  out.t_vehicle_target_m = t_mean;
  out.covariance = cov;
  out.range_m = t_mean.norm();
  out.num_supported = num_predicted_supported_;
  out.ess_fraction = ess_fraction_;
  out.time_since_support_s = static_cast<double>(last_update_ns_ - last_support_ns_) * 1e-9;

  const geometry::CameraIntrinsics& in = projector_.camera().intrinsics();
  for (std::size_t i = 0; i < 3; ++i) {
    RoiHint& h = out.roi[i];
    // Most of the weight must project, or the mean pixel says little.
    const double w = sums.weight[i];
    if (!(w > 0.5)) continue;
    h.centre_px = sums.centre[i] / w;
    const double var = std::max(0.0, sums.squared[i] / w - h.centre_px.squaredNorm());
    h.sigma_px = std::sqrt(0.5 * var);
    h.radius_px = sums.radius[i] / w;
    h.in_image = h.centre_px.x() >= -0.5 && h.centre_px.x() <= in.width - 0.5 &&
                 h.centre_px.y() >= -0.5 && h.centre_px.y() <= in.height - 0.5;
  }

  if (status_ == TrackStatus::kLost) return;  // confidence 0
  const double sigma_pos = std::sqrt(std::max(0.0, cov.topLeftCorner<3, 3>().trace() / 3.0));
  const double c_time = std::max(0.0, 1.0 - out.time_since_support_s / config_.loss_timeout_s);
  const double rel =
      out.range_m > 0.0 ? sigma_pos / (config_.confidence_relative_sigma * out.range_m) : 1e9;
  double confidence = c_time * std::exp(-0.5 * rel * rel);
  if (status_ == TrackStatus::kTentative) {
    confidence *= static_cast<double>(tentative_hits_ + 1) / (config_.confirm_updates + 1);
  }
  out.confidence = std::clamp(confidence, 0.0, 1.0);
}

}  // namespace ssl::tracking
