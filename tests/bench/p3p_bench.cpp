// Benchmark of the Lambda Twist P3P solver over a pool of random well-conditioned problems.
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "geometry/landmark_pose.hpp"
#include "geometry/outline_ellipse.hpp"
#include "geometry/p3p.hpp"
#include "render/target_renderer.hpp"

namespace {

struct Problem {
  std::array<Eigen::Vector3d, 3> bearings_cam;
  std::array<Eigen::Vector3d, 3> points_world;
};

constexpr std::size_t kPoolSize = 1024;

// Points in [-1,1]^3, camera 3..9 m away with a random orientation; a fixed seed keeps runs
// comparable. Cycling through a pool (rather than one problem) keeps branch predictors honest.
std::array<Problem, kPoolSize> makePool() {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(3.0, 9.0);
  std::array<Problem, kPoolSize> pool;
  for (auto& p : pool) {
    for (auto& x : p.points_world) x = Eigen::Vector3d(box(rng), box(rng), box(rng));
    Eigen::Quaterniond q(box(rng), box(rng), box(rng), box(rng));  // direction is enough
    const Eigen::Matrix3d R_cam_world = q.normalized().toRotationMatrix();
    const Eigen::Vector3d centroid_world =
        (p.points_world[0] + p.points_world[1] + p.points_world[2]) / 3.0;
    const Eigen::Vector3d t_cam_world =
        Eigen::Vector3d(0.0, 0.0, depth(rng)) - R_cam_world * centroid_world;
    for (int i = 0; i < 3; ++i) {
      p.bearings_cam[i] = (R_cam_world * p.points_world[i] + t_cam_world).normalized();
    }
  }
  return pool;
}

void BM_SolveP3P(benchmark::State& state) {
  static const std::array<Problem, kPoolSize> pool = makePool();
  std::array<ssl::geometry::P3PSolution, 4> out;
  std::size_t i = 0;
  long solutions = 0;
  for (auto _ : state) {
    const Problem& p = pool[i];
    i = (i + 1) % kPoolSize;
    const int n = ssl::geometry::solveP3P(p.bearings_cam, p.points_world, out);
    solutions += n;
    benchmark::DoNotOptimize(out);
    benchmark::DoNotOptimize(n);
  }
  state.counters["solutions_per_call"] =
      benchmark::Counter(static_cast<double>(solutions), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_SolveP3P);

// A frame's worth of pose estimation from three landmarks (the default A3 target, exact
// centres and outlines, 1-6 m, tilts 0-60 degrees): P3P for both small-pattern assignments,
// the face check, and the ranking; arg 1 adds the Levenberg-Marquardt refinement of every
// root (the default), arg 0 is the raw P3P candidates.
std::vector<ssl::LandmarkList> makeFrames(const ssl::geometry::CameraModel& camera) {
  const ssl::TargetGeometry target = ssl::TargetGeometry::defaultA3();
  std::vector<ssl::LandmarkList> frames;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  while (frames.size() < 256) {
    const double range = 1.0 + 5.0 * u(rng);
    const double tilt = 60.0 * u(rng) * M_PI / 180.0;
    const double roll = 2.0 * M_PI * u(rng);
    const Eigen::Isometry3d pose = ssl::render::poseFacingCamera(range, roll, tilt);
    ssl::LandmarkList lm;
    bool ok = true;
    for (std::size_t i = 0; i < 3; ++i) {
      const ssl::Pattern& pat = target.patterns[i];
      const Eigen::Vector3d c(pat.centre_m.x(), pat.centre_m.y(), 0.0);
      const auto e =
          ssl::geometry::predictOutline(camera, pose.linear(), pose.translation(), c, pat.radius_m);
      if (!e) {
        ok = false;
        break;
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(e->axes);
      ssl::Landmark l;
      l.x = static_cast<float>(e->centre_px.x());
      l.y = static_cast<float>(e->centre_px.y());
      l.radius_px = static_cast<float>(eig.eigenvalues()(1));
      l.minor_px = static_cast<float>(eig.eigenvalues()(0));
      const Eigen::Vector2d major = eig.eigenvectors().col(1);
      double a = std::atan2(major.y(), major.x());
      if (a < 0.0) a += M_PI;
      if (a >= M_PI) a -= M_PI;
      l.axis_angle_rad = static_cast<float>(a);
      l.score = i == 0 ? 0.9F : 0.8F - 0.1F * static_cast<float>(i);
      l.role = pat.role == ssl::PatternRole::kLarge ? ssl::LandmarkRole::kLarge
                                                    : ssl::LandmarkRole::kSmall;
      lm.push(l);
    }
    if (ok) frames.push_back(lm);
  }
  return frames;
}

void BM_EstimatePose(benchmark::State& state) {
  const ssl::geometry::CameraIntrinsics in{640, 480, 500.0, 500.0, 319.5, 239.5};
  const auto camera =
      ssl::geometry::CameraModel::create(in, ssl::geometry::DistortionModel::kNone, {});
  if (!camera) {
    state.SkipWithError(camera.error().message.c_str());
    return;
  }
  const ssl::TargetGeometry target = ssl::TargetGeometry::defaultA3();
  const std::vector<ssl::LandmarkList> frames = makeFrames(*camera);
  ssl::geometry::PoseOptions options;
  options.refine = state.range(0) != 0;
  ssl::geometry::PoseEstimate out;
  std::size_t i = 0;
  long candidates = 0;
  for (auto _ : state) {
    const ssl::Status s = ssl::geometry::estimatePose(*camera, target, frames[i], out, options);
    i = (i + 1) % frames.size();
    candidates += out.num_candidates;
    benchmark::DoNotOptimize(out);
    if (!s) state.SkipWithError(s.error().message.c_str());
  }
  state.counters["candidates_per_frame"] =
      benchmark::Counter(static_cast<double>(candidates), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_EstimatePose)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
