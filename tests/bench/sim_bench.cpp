// sim-bench: the simulator's costs: a camera frame at 640x480 (per supersampling), an
// integration step, and a simulated second without rendering.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hal/can_bus.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim/sim_world.hpp"
#include "sim_io/sim_yaml.hpp"

namespace {

using ssl::sim::FrameEvent;
using ssl::sim::SimConfig;
using ssl::sim::SimWorld;

const std::string kConfigDir = SSL_SOURCE_DIR "/sim/config";

SimConfig starbugInTank() {
  ssl::Result<SimConfig> c =
      ssl::sim_io::loadSimConfig(kConfigDir + "/starbug.yaml", kConfigDir + "/tank.yaml");
  if (!c) {
    std::fprintf(stderr, "%s\n", c.error().message.c_str());
    std::abort();
  }
  return std::move(c).value();
}

// A frame with the target `range_m` ahead of the camera (the vehicle in the tank, facing it),
// the Starbug camera's degradations, `supersample` x `supersample` samples.
struct FrameFixture {
  SimWorld world;
  FrameEvent frame;
};

FrameFixture makeFrame(double range_m, int supersample, bool renderer_noise) {
  SimConfig c = starbugInTank();
  c.vehicle.camera.supersample = supersample;
  c.world.start.heading_rad = 0.0;
  c.world.start.position_world_m =
      c.world.placement.pose.position_world_m - Eigen::Vector3d(range_m + 0.6, 0.0, -0.05);
  if (renderer_noise) c.vehicle.camera.noise_sigma_dn = 0.0;
  ssl::Result<SimWorld> w = SimWorld::create(c, 1);
  if (!w) std::abort();
  struct Grab : ssl::sim::SampleSink {
    FrameEvent f;
    void onFrame(const FrameEvent& e) override { f = e; }
  } grab;
  w->step(50'000'000, &grab);
  return FrameFixture{std::move(w).value(), grab.f};
}

// Arguments: samples per axis, range of the target (cm; at 50 cm it fills most of the frame).
void BM_RenderFrame(benchmark::State& state) {
  const auto ss = static_cast<int>(state.range(0));
  const double range_m = static_cast<double>(state.range(1)) * 0.01;
  const FrameFixture fx = makeFrame(range_m, ss, false);
  for (auto _ : state) {
    ssl::Image<std::uint8_t> img = fx.world.renderFrame(fx.frame);
    benchmark::DoNotOptimize(img.view().data);
  }
  state.SetLabel(std::to_string(ss) + "x" + std::to_string(ss) + " samples, target at " +
                 std::to_string(state.range(1)) + " cm");
}
BENCHMARK(BM_RenderFrame)
    ->ArgsProduct({{1, 2, 3, 4}, {50, 200, 800}})
    ->Unit(benchmark::kMillisecond);

// The same frame with core/render's own noise (std::normal_distribution) instead of the
// camera's: why SimCamera adds the noise itself.
void BM_RenderFrameRendererNoise(benchmark::State& state) {
  FrameFixture fx = makeFrame(2.0, 2, true);
  ssl::sim::CameraParams p = fx.world.config().vehicle.camera;
  ssl::render::RenderOptions o;
  o.supersample = p.supersample;
  o.attenuation_per_m = 0.1F;
  o.backscatter_dn = 60.0F;
  o.spot_falloff = 0.5F;
  o.blur_sigma_px = 0.7F;
  o.noise_sigma_dn = 2.0F;
  for (auto _ : state) {
    ssl::Image<std::uint8_t> img = ssl::render::renderTarget(
        fx.world.camera().target(), p.intrinsics, fx.frame.T_cam_target, o);
    benchmark::DoNotOptimize(img.view().data);
  }
}
BENCHMARK(BM_RenderFrameRendererNoise)->Unit(benchmark::kMillisecond);

// One RK4 step of the vehicle (four evaluations of the dynamics, contact and current).
void BM_IntegrationStep(benchmark::State& state) {
  ssl::Result<SimWorld> w = SimWorld::create(starbugInTank(), 1);
  const std::vector<double> u{0.5, 0.4, 0.1, 0.1, 0.0};
  (void)w->setThrusterCommands(u);
  for (auto _ : state) {
    w->step(2'000'000, nullptr);  // one step: samples fall due every few steps (no sink)
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_IntegrationStep);

// One simulated second with all sensors sampled, frames due but not rendered.
void BM_SimulatedSecondWithoutRendering(benchmark::State& state) {
  ssl::Result<SimWorld> w = SimWorld::create(starbugInTank(), 1);
  const std::vector<double> u{0.5, 0.4, 0.1, 0.1, 0.0};
  (void)w->setThrusterCommands(u);
  struct Count : ssl::sim::SampleSink {
    int n = 0;
    void onImu(const ssl::sim::ImuSample&) override { ++n; }
    void onFrame(const FrameEvent&) override { ++n; }
  } count;
  for (auto _ : state) {
    w->step(1'000'000'000, &count);
    benchmark::ClobberMemory();
  }
  state.counters["realtime_x"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatedSecondWithoutRendering)->Unit(benchmark::kMillisecond);

// The same second behind the HAL: every sample encoded as DroneCAN frames on the virtual
// bus (and drained on the vehicle's side), the ESCs' status and heartbeats; no rendering.
void BM_SimulatedSecondOnTheCanBus(benchmark::State& state) {
  ssl::Result<SimWorld> w = SimWorld::create(starbugInTank(), 1);
  ssl::sim::SimTimeClock clock(*w);
  ssl::sim::SimHal sim(*w, clock);
  sim.setRenderFrames(false);
  std::uint64_t frames = 0;
  for (auto _ : state) {
    for (int i = 0; i < 500; ++i) {
      sim.advance(2'000'000);
      ssl::hal::CanFrame f;
      while (sim.canBus().receive(f) == ssl::hal::IoResult::kOk) ++frames;
    }
  }
  state.counters["can_frames_per_sim_s"] =
      static_cast<double>(frames) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SimulatedSecondOnTheCanBus)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
