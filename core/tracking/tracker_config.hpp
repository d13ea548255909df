// TrackerConfig: every parameter of the particle filter, with units, meaning and defaults.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace ssl::tracking {

struct TrackerConfig {
  // --- Size and reproducibility ---------------------------------------------------------
  // Particles, fixed at create(). Cost is linear (tracker-bench: step time per count).
  int num_particles = 1000;
  // PRNG seed: the same seed and inputs give the same particles (random.hpp says how far).
  std::uint64_t seed = 1;

  // --- Measurement model (per frame; see landmark_likelihood.hpp) -----------------------
  // 1-sigma of a landmark centre about its predicted pixel (px). Larger than the detector's
  // ~0.5 px on purpose: it also absorbs what the motion model gets wrong in one step, and a
  // likelihood much sharper than the particle spacing starves the filter (measured, 32 seeds:
  // at 1.0 px the moved-target sequence lost the target for up to 3 s).
  double pixel_sigma_px = 1.5;
  // 1-sigma of log(measured radius / predicted radius): 7% relative, the detector's typical
  // 5% (geometry/landmark_pose.hpp) with a margin. A lone large pattern's range rests on it:
  // measured on the search-and-home sequence (8 seeds), 0.10 gave a worst position error of
  // 5.2% of range (at 8 m, where the large pattern's radius is all there is) against 2.9%,
  // the other sequences within their seed-to-seed noise.
  double radius_log_sigma = 0.07;
  // 1-sigma of a landmark's outline shape about the predicted one: the Frobenius distance of
  // their axes matrices, each over its own major axis, over sqrt(2) (outline_ellipse.hpp's
  // measure, on shapes only: the size is radius_log_sigma's). The outline is the only per-frame
  // evidence of the target's tilt when fewer than three patterns are seen (the last metre,
  // steep views): a circle's image fixes its plane up to a reflection (circle_pose.hpp), so
  // with it the particles' tilt follows the data instead of the initial draw. A factor with
  // peak 1 on r_ij (a penalty for a shape that disagrees, not a reward for one that agrees),
  // so detection, support and clutter keep the balance they were tuned with. 0.08: about 3
  // times the detector's RMS shape error on rendered 1-4 m, 0-60 degree targets (0.020 clean,
  // 0.015 blurred 1.5 px, 0.028 murky, worst single outline 0.10: circle_pose_quality_test's
  // DetectorOutlineShapeError), so a blurred or turbid outline is down-weighted, not vetoed.
  // 0 turns the term off (landmarks without a measured minor axis never use it), and 0 is
  // the default: on in the closed loop (0.08), scenario E (false targets) failed seeds 1 and 3
  // (14-16 s in ALIGN on a distractor, the real target never reached; off: HOME on it at 40 s),
  // a cause not found yet, so the term ships off and measured (docs/measurements.md, One and
  // two patterns). Outlines that reach the frame's edge are never used (a cut pattern's).
  double outline_sigma = 0.0;
  // Probability that a pattern predicted detectable is detected (the rest are misses).
  double detection_probability = 0.8;
  // Expected number of false landmarks per frame, spread uniformly over the image.
  double false_landmarks_per_frame = 1.0;
  // Probability that a landmark's large/small role is the wrong one (kUnknown carries no
  // role information).
  double role_error_probability = 0.1;
  // Patterns predicted smaller than this (apparent outer radius, px) or seen at more than
  // max_view_angle_rad from their normal are marginally detectable: their detection
  // probability is detection_probability times marginal_detectability; it ramps up to full
  // at 1.5 times the radius. Why not 0: a detection there must still count as support, and
  // a miss must not cost much. With a steep detectability curve, whether a marginal pattern
  // was seen becomes strong evidence on range (seen: closer; missed: farther), and any
  // mismatch with the real detector's curve becomes a range bias; 0.5 keeps that evidence
  // within a factor 2 (measured on the search-and-home sequence: 0.05 gave range errors of
  // ~5% at the 6 m where the small patterns appear).
  double min_detectable_radius_px = 4.0;
  double max_view_angle_rad = 1.3;  // ~75 degrees
  double marginal_detectability = 0.5;
  // Pattern centres this close to the image border (px) are not expected.
  double edge_margin_px = 2.0;
  // At most this many landmarks of a frame are used (the highest scores), <= 32.
  int max_landmarks = 16;

  // --- Motion model ---------------------------------------------------------------------
  // The target drifts (paper anchored in current): a random walk of its position (m per
  // sqrt(s)) and orientation (rad per sqrt(s)), added to the vehicle motion's own noise.
  // Heavy-tailed in position: each step, each particle walks with the manoeuvre sigma with
  // probability target_manoeuvre_fraction, else with the small one, so that a still target
  // is averaged over many frames while some particles can follow a target being moved.
  // The rotation walk is kept below the rate at which the view of the target changes while
  // the vehicle moves past it (0.3 m/s at 3 m: 0.56 degrees per frame at 10 Hz): at 0.05
  // rad/sqrt(s) (0.9 degrees per frame) the mirror tilt of the P3P ambiguity could turn with
  // the view and stay as likely as the truth (measured on 32 seeds of the P3P sequence, with
  // the injection below at 5% weight: worst 26 frames of motion to resolve it at 0.05, 9 at
  // 0.02; with the full-weight injection too, 5).
  double target_position_walk_m_per_sqrt_s = 0.03;
  double target_manoeuvre_walk_m_per_sqrt_s = 0.3;
  double target_manoeuvre_fraction = 0.1;
  double target_rotation_walk_rad_per_sqrt_s = 0.02;
  // --- Resampling, loss, (re)initialisation ---------------------------------------------
  // Systematic resampling when the effective sample size falls below this fraction of the
  // particle count.
  double resample_ess_fraction = 0.5;
  // Loss is declared when no pattern has been supported by a landmark for this long (s).
  double loss_timeout_s = 3.0;
  // While tracking, when the frame's pose estimate rests on at least two landmarks more than
  // the filter's estimate is supported by (a target that jumped: support 0 against a pair or a
  // triple; or a track locked on a wrong pose), with the target predicted in view, for this
  // many consecutive updates, a fraction of the particles is redrawn from that pose estimate.
  // Only pose estimates resting on at least reinit_min_case landmarks (geometry's
  // landmark_case) do this: one lone landmark is too often a false one, and would pull the
  // track onto clutter after the target has gone. Why "two more": with misses and a false
  // landmark per frame, a triple of two true and one false landmarks against a support of two
  // is common and means nothing (measured: with "one more", 5 of 8 seeds of the search-and-
  // home sequence at 30% misses and one false landmark per frame went beyond 10% of range,
  // one redrawing a good track 10 times in 25 s; with "two more", none).
  int reinit_after_updates = 2;
  double reinit_fraction = 0.5;
  int reinit_min_case = 2;
  // After every frame with P3P candidates (case 3), while tracking, this fraction of the
  // particles is redrawn around the candidates near the mean position (a gate of 10% of the
  // range). A particle filter keeps only the hypotheses it has: one that settled on the
  // mirror tilt of the P3P ambiguity (which explains the centres almost as well while the
  // vehicle is still) would otherwise never meet the true one again (measured: 1 seed of 8
  // still 16 degrees off after 3 s of motion without it, having started at 39). After the weighing,
  // so that the newcomers first meet a frame they were not drawn from (weighed by the frame they
  // came from, they won on the spot: mirror spikes of 10-30 degrees in the mean); with full weight,
  // so that they survive resampling and several frames of evidence can build up for them (entering
  // with 5% of the weight they had to win within one frame: worst 9 frames of motion over 32 seeds
  // at a 0.02 rotation walk, against 5). Cost: ~1% of the weight on the wrong tilt.
  double candidate_injection_fraction = 0.01;
  // A new track (from kNoTarget or kLost, any landmark_case >= 1) is kTentative until this
  // many later updates have supported it; after tentative_restart_after_updates updates in a
  // row with landmarks but without support it starts again from the last of them, so a
  // false landmark does not become a target and one missed detection does not throw a real
  // one away.
  int confirm_updates = 3;
  int tentative_restart_after_updates = 2;
  // Initial spread around a pose estimate: range sigma is the estimate's range_sigma_m, but
  // at least this fraction of the range; lateral sigma as an angle about the camera (rad).
  double init_range_sigma_fraction = 0.03;
  double init_lateral_sigma_rad = 0.005;
  // Rotation sigma about each pose candidate (case 3, rad).
  double init_rotation_sigma_rad = 0.05;
  // Cases 1 and 2 (bearing and range only): the target is drawn facing the camera, tilted
  // by this sigma about both axes across the line of sight (rad); its roll about the line
  // of sight is uniform.
  double init_tilt_sigma_rad = 0.35;

  // --- Output ---------------------------------------------------------------------------
  // Confidence falls to exp(-1/2) when the position spread (1-sigma, RMS of the axes)
  // reaches this fraction of the range (see TrackEstimate::confidence).
  double confidence_relative_sigma = 0.05;
};

// Checks every field; returns a message naming the first offending one (e.g.
// "num_particles: must be in [1, 1000000], got 0") or nothing when the config is valid.
std::optional<std::string> validateConfig(const TrackerConfig& config);

}  // namespace ssl::tracking
