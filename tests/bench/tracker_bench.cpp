// Benchmark of the tracker: one filter step (predict + update + estimate) and each phase, for
// 250, 1000 and 4000 particles, on a target 3 m ahead with its three landmarks and one false.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "geometry/camera_model.hpp"
#include "geometry/landmark_pose.hpp"
#include "target/landmark.hpp"
#include "target/target.hpp"
#include "tracking/particle_filter.hpp"

namespace {

using ssl::tracking::MotionDelta;
using ssl::tracking::ParticleFilter;
using ssl::tracking::TrackerConfig;

struct Setup {
  explicit Setup(const ssl::geometry::CameraModel& c) : camera(c) {}
  ssl::geometry::CameraModel camera;
  ssl::TargetGeometry target = ssl::TargetGeometry::defaultA3();
  Eigen::Isometry3d T_vehicle_cam = Eigen::Isometry3d::Identity();
  ssl::LandmarkList landmarks;
  ssl::geometry::PoseEstimate pose;
  MotionDelta motion;
};

// 640x480, f = 500 px; forward camera; target 3 m ahead, turned 20 degrees.
Setup makeSetup() {
  const ssl::geometry::CameraIntrinsics in{640, 480, 500.0, 500.0, 319.5, 239.5};
  Setup s(
      ssl::geometry::CameraModel::create(in, ssl::geometry::DistortionModel::kNone, {}).value());
  Eigen::Matrix3d R;
  R << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  s.T_vehicle_cam.linear() = R;
  s.T_vehicle_cam.translation() = Eigen::Vector3d(0.4, 0.0, -0.1);
  Eigen::Isometry3d T_cam_target = Eigen::Isometry3d::Identity();
  T_cam_target.linear() =
      Eigen::AngleAxisd(20.0 * 3.14159265358979 / 180.0, Eigen::Vector3d::UnitY()).matrix();
  T_cam_target.translation() = Eigen::Vector3d(0.1, 0.05, 3.0);
  for (const ssl::Pattern& p : s.target.patterns) {
    const Eigen::Vector3d c = T_cam_target * Eigen::Vector3d(p.centre_m.x(), p.centre_m.y(), 0);
    const Eigen::Vector2d px = s.camera.project(c).value();
    ssl::Landmark l;
    l.x = static_cast<float>(px.x());
    l.y = static_cast<float>(px.y());
    l.radius_px = static_cast<float>(500.0 * p.radius_m / c.z());
    l.score = 0.8F;
    l.role =
        p.role == ssl::PatternRole::kLarge ? ssl::LandmarkRole::kLarge : ssl::LandmarkRole::kSmall;
    s.landmarks.push(l);
  }
  ssl::Landmark false_landmark;
  false_landmark.x = 100.0F;
  false_landmark.y = 400.0F;
  false_landmark.radius_px = 9.0F;
  false_landmark.score = 0.5F;
  s.landmarks.push(false_landmark);
  if (!ssl::geometry::estimatePose(s.camera, s.target, s.landmarks, s.pose).ok()) std::abort();
  s.motion.dt_s = 0.1;
  s.motion.rotation_sigma_rad = 0.003;
  s.motion.translation_sigma_m = Eigen::Vector3d::Constant(0.01);
  return s;
}

std::unique_ptr<ParticleFilter> makeFilter(const Setup& s, int particles) {
  TrackerConfig config;
  config.num_particles = particles;
  auto pf = ParticleFilter::create(config, s.camera, s.target, s.T_vehicle_cam);
  if (!pf) std::abort();
  auto out = std::make_unique<ParticleFilter>(std::move(*pf));
  // A converged track: a few frames of the same landmarks.
  std::int64_t t_ns = 0;
  for (int i = 0; i < 10; ++i) {
    if (!out->predict(s.motion).ok()) std::abort();
    if (!out->update(t_ns, s.landmarks, s.pose).ok()) std::abort();
    t_ns += 100'000'000;
  }
  return out;
}

// kStep: what the tracker thread does per frame. kEstimate right after an update reuses the
// update's projections; kPredictEstimate is the estimate after a predict() (ROI hints for a
// coming frame), which projects every particle again.
enum class Phase { kStep, kPredict, kUpdate, kEstimate, kPredictEstimate };

void run(benchmark::State& state, Phase phase) {
  static const Setup setup = makeSetup();
  auto pf = makeFilter(setup, static_cast<int>(state.range(0)));
  std::int64_t t_ns = 1'000'000'000;
  ssl::tracking::TrackEstimate e;
  for (auto _ : state) {
    if (phase == Phase::kStep || phase == Phase::kPredict || phase == Phase::kPredictEstimate) {
      benchmark::DoNotOptimize(pf->predict(setup.motion).ok());
    }
    if (phase == Phase::kStep || phase == Phase::kUpdate) {
      benchmark::DoNotOptimize(pf->update(t_ns, setup.landmarks, setup.pose).ok());
      t_ns += 100'000'000;
    }
    if (phase == Phase::kStep || phase == Phase::kEstimate || phase == Phase::kPredictEstimate) {
      pf->estimate(e);
      benchmark::DoNotOptimize(e);
    }
  }
  state.counters["ns_per_particle"] = benchmark::Counter(
      static_cast<double>(state.range(0)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Step(benchmark::State& state) { run(state, Phase::kStep); }
void BM_Predict(benchmark::State& state) { run(state, Phase::kPredict); }
void BM_Update(benchmark::State& state) { run(state, Phase::kUpdate); }
void BM_Estimate(benchmark::State& state) { run(state, Phase::kEstimate); }
void BM_PredictEstimate(benchmark::State& state) { run(state, Phase::kPredictEstimate); }

BENCHMARK(BM_Step)->Arg(250)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Predict)->Arg(250)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Update)->Arg(250)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Estimate)->Arg(250)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PredictEstimate)->Arg(250)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
