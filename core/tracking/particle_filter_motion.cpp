// ParticleFilter::predict: the vehicle's motion and the target's random walk on every particle.
#include <cmath>

#include "tracking/particle_filter.hpp"

namespace ssl::tracking {
namespace {

constexpr double kUnitQuaternionTolerance = 1e-3;

bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

Eigen::Quaterniond ParticleFilter::perturb(const Eigen::Quaterniond& q,
                                           const Eigen::Vector3d& omega) {
  const Eigen::Quaterniond d(1.0, 0.5 * omega.x(), 0.5 * omega.y(), 0.5 * omega.z());
  return (q * d).normalized();
}

Status ParticleFilter::predict(const MotionDelta& m) {
  const double qn = m.q_prev_curr.norm();
  const bool valid = finiteNonNegative(m.dt_s) && std::isfinite(qn) &&
                     std::abs(qn - 1.0) <= kUnitQuaternionTolerance &&
                     m.t_prev_curr_m.allFinite() && finiteNonNegative(m.rotation_sigma_rad) &&
                     m.translation_sigma_m.allFinite() &&
                     (m.translation_sigma_m.array() >= 0.0).all();
  if (!valid) {
    ++counters_.rejected_motions;
    return Error{
        "tracker predict: invalid MotionDelta (dt_s >= 0, unit q_prev_curr, finite "
        "translation and non-negative sigmas required)"};
  }
  ++counters_.predictions;
  if (status_ == TrackStatus::kNoTarget) return Status::okStatus();
  roi_sums_valid_ = false;

  const Eigen::Quaterniond q_pc = m.q_prev_curr.normalized();
  const Eigen::Vector3d& t_pc = m.t_prev_curr_m;
  const double sqrt_dt = std::sqrt(m.dt_s);
  const double walk_t = config_.target_position_walk_m_per_sqrt_s * sqrt_dt;
  const double walk_m = config_.target_manoeuvre_walk_m_per_sqrt_s * sqrt_dt;
  const double walk_r = config_.target_rotation_walk_rad_per_sqrt_s * sqrt_dt;
  // The target's position walk and the error of the vehicle's translation are both additive
  // Gaussians on (t_target - t_vehicle): one draw with the summed variance does both.
  const Eigen::Array3d motion_var = m.translation_sigma_m.array().square();
  const Eigen::Vector3d sigma_t = (motion_var + walk_t * walk_t).sqrt().matrix();
  const Eigen::Vector3d sigma_manoeuvre = (motion_var + walk_m * walk_m).sqrt().matrix();
  const double manoeuvre_fraction = config_.target_manoeuvre_fraction;
  const double sigma_r = m.rotation_sigma_rad;
  const bool rotation_noise = sigma_r > 0.0;
  const bool walk_noise = walk_r > 0.0;

  for (Particle& p : particles_) {
    Eigen::Quaterniond q_pc_k = q_pc;
    if (rotation_noise) {
      q_pc_k =
          perturb(q_pc, sigma_r * Eigen::Vector3d(rng_.normal(), rng_.normal(), rng_.normal()));
    }
    const Eigen::Vector3d& s_t = rng_.uniform() < manoeuvre_fraction ? sigma_manoeuvre : sigma_t;
    const Eigen::Vector3d t_pc_k =
        t_pc + s_t.cwiseProduct(Eigen::Vector3d(rng_.normal(), rng_.normal(), rng_.normal()));
    Eigen::Quaterniond q_pt = p.q_vehicle_target;
    if (walk_noise) {
      // The target turns about its own axes: on the right.
      q_pt = perturb(q_pt, walk_r * Eigen::Vector3d(rng_.normal(), rng_.normal(), rng_.normal()));
    }
    const Eigen::Quaterniond q_cp = q_pc_k.conjugate();
    p.q_vehicle_target = (q_cp * q_pt).normalized();
    p.t_vehicle_target_m = q_cp * (p.t_vehicle_target_m - t_pc_k);
  }
  return Status::okStatus();
}

}  // namespace ssl::tracking
