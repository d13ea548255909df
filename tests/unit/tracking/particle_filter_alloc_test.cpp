// ParticleFilter::predict/update/estimate allocate nothing: global operator new (and, outside
// AddressSanitizer, malloc itself, which Eigen would use) are replaced by counting ones.
//
// This file replaces every global operator new / delete, so it is its own test executable.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "synthetic_scene.hpp"
#include "tracking/particle_filter.hpp"

// The counting global operator new / delete (this file is its own test executable).
#include "alloc_counter.hpp"

namespace {
std::atomic<long> g_mallocs{0};  // malloc calls while counting (Eigen's heap)
}  // namespace

// Eigen's heap (dynamic-size matrices, never used by the tracker) goes to malloc directly,
// past operator new: glibc lets a program interpose malloc and reach the real one through
// __libc_malloc. AddressSanitizer interposes malloc itself, so not under it.
#if !defined(__SANITIZE_ADDRESS__) && defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t size);  // NOLINT(bugprone-reserved-identifier)
void* malloc(std::size_t size) {        // NOLINT(cert-dcl37-c, cert-dcl51-cpp)
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
  return __libc_malloc(size);
}
}
constexpr bool kMallocHooked = true;
#else
constexpr bool kMallocHooked = false;
#endif

namespace ssl::tracking {
namespace {

TEST(TrackerAlloc, CountingHooksSeeAllocations) {
  g_allocations = 0;
  g_mallocs = 0;
  g_counting = true;
  {
    auto a = std::make_unique<int>(3);
    std::vector<double> v(100);
    Eigen::MatrixXd dynamic(8, 8);  // Eigen's heap: malloc, not operator new
    dynamic.setZero();
    EXPECT_EQ(dynamic.sum(), 0.0);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 2);
  if (kMallocHooked) {
    EXPECT_GE(g_mallocs.load(), 3);  // the two above and Eigen's
  }
}

// Every path of predict/update/estimate: initialisation from cases 1 and 3, tentative,
// tracking with candidate and role-conflict injections, partial redraw after a jump,
// resampling, loss, a new track, rejected inputs.
TEST(TrackerAlloc, StepsAllocateNothing) {
  TrackerConfig config;
  config.num_particles = 500;
  testing::DetectionModel det;
  det.miss_probability = 0.2;
  det.false_per_frame = 1;
  testing::Scene scene(config, det, 7);
  ParticleFilter& pf = scene.filter();

  // Inputs prepared beforehand (the scene's generator allocates; the filter must not).
  struct Frame {
    MotionDelta motion;
    LandmarkList landmarks;
    geometry::PoseEstimate pose;
  };
  std::vector<Frame> frames;
  const Eigen::Isometry3d T_vc = testing::forwardCamera();
  Eigen::Isometry3d T_wv_prev = testing::vehiclePose({0.0, 0.0, 0.0}, 0.0);
  for (int f = 0; f < 120; ++f) {
    Frame fr;
    // Approaching 1 m over the sequence while turning slowly.
    const Eigen::Isometry3d T_wv = testing::vehiclePose({0.01 * f, 0.0, 0.0}, 0.002 * f);
    const Eigen::Isometry3d T_pc = T_wv_prev.inverse() * T_wv;
    T_wv_prev = T_wv;
    fr.motion.dt_s = 0.1;
    fr.motion.q_prev_curr = Eigen::Quaterniond(T_pc.linear());
    fr.motion.t_prev_curr_m = T_pc.translation();
    fr.motion.rotation_sigma_rad = 0.003;
    fr.motion.translation_sigma_m = Eigen::Vector3d::Constant(0.01);
    // Target present (frames 0-49, 90-119; jumping 0.6 m at 30), absent 50-89 (loss).
    const bool present = f < 50 || f >= 90;
    const double lateral = f < 30 ? 0.0 : 0.6;
    const Eigen::Isometry3d T_wt =
        testing::targetPose({5.0, lateral, 0.0}, 0.0, 20 * testing::kDeg);
    auto truth = scene.project(T_vc.inverse() * T_wv.inverse() * T_wt);
    if (!present) truth = {};
    fr.landmarks = scene.detect(truth);
    if (f == 5) fr.landmarks.count = std::min(fr.landmarks.count, 1);  // a lone landmark
    if (!geometry::estimatePose(scene.camera(), scene.target(), fr.landmarks, fr.pose).ok()) {
      fr.pose = geometry::PoseEstimate{};
    }
    frames.push_back(fr);
  }
  MotionDelta bad;
  bad.dt_s = -1.0;

  TrackEstimate e;
  long updates_ok = 0;
  g_allocations = 0;
  g_mallocs = 0;
  g_counting = true;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f > 0 && pf.predict(frames[f].motion).ok()) ++updates_ok;
    if (pf.update(static_cast<std::int64_t>(f) * 100'000'000, frames[f].landmarks, frames[f].pose)
            .ok()) {
      ++updates_ok;
    }
    pf.estimate(e);
  }
  g_counting = false;
  const long allocations = g_allocations.load();
  const long mallocs = g_mallocs.load();
  // The error paths build a message (the only allocation they make, documented): outside
  // the counted window.
  EXPECT_FALSE(pf.predict(bad).ok());

  EXPECT_EQ(updates_ok, 2 * static_cast<long>(frames.size()) - 1);
  const TrackerCounters& c = pf.counters();
  // The paths above were all taken.
  EXPECT_GE(c.initialisations, 2U);
  EXPECT_GE(c.confirmations, 2U);
  EXPECT_GE(c.losses, 1U);
  EXPECT_GE(c.resamples, 50U);
  EXPECT_GE(c.injections, 1U);
  EXPECT_GE(c.reinitialisations, 1U);
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(mallocs, 0);
}

}  // namespace
}  // namespace ssl::tracking
