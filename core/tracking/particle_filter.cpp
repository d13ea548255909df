// ParticleFilter: prediction by the vehicle's motion, landmark weighting, resampling, track life.
#include "tracking/particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "tracking/quaternion_mean.hpp"

namespace ssl::tracking {
namespace {

constexpr double kUnitQuaternionTolerance = 1e-3;
// Landmarks a bearing-and-range draw spreads the particles over.
constexpr int kMaxAnchors = 4;
// Injected P3P candidates must lie within this fraction of the range of the mean position.
constexpr double kInjectionGateFraction = 0.1;
// A landmark is in role conflict when this share of the weight explains it with patterns of
// the other role (roleConflict).
constexpr double kRoleConflictShare = 0.9;
// Share of the particles the first P3P candidates of a track get (see inject).
constexpr double kFirstPoseFraction = 0.5;
// A pattern supports the track (loss, TrackEstimate::num_supported) when the posterior
// explains a landmark with it and the prediction gave that explanation at least this share
// of its mass. Not "more than half of the predicted mass": that share is the prior mass
// within a few pixel sigmas of the landmark, and it falls below one half whenever the
// prediction is wider than that in pixels, which it is near the target (measured in the
// closed loop, scenario C: below 1.75 m, with the three landmarks detected within 1-4 px of
// the predicted mean and a prediction 10-14 px wide, the share fell to zero support and the
// controller lost the target 2 m before contact).
constexpr double kSupportMinPredictedShare = 0.1;
// ...or when a landmark lies within this fraction of the pattern's predicted radius of its
// predicted mean (prior weights). Close to the target the prediction's spread in pixels grows
// as 1 / range (the vehicle's unmeasured motion, 0.3 m/s 1-sigma, is 17 px per frame at
// 0.45 m) while the likelihood's gate does not, so the prediction's share within the gate
// falls below 10% with the landmarks detected where predicted (measured, scenario D: three
// landmarks within 10 px of a 20-30 px wide prediction counted as none from 0.40 m, and the
// blind docking began 0.1 m early). Half a radius is the detector's own notion of "the same
// pattern", and far away, where clutter could feed a spreading cloud, it is a few pixels.
constexpr double kSupportGateRadiusFraction = 0.5;

bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

// Rotation vector of a unit quaternion, the shorter way round (Log of SO(3)).
Eigen::Vector3d rotationVector(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // first order; exact to 1e-36 here
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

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

Result<ParticleFilter> ParticleFilter::create(const TrackerConfig& config,
                                              const geometry::CameraModel& camera,
                                              const TargetGeometry& target,
                                              const Eigen::Isometry3d& T_vehicle_cam) {
  if (const auto bad = validateConfig(config)) return Error{"tracker config: " + *bad};
  auto projector = TargetProjector::create(camera, target, T_vehicle_cam, config);
  if (!projector) return projector.error().withContext("tracker");
  const geometry::CameraIntrinsics& in = camera.intrinsics();
  const LandmarkLikelihood likelihood(config, in.width, in.height);
  return ParticleFilter(config, std::move(*projector), likelihood);
}

ParticleFilter::ParticleFilter(const TrackerConfig& config, TargetProjector projector,
                               const LandmarkLikelihood& likelihood)
    : config_(config),
      projector_(std::move(projector)),
      likelihood_(likelihood),
      rng_(config.seed) {
  const auto n = static_cast<std::size_t>(config.num_particles);
  particles_.resize(n);
  scratch_particles_.resize(n);
  log_weights_.assign(n, 0.0);
  weights_.assign(n, 1.0 / static_cast<double>(n));
  detected_.resize(n);
  best_pattern_.resize(n);
  pixels_.resize(n);
}

void ParticleFilter::reset() noexcept {
  status_ = TrackStatus::kNoTarget;
  roi_sums_valid_ = false;
  ever_tracked_ = false;
  num_supported_ = 0;
  num_predicted_supported_ = 0;
  tentative_hits_ = 0;
  reinit_streak_ = 0;
  ess_fraction_ = 0.0;
  support_ = {};
}

Eigen::Quaterniond ParticleFilter::perturb(const Eigen::Quaterniond& q,
                                           const Eigen::Vector3d& omega) {
  const Eigen::Quaterniond d(1.0, 0.5 * omega.x(), 0.5 * omega.y(), 0.5 * omega.z());
  return (q * d).normalized();
}

// ---------------------------------------------------------------------------------------
// Prediction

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

// ---------------------------------------------------------------------------------------
// Update

void ParticleFilter::prepareObservations(const LandmarkList& landmarks) {
  obs_.count = 0;
  const int n = std::clamp(landmarks.count, 0, LandmarkList::kCapacity);
  // Insertion by score into a fixed array: at most 32 items, no allocation.
  std::array<const Landmark*, LandmarkList::kCapacity> sorted{};
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Landmark& l = landmarks[i];
    if (!std::isfinite(l.x) || !std::isfinite(l.y)) {
      ++counters_.rejected_landmarks;
      continue;
    }
    int pos = m;
    while (pos > 0 && sorted[static_cast<std::size_t>(pos - 1)]->score < l.score) {
      sorted[static_cast<std::size_t>(pos)] = sorted[static_cast<std::size_t>(pos - 1)];
      --pos;
    }
    sorted[static_cast<std::size_t>(pos)] = &l;
    ++m;
  }
  if (m > config_.max_landmarks) {
    counters_.rejected_landmarks += static_cast<std::uint64_t>(m - config_.max_landmarks);
    m = config_.max_landmarks;
  }
  for (int i = 0; i < m; ++i) {
    const Landmark& l = *sorted[static_cast<std::size_t>(i)];
    Observation& o = obs_.items[static_cast<std::size_t>(i)];
    o.centre_px = Eigen::Vector2d(l.x, l.y);
    o.has_radius = std::isfinite(l.radius_px) && l.radius_px > 0.0F;
    o.log_radius = o.has_radius ? std::log(double{l.radius_px}) : 0.0;
    o.role = l.role;
  }
  obs_.count = m;
}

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

Status ParticleFilter::update(std::int64_t t_ns, const LandmarkList& landmarks,
                              const geometry::PoseEstimate& pose) {
  if (has_update_ && t_ns < last_update_ns_) {
    ++counters_.rejected_updates;
    return Error{"tracker update: t_ns " + std::to_string(t_ns) + " is before the previous " +
                 std::to_string(last_update_ns_)};
  }
  ++counters_.updates;
  has_update_ = true;
  last_update_ns_ = t_ns;
  prepareObservations(landmarks);
  const bool have_pose = obs_.count > 0 && pose.landmark_case > 0;
  const bool usable = have_pose && poseUsable(pose);
  if (have_pose && !usable) ++counters_.rejected_pose_estimates;

  bool started_this_update = false;
  const auto start_track = [&] {
    started_this_update = true;
    drawFromPose(pose, 1.0);
    ++counters_.initialisations;
    status_ = TrackStatus::kTentative;
    roll_observed_ = false;  // set again below if the landmarks show two patterns
    pose_drawn_ = false;     // set by drawFromPose for a case-3 estimate
    tentative_hits_ = 0;
    tentative_misses_ = 0;
    reinit_streak_ = 0;
    last_support_ns_ = t_ns;
    weigh();
  };
  const auto timed_out = [&] {
    return static_cast<double>(t_ns - last_support_ns_) * 1e-9 >= config_.loss_timeout_s;
  };

  switch (status_) {
    case TrackStatus::kNoTarget:
    case TrackStatus::kLost:
      if (usable) {
        start_track();
      } else if (status_ == TrackStatus::kLost) {
        weigh();  // keeps the lost track's particles consistent with what is (not) seen
        num_supported_ = 0;
        num_predicted_supported_ = 0;
      }
      break;
    case TrackStatus::kTentative:
      weigh();
      if (num_predicted_supported_ > 0) last_support_ns_ = t_ns;
      if (num_supported_ > 0) {
        tentative_misses_ = 0;
        if (++tentative_hits_ >= config_.confirm_updates) {
          status_ = TrackStatus::kTracking;
          ever_tracked_ = true;
          ++counters_.confirmations;
        }
      } else if (usable && ++tentative_misses_ >= config_.tentative_restart_after_updates) {
        // What started it was not confirmed by the frames since, and this one offers
        // landmarks: start again from it. Not at the first miss: a missed detection would
        // then throw a real track onto whatever false landmark the frame has. Not by
        // redrawing part of the particles either: newcomers from a false landmark that
        // predict the target too small to be seen pay nothing for the next miss, while the
        // true half pays (1 - d) for it, so one miss could wipe out the true half (measured,
        // 30% misses and one false landmark per frame: restarting at the first miss, tracks
        // took up to 4.5 s to confirm; redrawing half, a seed was seen losing its true half).
        start_track();
      } else if (timed_out()) {
        status_ = ever_tracked_ ? TrackStatus::kLost : TrackStatus::kNoTarget;
      }
      break;
    case TrackStatus::kTracking: {
      weigh();
      const bool reinit_wanted = usable && pose.landmark_case >= config_.reinit_min_case &&
                                 pose.landmark_case >= num_supported_ + 2 && prior_in_view_ > 0.5;
      reinit_streak_ = reinit_wanted ? reinit_streak_ + 1 : 0;
      if (reinit_streak_ >= config_.reinit_after_updates) {
        drawFromPose(pose, config_.reinit_fraction);
        ++counters_.reinitialisations;
        reinit_streak_ = 0;
        weigh();
      }
      if (num_predicted_supported_ > 0) {
        last_support_ns_ = t_ns;
      } else if (timed_out()) {
        status_ = TrackStatus::kLost;
        ++counters_.losses;
      }
      break;
    }
  }

  // While a single pattern has ever supported the track, nothing has measured the target's
  // roll about the line of sight to it, so its posterior is the prior: uniform. Resampling
  // alone would let the particles' rolls drift together (genetic drift; measured: the small
  // patterns' predicted spread fell from 9.4 to 6 px over 5 s at 7 m), and when a second
  // pattern first appears the few particles near it would then decide the range by chance
  // (range jumps of 2-5% of range measured at that moment). Redrawing the roll keeps the
  // ring of hypotheses whole. Each particle turns about the pattern it explains the landmark
  // with (they differ: the same landmark is the large pattern for some, a small one for
  // others), before resampling, while the per-particle association is at hand.
  // Before resampling, while the per-particle associations line up with the particles.
  role_conflict_ = status_ == TrackStatus::kNoTarget ? -1 : roleConflict();
  if (num_supported_ >= 2) roll_observed_ = true;
  if (!roll_observed_ && num_supported_ == 1 &&
      (status_ == TrackStatus::kTracking || status_ == TrackStatus::kTentative)) {
    spreadRoll();
  }
  if (status_ != TrackStatus::kNoTarget && ess_fraction_ < config_.resample_ess_fraction) {
    resampleSystematic();
  }
  // After the weighing, so that newcomers first meet a frame they were not drawn from (drawn
  // from this frame and weighed by it, they would win on the spot: measured, mirror-tilt
  // spikes of 10-30 degrees in the mean).
  if (usable && (status_ == TrackStatus::kTracking || status_ == TrackStatus::kTentative) &&
      !started_this_update) {
    inject(pose);
  }
  return Status::okStatus();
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

void ParticleFilter::weigh() noexcept {
  ProjectedTarget projected;
  double in_view = 0.0;
  RoiSums prior{};  // the prediction's pixels (prior weights), for the support gate
  const std::size_t n = particles_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Particle& p = particles_[k];
    projector_.project(p.q_vehicle_target, p.t_vehicle_target_m, projected);
    const bool expects = projected[0].detect_probability > 0.0 ||
                         projected[1].detect_probability > 0.0 ||
                         projected[2].detect_probability > 0.0;
    if (expects) in_view += weights_[k];  // weights_ still hold the prior here
    log_weights_[k] += likelihood_.logLikelihood(projected, obs_, &detected_[k], &best_pattern_[k]);
    for (std::size_t i = 0; i < 3; ++i) {
      pixels_[k][i] =
          PatternPixel{projected[i].centre_px, projected[i].radius_px, projected[i].projects};
    }
    prior.add(pixels_[k], weights_[k]);
  }
  prior_in_view_ = in_view;
  // Two measures of support. For loss and for the output, the posterior's, but only where
  // the *predicted* particles (prior weights) gave the explanation some mass
  // (kSupportMinPredictedShare): under the posterior alone, any landmark that a few stray
  // particles of a spreading cloud happen to explain counts, and a lost track feeds on
  // clutter (measured: with one false landmark per frame, loss came 3.6-7 s instead of 3 s
  // after the target was removed, or never). For the track's own
  // decisions (confirmation, redraws, roll), the posterior share: what the particles now
  // say, which is what they were tuned on (measured: the prior share there broke the
  // search-and-home sequences, worst 5.4% of range clean and far beyond 10% with clutter).
  std::array<double, 3> predicted{};
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < 3; ++i) predicted[i] += weights_[k] * detected_[k][i];
  }
  normalise();
  support_ = {};
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < 3; ++i) support_[i] += weights_[k] * detected_[k][i];
  }
  num_supported_ = 0;
  num_predicted_supported_ = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    num_supported_ += support_[i] > 0.5 ? 1 : 0;
    num_predicted_supported_ += support_[i] > 0.5 && (predicted[i] >= kSupportMinPredictedShare ||
                                                      landmarkNearPrediction(prior, i))
                                    ? 1
                                    : 0;
  }
  roi_sums_ = RoiSums{};
  for (std::size_t k = 0; k < n; ++k) roi_sums_.add(pixels_[k], weights_[k]);
  roi_sums_valid_ = true;
}

bool ParticleFilter::landmarkNearPrediction(const RoiSums& prior, std::size_t i) const noexcept {
  if (!(prior.weight[i] > 0.0)) return false;
  const Eigen::Vector2d mean = prior.centre[i] / prior.weight[i];
  const double gate = kSupportGateRadiusFraction * prior.radius[i] / prior.weight[i];
  for (int j = 0; j < obs_.count; ++j) {
    if ((obs_.items[static_cast<std::size_t>(j)].centre_px - mean).norm() <= gate) return true;
  }
  return false;
}

void ParticleFilter::RoiSums::add(const std::array<PatternPixel, 3>& px, double w) noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!px[i].projects) continue;
    weight[i] += w;
    centre[i] += w * px[i].centre_px;
    squared[i] += w * px[i].centre_px.squaredNorm();
    radius[i] += w * px[i].radius_px;
  }
}

void ParticleFilter::normalise() noexcept {
  const double max_lw = *std::max_element(log_weights_.begin(), log_weights_.end());
  double sum = 0.0;
  for (std::size_t k = 0; k < log_weights_.size(); ++k) {
    log_weights_[k] -= max_lw;  // keeps them bounded; the best is 0, so sum >= 1
    weights_[k] = std::exp(log_weights_[k]);
    sum += weights_[k];
  }
  double sum_sq = 0.0;
  for (double& w : weights_) {
    w /= sum;
    sum_sq += w * w;
  }
  ess_fraction_ = 1.0 / (sum_sq * static_cast<double>(weights_.size()));
}

void ParticleFilter::resampleSystematic() noexcept {
  const std::size_t n = particles_.size();
  const double step = 1.0 / static_cast<double>(n);
  double pointer = rng_.uniform() * step;
  double cumulative = weights_[0];
  std::size_t src = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (pointer > cumulative && src + 1 < n) cumulative += weights_[++src];
    scratch_particles_[k] = particles_[src];
    pointer += step;
  }
  std::swap(particles_, scratch_particles_);  // swaps the buffers, allocates nothing
  std::fill(log_weights_.begin(), log_weights_.end(), 0.0);
  std::fill(weights_.begin(), weights_.end(), step);
  ++counters_.resamples;
}

// ---------------------------------------------------------------------------------------
// (Re)initialisation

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

// ---------------------------------------------------------------------------------------
// Estimate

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
