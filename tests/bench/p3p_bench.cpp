// Benchmark of the Lambda Twist P3P solver over a pool of random well-conditioned problems.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <random>

#include "geometry/p3p.hpp"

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

}  // namespace

BENCHMARK_MAIN();
