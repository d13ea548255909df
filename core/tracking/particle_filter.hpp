// ParticleFilter: the target tracker, a particle filter over the target's pose in the vehicle
// frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "base/result.hpp"
#include "geometry/camera_model.hpp"
#include "geometry/landmark_pose.hpp"
#include "target/landmark.hpp"
#include "target/target.hpp"
#include "tracking/landmark_likelihood.hpp"
#include "tracking/motion_delta.hpp"
#include "tracking/random.hpp"
#include "tracking/target_projector.hpp"
#include "tracking/track_estimate.hpp"
#include "tracking/tracker_config.hpp"

namespace ssl::tracking {

// Frames (see also target_projector.hpp):
//  - vehicle: x forward, y right, z down (NED body frame, as ArduSub and Fossen use);
//  - camera: OpenCV, x right, y down, z forward; T_vehicle_cam maps camera coordinates to
//    vehicle ones (X_vehicle = T_vehicle_cam X_cam);
//  - target: x right, y down on the sheet, z into the sheet, origin at the centroid of the
//    three pattern centres (ssl/target.hpp).
// Each particle is the target's pose in the vehicle frame, as in the paper: a unit
// quaternion q_vehicle_target and the position t_vehicle_target_m of the target origin
// (X_vehicle = R(q) X_target + t). The target does not move in the water but for a small
// random walk; the vehicle does, and predict() applies its motion to every particle.
struct Particle {
  Eigen::Quaterniond q_vehicle_target = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_vehicle_target_m = Eigen::Vector3d::Zero();
};

// What happened, for telemetry (each counter only grows).
struct TrackerCounters {
  std::uint64_t predictions = 0;
  std::uint64_t updates = 0;
  std::uint64_t resamples = 0;
  std::uint64_t initialisations = 0;          // all particles drawn from a pose estimate
  std::uint64_t reinitialisations = 0;        // a fraction redrawn while tracking
  std::uint64_t injections = 0;               // updates followed by an injection
  std::uint64_t confirmations = 0;            // kTentative -> kTracking
  std::uint64_t losses = 0;                   // kTracking -> kLost
  std::uint64_t rejected_motions = 0;         // predict() refused its input
  std::uint64_t rejected_updates = 0;         // update() refused its input (time going backwards)
  std::uint64_t rejected_landmarks = 0;       // non-finite centre, or beyond max_landmarks
  std::uint64_t rejected_pose_estimates = 0;  // not usable to (re)initialise
};

// Use, from one thread (the filter takes no locks and is not thread-safe):
//   auto pf = ParticleFilter::create(config, camera, target, T_vehicle_cam);  // allocates
//   each frame:  pf->predict(motion since the previous frame);
//                pf->update(frame_t_ns, landmarks, estimatePose(landmarks));
//                TrackEstimate e = pf->estimate();   // pose, covariance, ROI hints
// Between frames, predict() may be called several times (IMU at a higher rate); estimate()
// after a predict() gives the ROI hints for the coming frame. predict(), update() and
// estimate() allocate nothing, take no locks and throw nothing on valid input; errors are
// returned as Status (building the message is the only allocation, on that path alone).
// Deterministic: the same config (seed) and the same calls give the same particles.
//
// Life of a track:
//   kNoTarget / kLost --landmarks (any pose estimate)--> kTentative (all particles drawn
//     from the pose estimate: around every P3P candidate in case 3; in cases 1 and 2, one
//     pattern on the bearing of one of up to four landmarks, at the depth its radius gives,
//     facing the camera at any roll, a quarter of them with a pattern of the other role)
//   kTentative --confirm_updates supported updates--> kTracking
//   kTentative --tentative_restart_after_updates unsupported updates with landmarks in a
//     row--> started again from the last of them
//   kTracking / kTentative --no support for loss_timeout_s--> kLost (kNoTarget if it never
//     tracked); support here needs the prediction too (TrackEstimate::num_supported)
//   kTracking / kTentative, after every frame with landmarks: candidate_injection_fraction
//     of the particles redrawn around the frame's P3P candidates near the track, or along
//     the bearing of a landmark whose role the track contradicts; the first P3P candidates
//     of a track give their orientation to half of them.
//   kTracking --pose estimate (case >= reinit_min_case) with two landmarks more than the
//     support, target predicted in view, reinit_after_updates times in a row-->
//     reinit_fraction of the particles redrawn.
//   While no more than one pattern has ever supported the track, each update redraws every
//   particle's roll about the line of sight to the pattern it explains the landmark with
//   (nothing has measured it; see update()).
// Resampling is systematic (one uniform draw, N evenly spaced pointers) when the effective
// sample size falls below resample_ess_fraction.
class ParticleFilter {
 public:
  // Validates the config (validateConfig), the target (validateTarget) and the extrinsics;
  // allocates every buffer (particles, weights, their resampling copies, per-particle
  // association scratch).
  static Result<ParticleFilter> create(const TrackerConfig& config,
                                       const geometry::CameraModel& camera,
                                       const TargetGeometry& target,
                                       const Eigen::Isometry3d& T_vehicle_cam);

  ParticleFilter(ParticleFilter&&) noexcept = default;
  ParticleFilter& operator=(ParticleFilter&&) noexcept = default;
  ParticleFilter(const ParticleFilter&) = delete;
  ParticleFilter& operator=(const ParticleFilter&) = delete;
  ~ParticleFilter() = default;

  // Moves every particle by the vehicle's motion, with the motion's noise and the target's
  // random walk (rotations perturbed on the manifold: small-angle, renormalised). Refused
  // (nothing changes, counted) when dt_s is negative or non-finite, q_prev_curr is not a
  // unit quaternion to 1e-3 or non-finite, or a sigma is negative or non-finite.
  Status predict(const MotionDelta& motion);

  // Weighs the particles by the frame's landmarks (LandmarkLikelihood: every landmark tried
  // against every pattern, roles and radii as evidence, misses and false landmarks in the
  // model), resamples, and runs the life of the track above. `pose` is estimatePose() of the
  // same landmarks; it is used only to (re)initialise. Zero landmarks is a valid frame (how
  // loss is detected). Landmarks with a non-finite centre are skipped and counted; beyond
  // max_landmarks, the lowest scores are dropped (counted). Refused when t_ns is before the
  // previous update's.
  Status update(std::int64_t t_ns, const LandmarkList& landmarks,
                const geometry::PoseEstimate& pose);

  // The estimate of the current particles (see TrackEstimate). Costs about as much as an
  // update (it projects every particle for the ROI hints); allocates nothing.
  void estimate(TrackEstimate& out) const noexcept;
  [[nodiscard]] TrackEstimate estimate() const noexcept {
    TrackEstimate e;
    estimate(e);
    return e;
  }

  // Back to kNoTarget (the PRNG keeps its state; counters are kept).
  void reset() noexcept;

  [[nodiscard]] TrackStatus status() const noexcept { return status_; }
  [[nodiscard]] const TrackerCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const TrackerConfig& config() const noexcept { return config_; }
  [[nodiscard]] const TargetProjector& projector() const noexcept { return projector_; }
  // The particles and their normalised weights (for tests and telemetry).
  [[nodiscard]] std::span<const Particle> particles() const noexcept { return particles_; }
  [[nodiscard]] std::span<const double> weights() const noexcept { return weights_; }

 private:
  ParticleFilter(const TrackerConfig& config, TargetProjector projector,
                 const LandmarkLikelihood& likelihood);

  // Copies the usable landmarks into obs_; returns how many were rejected.
  void prepareObservations(const LandmarkList& landmarks);
  [[nodiscard]] bool poseUsable(const geometry::PoseEstimate& pose) const noexcept;
  // Redraws the particles selected by `fraction` (1: all) around the pose estimate; all
  // weights become uniform.
  void drawFromPose(const geometry::PoseEstimate& pose, double fraction) noexcept;
  // Draws around every P3P candidate, or (gated) those within 10% of the range of the
  // mean position; orientation_only: the particle keeps its large pattern's position. False
  // when no candidate qualified (nothing drawn).
  bool drawAroundCandidates(const geometry::PoseEstimate& pose, double fraction, bool gated,
                            bool orientation_only) noexcept;
  // After a frame's update: the first P3P candidates of a track give their orientation to
  // half the particles; later, candidate_injection_fraction of them are redrawn from the
  // frame's pose estimate (gated candidates, or bearing and range on a role conflict).
  void inject(const geometry::PoseEstimate& pose) noexcept;
  // only_anchor >= 0: draws on that observation only.
  void drawAlongBearing(const geometry::PoseEstimate& pose, double fraction,
                        int only_anchor = -1) noexcept;
  // The first landmark (index in obs_, among the first LandmarkLikelihood::kAssociated) with
  // a known role that the particles explain with patterns of the other role, or -1.
  [[nodiscard]] int roleConflict() const noexcept;
  [[nodiscard]] bool selected(int k, double fraction) const noexcept;
  // Multiplies the weights by the likelihood of obs_ and normalises them; fills the
  // per-pattern support posterior and the prior probability that the target is in view.
  void weigh() noexcept;
  void normalise() noexcept;
  // Redraws each particle's roll about the line of sight to the pattern it explains this
  // frame's landmark with, uniformly, keeping that pattern where it is (see update()).
  void spreadRoll() noexcept;
  void resampleSystematic() noexcept;
  // q Exp(omega) with the small-angle map, renormalised.
  static Eigen::Quaterniond perturb(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega);

  TrackerConfig config_;
  TargetProjector projector_;
  LandmarkLikelihood likelihood_;
  Rng rng_;

  std::vector<Particle> particles_;
  std::vector<Particle> scratch_particles_;      // resampling target, swapped with particles_
  std::vector<double> log_weights_;              // unnormalised, max 0 after normalise()
  std::vector<double> weights_;                  // normalised
  std::vector<std::array<double, 3>> detected_;  // per particle: P(pattern i was detected)
  std::vector<LandmarkLikelihood::BestPattern> best_pattern_;  // per particle and landmark
  // Per particle, the patterns' predicted centres and radii of the last weigh() (what the
  // ROI hints need), and their weighted sums under the posterior: estimate() uses the sums
  // while no predict() or roll redraw has moved the particles since (saves a projection of
  // every particle; resampling keeps the sums, and the few particles injected after the
  // weighing are left out of the hints on purpose: nothing has vetted them yet).
  struct PatternPixel {
    Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
    double radius_px = 0.0;
    bool projects = false;
  };
  std::vector<std::array<PatternPixel, 3>> pixels_;
  struct RoiSums {
    std::array<double, 3> weight{};
    // Eigen's default constructor leaves coefficients uninitialised: {} is not zero here.
    std::array<Eigen::Vector2d, 3> centre{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                          Eigen::Vector2d::Zero()};
    std::array<double, 3> squared{};
    std::array<double, 3> radius{};
    void add(const std::array<PatternPixel, 3>& px, double w) noexcept;
  };
  // Whether a landmark of this frame lies within kSupportGateRadiusFraction of pattern i's
  // predicted radius of its predicted mean (`prior`: the prediction's sums).
  [[nodiscard]] bool landmarkNearPrediction(const RoiSums& prior, std::size_t i) const noexcept;
  RoiSums roi_sums_{};
  bool roi_sums_valid_ = false;
  ObservationSet obs_{};

  TrackStatus status_ = TrackStatus::kNoTarget;
  bool ever_tracked_ = false;   // a loss of a tentative track goes back to kLost, not kNoTarget
  bool roll_observed_ = false;  // two patterns have supported the track since it started
  bool pose_drawn_ = false;     // particles have been drawn around P3P candidates
  bool has_update_ = false;
  std::int64_t last_update_ns_ = 0;
  std::int64_t last_support_ns_ = 0;
  int num_supported_ = 0;            // patterns the posterior explains with a landmark
  int num_predicted_supported_ = 0;  // ... and 10% of the prediction did (loss, output)
  int tentative_hits_ = 0;
  int tentative_misses_ = 0;  // consecutive unsupported updates with landmarks
  int role_conflict_ = -1;    // roleConflict() of the last update
  int reinit_streak_ = 0;
  double ess_fraction_ = 0.0;
  double prior_in_view_ = 0.0;       // weighted fraction of particles expecting a pattern
  std::array<double, 3> support_{};  // posterior share explaining a landmark, per pattern
  TrackerCounters counters_{};
};

}  // namespace ssl::tracking
