// ParticleFilter: construction and update(), the life of a track (the steps are in
// particle_filter_*.cpp: motion, weighing, resampling, initialisation, ambiguity, estimate).
#include "tracking/particle_filter.hpp"

#include <string>
#include <utility>

namespace ssl::tracking {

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

}  // namespace ssl::tracking
