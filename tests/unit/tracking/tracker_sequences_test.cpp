// Tracker on synthetic sequences (issue 4): search and homing, misses and false landmarks, the
// P3P mirror ambiguity, a moved target, loss and reacquisition, ROI hints. Every figure the
// assertions check is printed as a "[tracker]" line.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include "synthetic_scene.hpp"

namespace ssl::tracking {
namespace {

using testing::DetectionModel;
using testing::FrameRecord;
using testing::kDeg;
using testing::Scene;

constexpr double kRateHz = 10.0;

// The paper's search and homing: spinning at 20 deg/s until the target (8 m away) is centred,
// then approaching to a 2 m stand-off with some sway, heave and yaw.
Eigen::Isometry3d searchAndHome(double t) {
  const double yaw =
      t < 3.5 ? -70.0 * kDeg + 20.0 * kDeg * t : 5.0 * kDeg * std::sin(0.5 * (t - 3.5));
  const double x = 2.0 + 0.4 * std::clamp(t - 4.0, 0.0, 15.0);
  const double y = t < 4.0 ? 0.0 : 0.1 * std::sin(0.7 * (t - 4.0));
  const double z = 2.0 + (t < 4.0 ? 0.0 : 0.1 * std::sin(0.5 * (t - 4.0)));
  return testing::vehiclePose({x, y, z}, yaw);
}

// Upright, turned 15 degrees away from facing the vehicle's approach.
Eigen::Isometry3d staticTarget(double) {
  return testing::targetPose({10.0, 0.0, 2.0}, 0.0, 15.0 * kDeg);
}

bool always(double) { return true; }

TrackerConfig tunedConfig() {
  TrackerConfig config;
  if (const char* v = std::getenv("PX")) config.pixel_sigma_px = std::atof(v);
  if (const char* v = std::getenv("RS")) config.radius_log_sigma = std::atof(v);
  if (const char* v = std::getenv("RW")) config.target_rotation_walk_rad_per_sqrt_s = std::atof(v);
  if (const char* v = std::getenv("PW")) config.target_position_walk_m_per_sqrt_s = std::atof(v);
  if (const char* v = std::getenv("MW")) config.target_manoeuvre_walk_m_per_sqrt_s = std::atof(v);
  if (const char* v = std::getenv("MF")) config.target_manoeuvre_fraction = std::atof(v);
  if (const char* v = std::getenv("FL")) config.marginal_detectability = std::atof(v);
  if (const char* v = std::getenv("IW")) config.candidate_injection_weight = std::atof(v);
  if (const char* v = std::getenv("IF")) config.candidate_injection_fraction = std::atof(v);
  return config;
}

struct ErrorStats {
  double max_rel = 0.0;
  double mean_rel = 0.0;
  double worst_t_s = 0.0;
  int frames = 0;
  int not_tracking = 0;  // frames in the window whose status was not kTracking
};

ErrorStats errorsBetween(const std::vector<FrameRecord>& rec, double from_s, double to_s) {
  ErrorStats s;
  double sum = 0.0;
  for (const FrameRecord& r : rec) {
    if (r.t_s < from_s - 1e-9 || r.t_s > to_s + 1e-9) continue;
    ++s.frames;
    if (r.status != TrackStatus::kTracking) ++s.not_tracking;
    const double rel = r.position_error_m / r.range_m;
    if (rel > s.max_rel) {
      s.max_rel = rel;
      s.worst_t_s = r.t_s;
    }
    sum += rel;
  }
  s.mean_rel = s.frames > 0 ? sum / s.frames : 0.0;
  return s;
}

double firstLandmarkTime(const std::vector<FrameRecord>& rec) {
  for (const FrameRecord& r : rec) {
    if (r.num_landmarks > 0 && r.num_visible > 0) return r.t_s;
  }
  return 1e9;
}

// Convergence: 2 s (20 frames) after the first landmark of the target.
constexpr double kConvergenceS = 2.0;
constexpr int kSeeds = 8;
const int kSeedsEnv = std::getenv("SEEDS") ? std::atoi(std::getenv("SEEDS")) : kSeeds;

void runSearchAndHome(const DetectionModel& det, double max_rel_error, const char* name) {
  double worst = 0.0;
  double mean = 0.0;
  double worst_tracking_time = 0.0;
  for (int seed = 1; seed <= kSeedsEnv; ++seed) {
    TrackerConfig config = tunedConfig();
    config.seed = static_cast<std::uint64_t>(seed);
    Scene scene(config, det, static_cast<std::uint64_t>(100 + seed));
    const auto rec = scene.run(25.0, kRateHz, searchAndHome, staticTarget, always);
    EXPECT_EQ(scene.call_errors, 0);
    if (const char* v = std::getenv("DUMP_SEED"); v && std::atoi(v) == seed) {
      for (const FrameRecord& r : rec) {
        if (r.t_s < std::atof(std::getenv("DUMP_FROM")) ||
            r.t_s > std::atof(std::getenv("DUMP_TO")))
          continue;
        std::printf(
            "t %.1f st %d vis %d lm %d case %d err %.3f rerr %.3f range %.2f rot %.1f sup %d conf "
            "%.2f init %d re %d\n",
            r.t_s, static_cast<int>(r.status), r.num_visible, r.num_landmarks, r.landmark_case,
            r.position_error_m, r.range_error_m, r.range_m, r.rotation_error_rad / kDeg,
            r.num_supported, r.confidence, r.initialisations, r.reinitialisations);
      }
      const auto& c = scene.filter().counters();
      std::printf("init %d reinit %d\n", static_cast<int>(c.initialisations),
                  static_cast<int>(c.reinitialisations));
    }
    const double t0 = firstLandmarkTime(rec);
    ASSERT_LT(t0, 3.0) << "the target never came into view";
    const ErrorStats s = errorsBetween(rec, t0 + kConvergenceS, 25.0);
    EXPECT_LT(s.max_rel, max_rel_error) << name << " seed " << seed << " at t = " << s.worst_t_s;
    EXPECT_EQ(s.not_tracking, 0) << name << " seed " << seed;
    double t_tracking = 1e9;
    for (const FrameRecord& r : rec) {
      if (r.status == TrackStatus::kTracking) {
        t_tracking = r.t_s;
        break;
      }
    }
    worst_tracking_time = std::max(worst_tracking_time, t_tracking - t0);
    worst = std::max(worst, s.max_rel);
    mean += s.mean_rel / kSeeds;
    std::printf(
        "[tracker] %s seed %d: first landmark %.1f s, tracking after %.1f s, "
        "max error %.2f%% of range (t = %.1f s), mean %.2f%%\n",
        name, seed, t0, t_tracking - t0, 100 * s.max_rel, s.worst_t_s, 100 * s.mean_rel);
  }
  std::printf(
      "[tracker] %s over %d seeds, from %.0f s after the first landmark: worst %.2f%%, "
      "mean %.2f%% of range; confirmed within %.1f s\n",
      name, kSeeds, kConvergenceS, 100 * worst, 100 * mean, worst_tracking_time);
}

TEST(TrackerSequences, SearchAndHomeStaticTarget) {
  runSearchAndHome(DetectionModel{}, 0.05, "search-home clean");
}

TEST(TrackerSequences, SearchAndHomeMissesAndFalseLandmarks) {
  DetectionModel det;
  det.miss_probability = 0.3;
  det.false_per_frame = 1;
  if (const char* v = std::getenv("GMISS")) det.miss_probability = std::atof(v);
  if (const char* v = std::getenv("GFALSE")) det.false_per_frame = std::atoi(v);
  runSearchAndHome(det, 0.10, "search-home 30% missed + 1 false");
}

// The paper's Fig. 5: during the 2 m stand-off the target is moved 0.5 m left, then 0.5 m
// right of its start, then back. `ramp_s` is how long each move takes (0: a jump).
struct MovedTarget {
  double ramp_s = 1.0;
  // Move k starts at starts[k] from offsets[k] to offsets[k + 1] (world y, m).
  std::array<double, 3> starts{3.0, 8.0, 14.0};
  std::array<double, 4> offsets{0.0, -0.5, 0.5, 0.0};

  double lateral(double t) const {
    double y = offsets[0];
    for (std::size_t k = 0; k < starts.size(); ++k) {
      if (t < starts[k]) break;
      const double a =
          ramp_s > 0.0
              ? std::clamp((t - starts[k]) / (ramp_s * std::abs(offsets[k + 1] - offsets[k]) / 0.5),
                           0.0, 1.0)
              : 1.0;
      y = offsets[k] + a * (offsets[k + 1] - offsets[k]);
    }
    return y;
  }
  double moveEnd(std::size_t k) const {
    return starts[k] + ramp_s * std::abs(offsets[k + 1] - offsets[k]) / 0.5;
  }
};

void runMovedTarget(const MovedTarget& move, const char* name) {
  const auto vehicle = [](double) { return testing::vehiclePose({8.0, 0.0, 2.0}, 0.0); };
  const auto target = [&](double t) {
    return testing::targetPose({10.0, move.lateral(t), 2.0}, 0.0, 10.0 * kDeg);
  };
  double worst_lag = 0.0;
  for (int seed = 1; seed <= kSeedsEnv; ++seed) {
    TrackerConfig config = tunedConfig();
    config.seed = static_cast<std::uint64_t>(seed);
    Scene scene(config, DetectionModel{}, static_cast<std::uint64_t>(200 + seed));
    const auto rec = scene.run(18.0, kRateHz, vehicle, target, always);
    EXPECT_EQ(scene.call_errors, 0);
    if (const char* v = std::getenv("DUMP_SEED"); v && std::atoi(v) == seed) {
      for (const FrameRecord& r : rec) {
        std::printf("t %.1f st %d lm %d case %d lat %.3f truth %.3f err %.3f sup %d\n", r.t_s,
                    static_cast<int>(r.status), r.num_landmarks, r.landmark_case,
                    r.estimate_world.y(), r.truth_world.y(), r.position_error_m, r.num_supported);
      }
    }
    for (std::size_t k = 0; k < move.starts.size(); ++k) {
      const double end = move.moveEnd(k);
      const double next = k + 1 < move.starts.size() ? move.starts[k + 1] : 18.0;
      // Lag: from the end of the move until the lateral error stays below 5 cm (10% of the
      // move, 2.5% of the range) up to the next move.
      double settled = end;
      double max_during = 0.0;
      for (const FrameRecord& r : rec) {
        if (r.t_s >= move.starts[k] && r.t_s < next) {
          max_during = std::max(max_during, std::abs(r.lateral_error_m));
        }
        if (r.t_s < end - 1e-9 || r.t_s >= next) continue;
        if (std::abs(r.lateral_error_m) >= 0.05 || r.status != TrackStatus::kTracking) {
          settled = r.t_s + 1.0 / kRateHz;
        }
      }
      const double lag = settled - end;
      worst_lag = std::max(worst_lag, lag);
      EXPECT_LE(lag, 1.0 + 1e-9) << name << " seed " << seed << " move " << k;
      std::printf(
          "[tracker] %s seed %d move %zu (%.1f -> %.1f m): settled %.1f s after it "
          "ended, max lateral error %.3f m\n",
          name, seed, k, move.offsets[k], move.offsets[k + 1], lag, max_during);
    }
  }
  std::printf("[tracker] %s: worst lag over %d seeds %.1f s\n", name, kSeeds, worst_lag);
}

TEST(TrackerSequences, MovedTargetFollowedWithinOneSecond) {
  runMovedTarget(MovedTarget{}, "moved 0.5 m/s");
}

TEST(TrackerSequences, JumpedTargetFollowedWithinOneSecond) {
  MovedTarget jump;
  jump.ramp_s = 0.0;
  runMovedTarget(jump, "jumped");
}

// The P3P mirror ambiguity: a target 3 m ahead turned 35 degrees, seen from a still vehicle
// for 1 s (the two tilts either way explain the three centres almost equally), then the
// vehicle sways sideways at 0.3 m/s, turning to keep the target ahead: the view angle
// changes, which only the true tilt predicts.
TEST(TrackerSequences, P3PAmbiguityResolvedOnceTheVehicleMoves) {
  constexpr double kStill = 1.0;
  const auto vehicle = [](double t) {
    const double y = 0.3 * std::max(0.0, t - kStill);
    return testing::vehiclePose({0.0, y, 0.0}, std::atan2(-y, 3.0));
  };
  const auto target = [](double) { return testing::targetPose({3.0, 0.0, 0.0}, 0.0, 35.0 * kDeg); };
  constexpr double kResolvedRad = 10.0 * kDeg;
  int worst_frames = 0;
  int ambiguous_first_frames = 0;
  for (int seed = 1; seed <= kSeedsEnv; ++seed) {
    TrackerConfig config = tunedConfig();
    config.seed = static_cast<std::uint64_t>(seed);
    Scene scene(config, DetectionModel{}, static_cast<std::uint64_t>(300 + seed));
    // The premise: the first frame's P3P offers the truth and a mirror far from it.
    {
      const Eigen::Isometry3d T_ct =
          testing::forwardCamera().inverse() * vehicle(0.0).inverse() * target(0.0);
      const LandmarkList lm = scene.detect(scene.project(T_ct));
      geometry::PoseEstimate pose;
      ASSERT_TRUE(geometry::estimatePose(scene.camera(), scene.target(), lm, pose).ok());
      double near = 1e9;
      double far = 0.0;
      for (int c = 0; c < pose.num_candidates; ++c) {
        const double a = pose.candidates[static_cast<std::size_t>(c)].q_cam_target.angularDistance(
            Eigen::Quaterniond(T_ct.linear()));
        near = std::min(near, a);
        far = std::max(far, a);
      }
      if (pose.landmark_case == 3 && near < kResolvedRad && far > 40.0 * kDeg)
        ++ambiguous_first_frames;
    }
    const auto rec = scene.run(4.0, kRateHz, vehicle, target, always);
    EXPECT_EQ(scene.call_errors, 0);
    if (const char* v = std::getenv("DUMP_SEED"); v && std::atoi(v) == seed) {
      for (const FrameRecord& r : rec) {
        std::printf("t %.1f st %d lm %d case %d rot %.1f err %.3f sup %d  rv %.1f %.1f %.1f\n",
                    r.t_s, static_cast<int>(r.status), r.num_landmarks, r.landmark_case,
                    r.rotation_error_rad / kDeg, r.position_error_m, r.num_supported,
                    r.rotation_error_target.x() / kDeg, r.rotation_error_target.y() / kDeg,
                    r.rotation_error_target.z() / kDeg);
      }
    }
    // Frames of motion until the rotation error stays below 10 degrees.
    int last_bad = -1;
    int motion_frames = 0;
    double err_still = 0.0;
    for (const FrameRecord& r : rec) {
      if (r.t_s < kStill - 1e-9) {
        err_still = r.rotation_error_rad;
        continue;
      }
      if (r.rotation_error_rad >= kResolvedRad || r.status != TrackStatus::kTracking)
        last_bad = motion_frames;
      ++motion_frames;
    }
    const int frames = last_bad + 1;
    worst_frames = std::max(worst_frames, frames);
    EXPECT_LE(frames, 10) << "seed " << seed;
    std::printf(
        "[tracker] P3P seed %d: rotation error %.1f deg at the end of the still second, "
        "below 10 deg for good after %d frames of motion, final %.1f deg, position %.3f m\n",
        seed, err_still / kDeg, frames, rec.back().rotation_error_rad / kDeg,
        rec.back().position_error_m);
  }
  EXPECT_GE(ambiguous_first_frames, kSeeds / 2) << "the sequence does not exercise the ambiguity";
  std::printf(
      "[tracker] P3P: %d of %d first frames offered both tilts; resolved within %d frames "
      "of motion (worst)\n",
      ambiguous_first_frames, kSeeds, worst_frames);
}

}  // namespace
}  // namespace ssl::tracking
