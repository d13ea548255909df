// Tracker on synthetic sequences (issue 4): search and homing, misses and false landmarks, the
// P3P mirror ambiguity, a moved target, loss and reacquisition, ROI hints. Each test runs 8
// seeds (SSL_TRACKER_SEEDS=n runs n, for a wider sweep) and prints the figures its assertions
// check as "[tracker]" lines.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "synthetic_scene.hpp"

namespace ssl::tracking {
namespace {

using testing::DetectionModel;
using testing::FrameRecord;
using testing::kDeg;
using testing::Scene;

constexpr double kRateHz = 10.0;

int numSeeds() {
  const char* v = std::getenv("SSL_TRACKER_SEEDS");
  return v != nullptr && std::atoi(v) > 0 ? std::atoi(v) : 8;
}

TrackerConfig configWithSeed(int seed) {
  TrackerConfig config;  // the defaults: these tests are what they were chosen on
  config.seed = static_cast<std::uint64_t>(seed);
  return config;
}

bool always(double) { return true; }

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

double firstTrackingTime(const std::vector<FrameRecord>& rec, double from_s) {
  for (const FrameRecord& r : rec) {
    if (r.t_s >= from_s - 1e-9 && r.status == TrackStatus::kTracking) return r.t_s;
  }
  return 1e9;
}

// "After convergence": from 2 s (20 frames) after the first landmark of the target on.
constexpr double kConvergenceS = 2.0;

void runSearchAndHome(const DetectionModel& det, double max_rel_error, const char* name) {
  const int seeds = numSeeds();
  double worst = 0.0;
  double mean = 0.0;
  double worst_confirm = 0.0;
  double worst_rot_standoff = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    Scene scene(configWithSeed(seed), det, static_cast<std::uint64_t>(100 + seed));
    const auto rec = scene.run(25.0, kRateHz, searchAndHome, staticTarget, always);
    EXPECT_EQ(scene.call_errors, 0);
    const double t0 = firstLandmarkTime(rec);
    ASSERT_LT(t0, 3.0) << "the target never came into view";
    const ErrorStats s = errorsBetween(rec, t0 + kConvergenceS, 25.0);
    EXPECT_LT(s.max_rel, max_rel_error) << name << " seed " << seed << " at t = " << s.worst_t_s;
    EXPECT_EQ(s.not_tracking, 0) << name << " seed " << seed;
    // Not asserted (the issue sets no goal on it): the rotation error at the 2 m stand-off,
    // where a target turned 15 degrees is seen nearly head-on.
    double rot_standoff = 0.0;
    for (const FrameRecord& r : rec) {
      if (r.t_s >= 20.0) rot_standoff = std::max(rot_standoff, r.rotation_error_rad);
    }
    worst_rot_standoff = std::max(worst_rot_standoff, rot_standoff);
    const double confirm = firstTrackingTime(rec, 0.0) - t0;
    worst_confirm = std::max(worst_confirm, confirm);
    worst = std::max(worst, s.max_rel);
    mean += s.mean_rel / seeds;
    std::printf(
        "[tracker] %s seed %d: confirmed %.1f s after the first landmark, max error "
        "%.2f%% of range (t = %.1f s), mean %.2f%%\n",
        name, seed, confirm, 100 * s.max_rel, s.worst_t_s, 100 * s.mean_rel);
  }
  std::printf(
      "[tracker] %s, %d seeds, from %.0f s after the first landmark: worst %.2f%%, "
      "mean %.2f%% of range; confirmed within %.1f s; rotation error at the 2 m "
      "stand-off up to %.1f deg (not asserted)\n",
      name, seeds, kConvergenceS, 100 * worst, 100 * mean, worst_confirm,
      worst_rot_standoff / kDeg);
}

TEST(TrackerSequences, SearchAndHomeStaticTarget) {
  runSearchAndHome(DetectionModel{}, 0.05, "search-home clean");
}

TEST(TrackerSequences, SearchAndHomeMissesAndFalseLandmarks) {
  DetectionModel det;
  det.miss_probability = 0.3;
  det.false_per_frame = 1;
  runSearchAndHome(det, 0.10, "search-home 30% missed + 1 false");
}

// The ROI hints on the search-and-home sequence (smooth, 10 Hz): the estimate after
// predict(), before the frame's update, must put every detectable pattern inside the
// 100x100 ROI centred on its hint.
TEST(TrackerSequences, RoiHintsHoldThePatterns) {
  const int seeds = numSeeds();
  int checked = 0;
  int inside = 0;
  double worst_offset = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    Scene scene(configWithSeed(seed), DetectionModel{}, static_cast<std::uint64_t>(400 + seed));
    const auto rec = scene.run(25.0, kRateHz, searchAndHome, staticTarget, always);
    for (const FrameRecord& r : rec) {
      if (!r.roi_checked) continue;
      ++checked;
      if (r.roi_all_inside) ++inside;
      worst_offset = std::max(worst_offset, r.roi_max_offset_px);
    }
  }
  ASSERT_GT(checked, seeds * 200);  // the sequence tracks for most of its 251 frames
  const double fraction = static_cast<double>(inside) / checked;
  EXPECT_GE(fraction, 0.99);
  std::printf(
      "[tracker] ROI hints: %d of %d tracked frames (%.2f%%) hold every visible pattern "
      "in its 100x100 ROI; worst offset %.1f px\n",
      inside, checked, 100 * fraction, worst_offset);
}

// The P3P mirror ambiguity: a target 3 m ahead turned 35 degrees, seen from a still vehicle
// for 1 s (the two tilts either way explain the three centres almost equally), then the
// vehicle sways sideways at 0.3 m/s, turning to keep the target ahead: the view angle
// changes, which only the true tilt predicts.
TEST(TrackerSequences, P3PAmbiguityResolvedOnceTheVehicleMoves) {
  constexpr double kStill = 1.0;
  constexpr double kSwayMps = 0.3;
  const auto vehicle = [](double t) {
    const double y = kSwayMps * std::max(0.0, t - kStill);
    return testing::vehiclePose({0.0, y, 0.0}, std::atan2(-y, 3.0));
  };
  const auto target = [](double) { return testing::targetPose({3.0, 0.0, 0.0}, 0.0, 35.0 * kDeg); };
  constexpr double kResolvedRad = 10.0 * kDeg;
  const int seeds = numSeeds();
  int worst_frames = 0;
  int ambiguous_first_frames = 0;
  int wrong_when_still = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    Scene scene(configWithSeed(seed), DetectionModel{}, static_cast<std::uint64_t>(300 + seed));
    // The premise: the first frame's P3P offers the truth and a mirror far from it.
    {
      const Eigen::Isometry3d T_ct =
          testing::forwardCamera().inverse() * vehicle(0.0).inverse() * target(0.0);
      Scene probe(configWithSeed(seed), DetectionModel{}, static_cast<std::uint64_t>(300 + seed));
      const LandmarkList lm = probe.detect(probe.project(T_ct));
      geometry::PoseEstimate pose;
      ASSERT_TRUE(geometry::estimatePose(probe.camera(), probe.target(), lm, pose).ok());
      double near = 1e9;
      double far = 0.0;
      for (int c = 0; c < pose.num_candidates; ++c) {
        const double a = pose.candidates[static_cast<std::size_t>(c)].q_cam_target.angularDistance(
            Eigen::Quaterniond(T_ct.linear()));
        near = std::min(near, a);
        far = std::max(far, a);
      }
      if (pose.landmark_case == 3 && near < kResolvedRad && far > 40.0 * kDeg) {
        ++ambiguous_first_frames;
      }
    }
    const auto rec = scene.run(4.0, kRateHz, vehicle, target, always);
    EXPECT_EQ(scene.call_errors, 0);
    // Frames of motion until the rotation error stays below 10 degrees.
    int last_bad = -1;
    int motion_frames = 0;
    double err_still = 0.0;
    for (const FrameRecord& r : rec) {
      if (r.t_s < kStill - 1e-9) {
        err_still = r.rotation_error_rad;
        continue;
      }
      if (r.rotation_error_rad >= kResolvedRad || r.status != TrackStatus::kTracking) {
        last_bad = motion_frames;
      }
      ++motion_frames;
    }
    if (err_still >= kResolvedRad) ++wrong_when_still;
    const int frames = last_bad + 1;
    worst_frames = std::max(worst_frames, frames);
    EXPECT_LE(frames, 10) << "seed " << seed;
    std::printf(
        "[tracker] P3P seed %d: rotation error %.1f deg when the vehicle starts moving, "
        "below 10 deg for good after %d frames of motion; final %.1f deg, %.3f m\n",
        seed, err_still / kDeg, frames, rec.back().rotation_error_rad / kDeg,
        rec.back().position_error_m);
  }
  EXPECT_GE(ambiguous_first_frames, seeds / 2) << "the sequence does not exercise the ambiguity";
  std::printf(
      "[tracker] P3P: %d of %d first frames offered both tilts; %d tracks were on the "
      "wrong one (> 10 deg) when the vehicle started moving; all below 10 deg within %d "
      "frames of motion\n",
      ambiguous_first_frames, seeds, wrong_when_still, worst_frames);
}

// The paper's Fig. 5: during the 2 m stand-off the target is moved 0.5 m left, then 0.5 m
// right of its start, then back. `ramp_s` is how long a 0.5 m move takes (0: a jump).
struct MovedTarget {
  double ramp_s = 1.0;
  // Move k starts at starts[k] from offsets[k] to offsets[k + 1] (world y, m).
  std::array<double, 3> starts{3.0, 8.0, 14.0};
  std::array<double, 4> offsets{0.0, -0.5, 0.5, 0.0};

  double duration(std::size_t k) const {
    return ramp_s * std::abs(offsets[k + 1] - offsets[k]) / 0.5;
  }
  double lateral(double t) const {
    double y = offsets[0];
    for (std::size_t k = 0; k < starts.size(); ++k) {
      if (t < starts[k]) break;
      const double d = duration(k);
      const double a = d > 0.0 ? std::clamp((t - starts[k]) / d, 0.0, 1.0) : 1.0;
      y = offsets[k] + a * (offsets[k + 1] - offsets[k]);
    }
    return y;
  }
};

void runMovedTarget(const MovedTarget& move, const char* name) {
  const auto vehicle = [](double) { return testing::vehiclePose({8.0, 0.0, 2.0}, 0.0); };
  const auto target = [&](double t) {
    return testing::targetPose({10.0, move.lateral(t), 2.0}, 0.0, 10.0 * kDeg);
  };
  const int seeds = numSeeds();
  double worst_lag = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    Scene scene(configWithSeed(seed), DetectionModel{}, static_cast<std::uint64_t>(200 + seed));
    const auto rec = scene.run(18.0, kRateHz, vehicle, target, always);
    EXPECT_EQ(scene.call_errors, 0);
    for (std::size_t k = 0; k < move.starts.size(); ++k) {
      const double end = move.starts[k] + move.duration(k);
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
          "[tracker] %s seed %d move %zu (%+.1f -> %+.1f m): within 5 cm %.1f s after it "
          "ended, max lateral error %.3f m\n",
          name, seed, k, move.offsets[k], move.offsets[k + 1], lag, max_during);
    }
  }
  std::printf("[tracker] %s: worst lag over %d seeds %.1f s\n", name, seeds, worst_lag);
}

TEST(TrackerSequences, MovedTargetFollowedWithinOneSecond) {
  runMovedTarget(MovedTarget{}, "moved at 0.5 m/s");
}

TEST(TrackerSequences, JumpedTargetFollowedWithinOneSecond) {
  MovedTarget jump;
  jump.ramp_s = 0.0;
  runMovedTarget(jump, "jumped");
}

// The paper's experiment A at a 3 m stand-off: the target is removed at 5 s (the detector
// keeps reporting one false landmark per frame) and put back, 0.3 m to the side, at 13 s.
TEST(TrackerSequences, LossDeclaredInTimeAndTargetReacquired) {
  constexpr double kRemoved = 5.0;
  constexpr double kBack = 13.0;
  const auto vehicle = [](double) { return testing::vehiclePose({7.0, 0.0, 2.0}, 0.0); };
  const auto target = [](double t) {
    return testing::targetPose({10.0, t < kBack ? 0.0 : 0.3, 2.0}, 0.0, 10.0 * kDeg);
  };
  const auto present = [](double t) { return t < kRemoved || t >= kBack; };
  DetectionModel det;
  det.miss_probability = 0.1;
  det.false_per_frame = 1;
  const int seeds = numSeeds();
  const double timeout = TrackerConfig{}.loss_timeout_s;
  double worst_loss_delay = 0.0;
  double worst_reacquire = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    Scene scene(configWithSeed(seed), det, static_cast<std::uint64_t>(500 + seed));
    const auto rec = scene.run(18.0, kRateHz, vehicle, target, present);
    EXPECT_EQ(scene.call_errors, 0);
    double t_lost = 1e9;
    int tracking_while_absent = 0;
    for (const FrameRecord& r : rec) {
      if (r.t_s >= kRemoved && r.t_s < kBack) {
        if (t_lost > 1e8 && r.status == TrackStatus::kLost) t_lost = r.t_s;
        if (t_lost < 1e8 && r.status == TrackStatus::kTracking) ++tracking_while_absent;
      }
    }
    EXPECT_EQ(rec[static_cast<std::size_t>(std::lround((kRemoved - 0.1) * kRateHz))].status,
              TrackStatus::kTracking)
        << "seed " << seed;
    // The last support is at most one frame before the removal: loss comes within the
    // timeout of the removal (to a frame), and not before the timeout minus a frame.
    const double delay = t_lost - kRemoved;
    EXPECT_LE(delay, timeout + 1e-6) << "seed " << seed;
    EXPECT_GE(delay, timeout - 0.2 - 1e-6) << "seed " << seed;
    EXPECT_EQ(tracking_while_absent, 0) << "a false landmark became a target, seed " << seed;
    const double t_back = firstTrackingTime(rec, kBack);
    const double reacquire = t_back - kBack;
    EXPECT_LE(reacquire, 1.0) << "seed " << seed;
    const ErrorStats s = errorsBetween(rec, kBack + 2.0, 18.0);
    EXPECT_LT(s.max_rel, 0.05) << "seed " << seed;
    EXPECT_EQ(s.not_tracking, 0) << "seed " << seed;
    worst_loss_delay = std::max(worst_loss_delay, delay);
    worst_reacquire = std::max(worst_reacquire, reacquire);
    std::printf(
        "[tracker] loss seed %d: lost %.1f s after the removal (timeout %.1f s), "
        "reacquired %.1f s after the return, then max error %.2f%% of range\n",
        seed, delay, timeout, reacquire, 100 * s.max_rel);
  }
  std::printf(
      "[tracker] loss: declared at most %.1f s after the removal; reacquired within "
      "%.1f s\n",
      worst_loss_delay, worst_reacquire);
}

}  // namespace
}  // namespace ssl::tracking
