// Tracker on synthetic sequences: search and homing, misses and false landmarks, the P3P
// mirror ambiguity, a moved target, loss and reacquisition, ROI hints.
#include <gtest/gtest.h>

#include <algorithm>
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

Eigen::Isometry3d staticTarget(double) {
  return testing::targetPose({10.0, 0.0, 2.0}, 0.0, 15.0 * kDeg);
}

bool always(double) { return true; }

struct Summary {
  int first_tracking_frame = -1;
  double max_rel_error = 0.0;
  double mean_rel_error = 0.0;
  double max_rot_error_deg = 0.0;
  double worst_t_s = 0.0;
  int frames = 0;
};

Summary summarise(const std::vector<FrameRecord>& rec, double from_s, double to_s) {
  Summary s;
  double sum = 0.0;
  for (std::size_t f = 0; f < rec.size(); ++f) {
    const FrameRecord& r = rec[f];
    if (s.first_tracking_frame < 0 && r.status == TrackStatus::kTracking)
      s.first_tracking_frame = static_cast<int>(f);
    if (r.t_s < from_s || r.t_s > to_s) continue;
    const double rel = r.position_error_m / r.range_m;
    if (rel > s.max_rel_error) s.worst_t_s = r.t_s;
    s.max_rel_error = std::max(s.max_rel_error, rel);
    s.max_rot_error_deg = std::max(s.max_rot_error_deg, r.rotation_error_rad / kDeg);
    sum += rel;
    ++s.frames;
  }
  s.mean_rel_error = s.frames > 0 ? sum / s.frames : 0.0;
  return s;
}

TEST(TrackerSequences, SearchAndHomeStaticTarget) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    TrackerConfig config;
    config.seed = seed;
    if (const char* v = std::getenv("PX")) config.pixel_sigma_px = std::atof(v);
    if (const char* v = std::getenv("RS")) config.radius_log_sigma = std::atof(v);
    if (const char* v = std::getenv("RW"))
      config.target_rotation_walk_rad_per_sqrt_s = std::atof(v);
    if (const char* v = std::getenv("PW")) config.target_position_walk_m_per_sqrt_s = std::atof(v);
    if (const char* v = std::getenv("FL")) config.marginal_detectability = std::atof(v);
    if (const char* v = std::getenv("MW")) config.target_manoeuvre_walk_m_per_sqrt_s = std::atof(v);
    if (const char* v = std::getenv("MF")) config.target_manoeuvre_fraction = std::atof(v);
    if (const char* v = std::getenv("NP")) config.num_particles = std::atoi(v);
    DetectionModel dm;
    if (const char* v = std::getenv("GRN")) dm.radius_log_sigma = std::atof(v);
    if (const char* v = std::getenv("GMIN")) dm.min_radius_px = std::atof(v);
    Scene scene(config, dm, seed);
    const auto rec = scene.run(25.0, 10.0, searchAndHome, staticTarget, always);
    for (const auto& r : rec) {
      if (std::getenv("VERBOSE") && r.t_s > 2.0 && r.t_s < 8.0)
        std::printf(
            "t %.1f st %d vis %d lm %d case %d err %.3f rerr %.3f range %.2f rot %.1f sup %d conf "
            "%.2f sig %.1f %.1f %.1f\n",
            r.t_s, static_cast<int>(r.status), r.num_visible, r.num_landmarks, r.landmark_case,
            r.position_error_m, r.range_error_m, r.range_m, r.rotation_error_rad / kDeg,
            r.num_supported, r.confidence, r.roi_sigma_px[0], r.roi_sigma_px[1], r.roi_sigma_px[2]);
    }
    for (auto [a, b] : {std::pair{3.0, 7.5}, std::pair{7.5, 13.0}, std::pair{13.0, 25.0}}) {
      const Summary w = summarise(rec, a, b);
      std::printf("  [%.1f, %.1f] max %.2f%% mean %.2f%% rot %.1f at %.1f\n", a, b,
                  100 * w.max_rel_error, 100 * w.mean_rel_error, w.max_rot_error_deg, w.worst_t_s);
    }
    const Summary s = summarise(rec, 4.0, 25.0);
    const auto& c = scene.filter().counters();
    std::printf("init %d reinit %d resample %d\n", static_cast<int>(c.initialisations),
                static_cast<int>(c.reinitialisations), static_cast<int>(c.resamples));
    std::printf(
        "[tracker] seed %llu first tracking frame %d, max err %.2f%%, mean %.2f%%, max rot %.1f\n",
        static_cast<unsigned long long>(seed), s.first_tracking_frame, 100 * s.max_rel_error,
        100 * s.mean_rel_error, s.max_rot_error_deg);
  }
}

}  // namespace
}  // namespace ssl::tracking
