// ParticleFilter: drawing particles from a pose estimate (around P3P candidates, or along the
// bearings of landmarks), for a new track, a re-initialisation or an injection.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tracking/particle_filter.hpp"

namespace ssl::tracking {
namespace {

// Landmarks a bearing-and-range draw spreads the particles over.
constexpr int kMaxAnchors = 4;

// Injected P3P candidates must lie within this fraction of the range of the mean position.
constexpr double kInjectionGateFraction = 0.1;

// Exp of SO(3), exact: the rotation by |v| about v.
Eigen::Quaterniond expRotation(const Eigen::Vector3d& v) {
  const double a = v.norm();
  if (a < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, v / a));
}

// Two unit vectors completing b (unit) to an orthonormal basis.
void perpendicularBasis(const Eigen::Vector3d& b, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d a =
      std::abs(b.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = b.cross(a).normalized();
  e2 = b.cross(e1);
}

}  // namespace

bool ParticleFilter::poseUsable(const geometry::PoseEstimate& pose) const noexcept {
  if (pose.landmark_case < 1 || pose.landmark_case > 3) return false;
  if (!std::isfinite(pose.range_m) || !(pose.range_m > 0.0)) return false;
  if (!pose.bearing_cam.allFinite() || std::abs(pose.bearing_cam.norm() - 1.0) > 1e-3) {
    return false;
  }
  if (pose.landmark_case == 3) {
    if (pose.num_candidates < 1 || pose.num_candidates > static_cast<int>(pose.candidates.size()))
      return false;
    for (int c = 0; c < pose.num_candidates; ++c) {
      const geometry::PoseCandidate& pc = pose.candidates[static_cast<std::size_t>(c)];
      if (!pc.q_cam_target.coeffs().allFinite() || !pc.t_cam_target.allFinite()) return false;
    }
  }
  return true;
}

bool ParticleFilter::selected(int k, double fraction) const noexcept {
  if (fraction >= 1.0) return true;
  // Evenly spread: particle k is taken when floor((k + 1) f) > floor(k f).
  return std::floor((k + 1) * fraction) > std::floor(k * fraction);
}

void ParticleFilter::drawFromPose(const geometry::PoseEstimate& pose, double fraction) noexcept {
  roi_sums_valid_ = false;
  if (pose.landmark_case == 3) {
    (void)drawAroundCandidates(pose, fraction, false, false);
  } else {
    drawAlongBearing(pose, fraction);
  }
  std::fill(log_weights_.begin(), log_weights_.end(), 0.0);
  std::fill(weights_.begin(), weights_.end(), 1.0 / static_cast<double>(weights_.size()));
}

bool ParticleFilter::drawAroundCandidates(const geometry::PoseEstimate& pose, double fraction,
                                          bool gated, bool orientation_only) noexcept {
  const Eigen::Isometry3d& T_vc = projector_.T_vehicle_cam();
  const Eigen::Quaterniond q_vc(T_vc.linear());
  const TargetModel& target = projector_.target();
  Eigen::Vector3d c_large = target.centre_target_m[0];
  for (std::size_t i = 0; i < 3; ++i) {
    if (target.role[i] == PatternRole::kLarge) c_large = target.centre_target_m[i];
  }
  // Which candidates: all, or (gated) those near the current mean position: the mirror tilt
  // of the P3P ambiguity is, a solve that used a false landmark usually is not.
  std::array<int, 8> use{};
  int num = 0;
  Eigen::Vector3d mean_v = Eigen::Vector3d::Zero();
  if (gated) {
    for (std::size_t k = 0; k < particles_.size(); ++k) {
      mean_v += weights_[k] * particles_[k].t_vehicle_target_m;
    }
  }
  const double gate_m = kInjectionGateFraction * mean_v.norm();
  for (int c = 0; c < pose.num_candidates; ++c) {
    const Eigen::Vector3d t_v = T_vc * pose.candidates[static_cast<std::size_t>(c)].t_cam_target;
    if (!gated || (t_v - mean_v).norm() <= gate_m) use[static_cast<std::size_t>(num++)] = c;
  }
  if (num == 0) return false;

  int m = 0;
  for (int k = 0; k < static_cast<int>(particles_.size()); ++k) {
    if (!selected(k, fraction)) continue;
    // Every candidate gets an equal share: the likelihood, not the single-frame ranking,
    // decides between them (the ranking is often wrong for the P3P mirror solutions).
    const geometry::PoseCandidate& c =
        pose.candidates[static_cast<std::size_t>(use[static_cast<std::size_t>(m++ % num)])];
    const double sr = config_.init_rotation_sigma_rad;
    const Eigen::Quaterniond q_cam =
        perturb(c.q_cam_target, sr * Eigen::Vector3d(rng_.normal(), rng_.normal(), rng_.normal()));
    const Eigen::Quaterniond q_new = (q_vc * q_cam).normalized();
    Particle& p = particles_[static_cast<std::size_t>(k)];
    if (orientation_only) {
      // Keep where this particle had the large pattern, take the candidate's orientation.
      const Eigen::Vector3d large_v = p.t_vehicle_target_m + p.q_vehicle_target * c_large;
      p.q_vehicle_target = q_new;
      p.t_vehicle_target_m = large_v - q_new * c_large;
      continue;
    }
    const double range = c.t_cam_target.norm();
    const Eigen::Vector3d b = c.t_cam_target / range;
    Eigen::Vector3d e1;
    Eigen::Vector3d e2;
    perpendicularBasis(b, e1, e2);
    const double sigma_along =
        std::max(pose.range_sigma_m, config_.init_range_sigma_fraction * range);
    const double sigma_lat = config_.init_lateral_sigma_rad * range;
    const Eigen::Vector3d t_cam = c.t_cam_target + b * (sigma_along * rng_.normal()) +
                                  e1 * (sigma_lat * rng_.normal()) +
                                  e2 * (sigma_lat * rng_.normal());
    p.q_vehicle_target = q_new;
    p.t_vehicle_target_m = T_vc * t_cam;
  }
  pose_drawn_ = true;
  return true;
}

void ParticleFilter::drawAlongBearing(const geometry::PoseEstimate& pose, double fraction,
                                      int only_anchor) noexcept {
  // Anchors: the frame's landmarks, known roles first, then by score (obs_ is sorted by
  // score), at most kMaxAnchors. Each particle puts one pattern on one anchor's bearing, at
  // the depth the anchor's apparent radius gives for that pattern (fx R / depth, the
  // likelihood's own radius model), so every particle explains its anchor; the other
  // landmarks and later frames sort out the rest. All anchors get an equal share: with a
  // false landmark in the frame, the single "best" one is often the false one.
  struct Anchor {
    Eigen::Vector3d b = Eigen::Vector3d::UnitZ();  // unit bearing, camera frame
    Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();
    Eigen::Vector3d e2 = Eigen::Vector3d::UnitY();
    Eigen::Matrix3d R_face = Eigen::Matrix3d::Identity();  // target facing the camera
    std::array<double, 3> range{};                         // per pattern
    std::array<int, 3> fit{};                              // patterns of its role
    std::array<int, 3> other{};                            // of the other role
    int num_fit = 0;
    int num_other = 0;
  };
  std::array<Anchor, kMaxAnchors> anchors{};
  int num_anchors = 0;
  const TargetModel& target = projector_.target();
  const double fx = projector_.camera().intrinsics().fx;
  const Eigen::Vector3d down_cam = projector_.R_cam_vehicle().col(2);
  for (int pass = 0; pass < 2; ++pass) {
    for (int j = 0; j < obs_.count && num_anchors < kMaxAnchors; ++j) {
      if (only_anchor >= 0 && j != only_anchor) continue;
      const Observation& o = obs_.items[static_cast<std::size_t>(j)];
      const bool known = o.role != LandmarkRole::kUnknown;
      if (known != (pass == 0)) continue;
      const auto u = projector_.camera().unproject(o.centre_px);
      if (!u || u->z() < 1e-3) continue;
      Anchor& a = anchors[static_cast<std::size_t>(num_anchors++)];
      a.b = *u;
      perpendicularBasis(a.b, a.e1, a.e2);
      // Facing the camera: target z (into the sheet) along the bearing, target y (down on the
      // sheet) as close as possible to the vehicle's down.
      Eigen::Vector3d y_axis = down_cam - down_cam.dot(a.b) * a.b;
      if (y_axis.norm() < 1e-6) y_axis = a.e1;
      y_axis.normalize();
      a.R_face.col(2) = a.b;
      a.R_face.col(1) = y_axis;
      a.R_face.col(0) = y_axis.cross(a.b);
      // The anchor's role is evidence, not truth: a quarter of its draws give it a pattern of
      // the other role (a large pattern taken for a small one halves the range, and with a
      // lone landmark only later roles can show it: the filter must hold that hypothesis).
      for (int i = 0; i < 3; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const bool is_large = target.role[ui] == PatternRole::kLarge;
        a.range[ui] = o.has_radius ? fx * target.radius_m[ui] / std::exp(o.log_radius) / a.b.z()
                                   : pose.range_m;
        if (!known || (o.role == LandmarkRole::kLarge) == is_large) {
          a.fit[static_cast<std::size_t>(a.num_fit++)] = i;
        } else {
          a.other[static_cast<std::size_t>(a.num_other++)] = i;
        }
      }
    }
  }
  if (num_anchors == 0) return;  // unreachable: the pose estimate came from these landmarks

  const double sigma_range_rel =
      std::max(config_.init_range_sigma_fraction, pose.range_sigma_m / pose.range_m);
  const double sigma_lat = config_.init_lateral_sigma_rad;
  const double sigma_tilt = config_.init_tilt_sigma_rad;
  const Eigen::Isometry3d& T_vc = projector_.T_vehicle_cam();
  const Eigen::Quaterniond q_vc(T_vc.linear());
  int m = 0;
  for (int k = 0; k < static_cast<int>(particles_.size()); ++k) {
    if (!selected(k, fraction)) continue;
    const int draw = m++;
    const Anchor& a = anchors[static_cast<std::size_t>(draw % num_anchors)];
    const int n = draw / num_anchors;  // this anchor's n-th draw
    const bool use_other = a.num_other > 0 && n % 4 == 3;
    const auto pattern = static_cast<std::size_t>(
        use_other ? a.other[static_cast<std::size_t>((n / 4) % a.num_other)]
                  : a.fit[static_cast<std::size_t>(n % a.num_fit)]);
    const double roll = (2.0 * rng_.uniform() - 1.0) * std::numbers::pi;
    const Eigen::Vector3d tilt = sigma_tilt * (a.e1 * rng_.normal() + a.e2 * rng_.normal());
    const Eigen::Matrix3d R_cam_target =
        (Eigen::AngleAxisd(roll, a.b) * expRotation(tilt)).toRotationMatrix() * a.R_face;
    const double r = a.range[pattern] * std::max(0.1, 1.0 + sigma_range_rel * rng_.normal());
    const Eigen::Vector3d dir =
        (a.b + a.e1 * (sigma_lat * rng_.normal()) + a.e2 * (sigma_lat * rng_.normal()))
            .normalized();
    const Eigen::Vector3d t_cam = dir * r - R_cam_target * target.centre_target_m[pattern];
    Particle& p = particles_[static_cast<std::size_t>(k)];
    p.q_vehicle_target = (q_vc * Eigen::Quaterniond(R_cam_target)).normalized();
    p.t_vehicle_target_m = T_vc * t_cam;
  }
}

}  // namespace ssl::tracking
