// ParticleFilter: what one frame cannot tell apart: the P3P mirror tilt and the patterns' roles
// (inject, roleConflict), and the roll about the line of sight to a lone pattern (spreadRoll).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tracking/particle_filter.hpp"

namespace ssl::tracking {
namespace {

// A landmark is in role conflict when this share of the weight explains it with patterns of
// the other role (roleConflict).
constexpr double kRoleConflictShare = 0.9;

// Share of the particles the first P3P candidates of a track get (see inject).
constexpr double kFirstPoseFraction = 0.5;

}  // namespace

void ParticleFilter::inject(const geometry::PoseEstimate& pose) noexcept {
  if (pose.landmark_case == 3 && !pose_drawn_) {
    // The track's orientation has only ever come from bearing-and-range draws and the
    // likelihood (started from one or two landmarks): half the particles take the
    // orientation of the first P3P candidates near it, on an equal footing, so that both
    // tilts of the mirror ambiguity are held, in comparable numbers, when the vehicle starts
    // moving (measured: with only the low-weight injection below, a track that had settled
    // on the mirror tilt needed up to 25 frames of motion to turn). Orientation only: they
    // keep their large pattern where it was, since the track's range often rests on many
    // frames of its radius and is better than one P3P solve on small patterns first seen a
    // few pixels wide (measured: full poses raised the worst search-and-home error, 16 seeds,
    // from 3.5% to 4.8-5.2% of range).
    if (drawAroundCandidates(pose, kFirstPoseFraction, true, true)) {
      std::fill(log_weights_.begin(), log_weights_.end(), 0.0);
      normalise();
      pose_drawn_ = true;
      ++counters_.injections;
    }
    return;
  }
  if (!(config_.candidate_injection_fraction > 0.0)) return;
  if (pose.landmark_case == 3) {
    if (!drawAroundCandidates(pose, config_.candidate_injection_fraction, true, false)) return;
  } else {
    // Bearing-and-range draws on a landmark whose role the track contradicts: what they
    // repair is a track that took a landmark for the wrong pattern (a large one for a small
    // one: half the range), which no gate around the track would let through (measured: 1
    // seed of 32 tracked at half the range for 5 s at 30% misses and one false landmark per
    // frame). Only then: fresh draws on every landmark each frame were as often drawn on a
    // false landmark, and won whenever the next false one fell near them in a frame that
    // missed the target (spikes of 1.5 m at 7 m measured).
    if (role_conflict_ < 0) return;
    drawAlongBearing(pose, config_.candidate_injection_fraction, role_conflict_);
  }
  // The newcomers keep the replaced particles' weights (see TrackerConfig).
  ++counters_.injections;
}

int ParticleFilter::roleConflict() const noexcept {
  // Over the particles (posterior weights of this frame's update), which role explains each
  // of the first landmarks: a conflict is a landmark with a known role that the track
  // explains, almost entirely, with patterns of the other role. Per particle, not with the
  // mean pose: a bearing-only track's roll is uniform, and its mean pose means nothing.
  const int num = std::min(obs_.count, LandmarkLikelihood::kAssociated);
  const TargetModel& target = projector_.target();
  for (int j = 0; j < num; ++j) {
    const Observation& o = obs_.items[static_cast<std::size_t>(j)];
    if (o.role == LandmarkRole::kUnknown) continue;
    const bool large = o.role == LandmarkRole::kLarge;
    double own = 0.0;
    double other = 0.0;
    for (std::size_t k = 0; k < particles_.size(); ++k) {
      const int i = best_pattern_[k][static_cast<std::size_t>(j)];
      if (i < 0) continue;
      const bool pattern_large = target.role[static_cast<std::size_t>(i)] == PatternRole::kLarge;
      (pattern_large == large ? own : other) += weights_[k];
    }
    if (other > kRoleConflictShare && own < 1.0 - kRoleConflictShare) return j;
  }
  return -1;
}

void ParticleFilter::spreadRoll() noexcept {
  roi_sums_valid_ = false;
  const Eigen::Vector3d camera_v = projector_.T_vehicle_cam().translation();
  const TargetModel& target = projector_.target();
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const std::array<double, 3>& d = detected_[k];
    std::size_t pattern = 0;
    for (std::size_t i = 1; i < 3; ++i) {
      if (d[i] > d[pattern]) pattern = i;
    }
    if (!(d[pattern] > 0.5)) continue;  // this particle explains no landmark: leave it
    Particle& p = particles_[k];
    const Eigen::Vector3d& c = target.centre_target_m[pattern];
    const Eigen::Vector3d pattern_v = p.t_vehicle_target_m + p.q_vehicle_target * c;
    const Eigen::Vector3d axis = (pattern_v - camera_v).normalized();
    const double roll = (2.0 * rng_.uniform() - 1.0) * std::numbers::pi;
    p.q_vehicle_target =
        (Eigen::Quaterniond(Eigen::AngleAxisd(roll, axis)) * p.q_vehicle_target).normalized();
    p.t_vehicle_target_m = pattern_v - p.q_vehicle_target * c;
  }
}

}  // namespace ssl::tracking
