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
}

void ParticleFilter::reset() noexcept {
  status_ = TrackStatus::kNoTarget;
  ever_tracked_ = false;
  num_supported_ = 0;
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

  const auto start_track = [&] {
    drawFromPose(pose, landmarks, 1.0);
    ++counters_.initialisations;
    status_ = TrackStatus::kTentative;
    roll_observed_ = false;  // set again below if the landmarks show two patterns
    tentative_hits_ = 0;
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
      }
      break;
    case TrackStatus::kTentative:
      weigh();
      if (num_supported_ > 0) {
        last_support_ns_ = t_ns;
        if (++tentative_hits_ >= config_.confirm_updates) {
          status_ = TrackStatus::kTracking;
          ever_tracked_ = true;
          ++counters_.confirmations;
        }
      } else if (usable) {
        start_track();  // what started it was not confirmed: start again from this frame
      } else if (timed_out()) {
        status_ = ever_tracked_ ? TrackStatus::kLost : TrackStatus::kNoTarget;
      }
      break;
    case TrackStatus::kTracking: {
      weigh();
      const bool reinit_wanted = usable && pose.landmark_case >= config_.reinit_min_case &&
                                 pose.landmark_case > num_supported_ && prior_in_view_ > 0.5;
      reinit_streak_ = reinit_wanted ? reinit_streak_ + 1 : 0;
      if (reinit_streak_ >= config_.reinit_after_updates) {
        drawFromPose(pose, landmarks, config_.reinit_fraction);
        ++counters_.reinitialisations;
        reinit_streak_ = 0;
        weigh();
      }
      if (num_supported_ > 0) {
        last_support_ns_ = t_ns;
      } else if (timed_out()) {
        status_ = TrackStatus::kLost;
        ++counters_.losses;
      }
      break;
    }
  }

  if (status_ != TrackStatus::kNoTarget && ess_fraction_ < config_.resample_ess_fraction) {
    resampleSystematic();
  }
  // While a single pattern has ever supported the track, nothing has measured the target's
  // roll about the line of sight to it, so its posterior is the prior: uniform. Resampling
  // alone would let the particles' rolls drift together (genetic drift; measured: the small
  // patterns' predicted spread fell from 9.4 to 6 px over 5 s at 7 m), and when a second
  // pattern first appears the few particles near it would then decide the range by chance
  // (range jumps of 2-4% of range measured at that moment). Redrawing the roll keeps the
  // ring of hypotheses whole.
  if (num_supported_ >= 2) roll_observed_ = true;
  if (!roll_observed_ && num_supported_ == 1 &&
      (status_ == TrackStatus::kTracking || status_ == TrackStatus::kTentative)) {
    std::size_t supported = 0;
    for (std::size_t i = 1; i < 3; ++i) {
      if (support_[i] > support_[supported]) supported = i;
    }
    spreadRoll(supported);
  }
  return Status::okStatus();
}

void ParticleFilter::spreadRoll(std::size_t pattern) noexcept {
  const Eigen::Vector3d camera_v = projector_.T_vehicle_cam().translation();
  const Eigen::Vector3d& c = projector_.target().centre_target_m[pattern];
  for (Particle& p : particles_) {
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
  const std::size_t n = particles_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Particle& p = particles_[k];
    projector_.project(p.q_vehicle_target, p.t_vehicle_target_m, projected);
    const bool expects = projected[0].detect_probability > 0.0 ||
                         projected[1].detect_probability > 0.0 ||
                         projected[2].detect_probability > 0.0;
    if (expects) in_view += weights_[k];  // weights_ still hold the prior here
    log_weights_[k] += likelihood_.logLikelihood(projected, obs_, &detected_[k]);
  }
  prior_in_view_ = in_view;
  normalise();
  support_ = {};
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < 3; ++i) support_[i] += weights_[k] * detected_[k][i];
  }
  num_supported_ = 0;
  for (const double s : support_) num_supported_ += s > 0.5 ? 1 : 0;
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

void ParticleFilter::drawFromPose(const geometry::PoseEstimate& pose, const LandmarkList& landmarks,
                                  double fraction) noexcept {
  if (pose.landmark_case == 3) {
    drawAroundCandidates(pose, fraction);
  } else {
    drawAlongBearing(pose, landmarks, fraction);
  }
  std::fill(log_weights_.begin(), log_weights_.end(), 0.0);
  std::fill(weights_.begin(), weights_.end(), 1.0 / static_cast<double>(weights_.size()));
}

void ParticleFilter::drawAroundCandidates(const geometry::PoseEstimate& pose,
                                          double fraction) noexcept {
  const Eigen::Isometry3d& T_vc = projector_.T_vehicle_cam();
  const Eigen::Quaterniond q_vc(T_vc.linear());
  const int num = pose.num_candidates;
  const bool reorient = fraction < 1.0 && status_ != TrackStatus::kNoTarget;
  const TargetModel& target = projector_.target();
  Eigen::Vector3d c_large = target.centre_target_m[0];
  for (std::size_t i = 0; i < 3; ++i) {
    if (target.role[i] == PatternRole::kLarge) c_large = target.centre_target_m[i];
  }
  int m = 0;
  for (int k = 0; k < static_cast<int>(particles_.size()); ++k) {
    if (!selected(k, fraction)) continue;
    // Every candidate gets an equal share: the likelihood, not the single-frame ranking,
    // decides between them (the ranking is often wrong for the P3P mirror solutions).
    const int idx = m++;
    const geometry::PoseCandidate& c = pose.candidates[static_cast<std::size_t>(idx % num)];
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
    const double sr = config_.init_rotation_sigma_rad;
    const Eigen::Quaterniond q_cam =
        perturb(c.q_cam_target, sr * Eigen::Vector3d(rng_.normal(), rng_.normal(), rng_.normal()));
    Particle& p = particles_[static_cast<std::size_t>(k)];
    const Eigen::Quaterniond q_new = (q_vc * q_cam).normalized();
    if (reorient && ((idx / num) & 1) != 0) {
      // Half of a partial redraw keeps where this particle had the large pattern and takes
      // only the candidate's orientation. Why: the track's range often rests on many frames
      // of the large pattern's radius, and is better than one P3P solve on small patterns
      // first seen a few pixels wide (measured: the plain redraw moved a 1% range error
      // to 5% at 6.6 m on the search-and-home sequence).
      const Eigen::Vector3d large_v = p.t_vehicle_target_m + p.q_vehicle_target * c_large;
      p.t_vehicle_target_m = large_v - q_new * c_large;
    } else {
      p.t_vehicle_target_m = T_vc * t_cam;
    }
    p.q_vehicle_target = q_new;
  }
}

void ParticleFilter::drawAlongBearing(const geometry::PoseEstimate& pose,
                                      const LandmarkList& landmarks, double fraction) noexcept {
  // The anchor: the strongest landmark with a known role, else the strongest (as
  // estimatePose chooses). Each particle puts one pattern of that role (any pattern when the
  // role is unknown) on the landmark's bearing, at the depth its apparent radius gives for
  // that pattern (fx R / depth, the likelihood's own radius model), so every particle
  // explains the anchor; the other landmarks and later frames sort out the rest.
  const Landmark* anchor = nullptr;
  for (const Landmark& l : landmarks) {
    if (!std::isfinite(l.x) || !std::isfinite(l.y)) continue;
    const bool known = l.role != LandmarkRole::kUnknown;
    const bool anchor_known = anchor != nullptr && anchor->role != LandmarkRole::kUnknown;
    if (anchor == nullptr || (known && !anchor_known) ||
        (known == anchor_known && l.score > anchor->score)) {
      anchor = &l;
    }
  }
  Eigen::Vector3d b = pose.bearing_cam;
  if (anchor != nullptr) {
    if (const auto u = projector_.camera().unproject({anchor->x, anchor->y})) b = *u;
  }
  const TargetModel& target = projector_.target();
  const double fx = projector_.camera().intrinsics().fx;
  const bool radius_known = anchor != nullptr && std::isfinite(anchor->radius_px) &&
                            anchor->radius_px > 0.0F && b.z() > 1e-3;
  std::array<int, 3> pattern_idx{};
  std::array<double, 3> pattern_range{};
  int num_idx = 0;
  const LandmarkRole role = anchor != nullptr ? anchor->role : LandmarkRole::kUnknown;
  for (int i = 0; i < 3; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const bool is_large = target.role[ui] == PatternRole::kLarge;
    const bool fits = role == LandmarkRole::kUnknown || (role == LandmarkRole::kLarge) == is_large;
    if (!fits) continue;
    const auto slot = static_cast<std::size_t>(num_idx++);
    pattern_idx[slot] = i;
    pattern_range[slot] =
        radius_known ? fx * target.radius_m[ui] / double{anchor->radius_px} / b.z() : pose.range_m;
  }
  if (num_idx == 0) {  // unreachable with a valid target (one large, two small)
    pattern_idx[0] = 0;
    pattern_range[0] = pose.range_m;
    num_idx = 1;
  }
  const double sigma_range_rel =
      std::max(config_.init_range_sigma_fraction, pose.range_sigma_m / pose.range_m);

  // Facing the camera: target z (into the sheet) along the bearing, target y (down on the
  // sheet) as close as possible to the vehicle's down.
  const Eigen::Matrix3d& R_cv = projector_.R_cam_vehicle();
  const Eigen::Vector3d down_cam = R_cv.col(2);
  Eigen::Vector3d y_axis = down_cam - down_cam.dot(b) * b;
  if (y_axis.norm() < 1e-6) {
    Eigen::Vector3d e2;
    perpendicularBasis(b, y_axis, e2);
  }
  y_axis.normalize();
  Eigen::Matrix3d R_face;
  R_face.col(2) = b;
  R_face.col(1) = y_axis;
  R_face.col(0) = y_axis.cross(b);
  Eigen::Vector3d e1;
  Eigen::Vector3d e2;
  perpendicularBasis(b, e1, e2);

  const double sigma_lat = config_.init_lateral_sigma_rad;
  const double sigma_tilt = config_.init_tilt_sigma_rad;
  const Eigen::Isometry3d& T_vc = projector_.T_vehicle_cam();
  const Eigen::Quaterniond q_vc(T_vc.linear());
  int m = 0;
  for (int k = 0; k < static_cast<int>(particles_.size()); ++k) {
    if (!selected(k, fraction)) continue;
    const auto slot = static_cast<std::size_t>(m++ % num_idx);
    const auto pattern = static_cast<std::size_t>(pattern_idx[slot]);
    const double range = pattern_range[slot];
    const double roll = (2.0 * rng_.uniform() - 1.0) * std::numbers::pi;
    const Eigen::Vector3d tilt = sigma_tilt * (e1 * rng_.normal() + e2 * rng_.normal());
    const Eigen::Matrix3d R_cam_target =
        (Eigen::AngleAxisd(roll, b) * expRotation(tilt)).toRotationMatrix() * R_face;
    const double r = range * std::max(0.1, 1.0 + sigma_range_rel * rng_.normal());
    const Eigen::Vector3d dir =
        (b + e1 * (sigma_lat * rng_.normal()) + e2 * (sigma_lat * rng_.normal())).normalized();
    const Eigen::Vector3d anchor_cam = dir * r;
    const Eigen::Vector3d t_cam = anchor_cam - R_cam_target * target.centre_target_m[pattern];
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
  std::array<double, 3> w_px{};
  std::array<Eigen::Vector2d, 3> sum_px{};
  std::array<double, 3> sum_sq_px{};
  std::array<double, 3> sum_radius{};
  for (auto& s : sum_px) s.setZero();
  ProjectedTarget projected;
  for (std::size_t k = 0; k < n; ++k) {
    const Particle& p = particles_[k];
    const double w = weights_[k];
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = p.t_vehicle_target_m - t_mean;
    e.tail<3>() = rotationVector(q_mean_inv * p.q_vehicle_target);
    cov.noalias() += w * e * e.transpose();
    projector_.project(p.q_vehicle_target, p.t_vehicle_target_m, projected);
    for (std::size_t i = 0; i < 3; ++i) {
      if (!projected[i].projects) continue;
      w_px[i] += w;
      sum_px[i] += w * projected[i].centre_px;
      sum_sq_px[i] += w * projected[i].centre_px.squaredNorm();
      sum_radius[i] += w * projected[i].radius_px;
    }
  }
  out.q_vehicle_target = q_mean;
  out.t_vehicle_target_m = t_mean;
  out.covariance = cov;
  out.range_m = t_mean.norm();
  out.num_supported = num_supported_;
  out.ess_fraction = ess_fraction_;
  out.time_since_support_s = static_cast<double>(last_update_ns_ - last_support_ns_) * 1e-9;

  const geometry::CameraIntrinsics& in = projector_.camera().intrinsics();
  for (std::size_t i = 0; i < 3; ++i) {
    RoiHint& h = out.roi[i];
    // Most of the weight must project, or the mean pixel says little.
    if (!(w_px[i] > 0.5)) continue;
    h.centre_px = sum_px[i] / w_px[i];
    const double var = std::max(0.0, sum_sq_px[i] / w_px[i] - h.centre_px.squaredNorm());
    h.sigma_px = std::sqrt(0.5 * var);
    h.radius_px = sum_radius[i] / w_px[i];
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
