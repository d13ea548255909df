// service-bench: the homing service on the simulator in real time (its four threads, the world
// paced to the wall clock in a fifth) for a fixed number of frames, as issue 6 asks: frame ->
// thruster command latency p50/p99 for full and ROI frames, CPU per frame, and the process's
// peak resident memory, each against its goal (p99 <= 10 ms, RSS <= 64 MB) as a ratio, and
// the ROI frames' CPU against the full frames' of the same run; _FacingLocked runs with the
// memory locked as on the vehicle and reports the peak VmLck against the same 64 MB goal.
//
//   build/release/tests/bench/service-bench                 # both worlds
//   build/release/tests/bench/service-bench --benchmark_filter=Facing/
//
// The peak RSS is the whole process's (the simulator's renderer and world included, so an
// upper bound of the service's own), reset before each run through /proc/self/clear_refs.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "hal/clock.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "rt_setup.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/real_time_pacer.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace {

constexpr double kLatencyGoalMs = 10.0;
// Issue 17's goals: frame -> RawCommand p99 on ROI and on full frames, and the ROI frames' CPU
// against the full frames' (each printed as a ratio: <= 1 meets it).
constexpr double kRoiP99GoalMs = 3.0;
constexpr double kFullP99GoalMs = 6.0;
constexpr double kRoiCpuShareGoal = 0.3;
constexpr double kRssGoalMb = 64.0;

// A field of /proc/self/status in kB ("VmHWM", "VmRSS"); -1 if absent.
long statusKb(const std::string& field) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stol(line.substr(field.size() + 1));
  }
  return -1;
}

// Resets VmHWM to the current RSS (Linux >= 4.0), so each run reports its own peak.
void resetPeakRss() { std::ofstream("/proc/self/clear_refs") << "5"; }

double ms(std::int64_t ns) { return 1e-6 * static_cast<double>(ns); }

// The simulator's thread stands for hardware: the camera (its 13-18 ms of rendering per frame
// is the sensor's exposure and the driver's DMA on the vehicle, which take no CPU from the
// service) and the CAN nodes. At the same priority it preempts the service's threads on
// these 2 cores, which the vehicle's camera never does; at nice 10 it runs in the time they
// leave (its frames are stamped once rendered, so its own delays are not counted). Both are
// measured: _Facing and _Tank with the simulator at nice 10, _FacingSimSamePriority without.
constexpr int kSimNice = 10;

// One real-time run of `frames` camera frames in world `world_file`, 640x480, 1000 particles,
// with range(1) vision helper threads (0: the vision thread alone, the baseline of the run).
// lock_memory: as the vehicle runs (threads.lock_memory): the allocator set for it, then
// mlockall(MCL_CURRENT | MCL_FUTURE) before the world and the service are built; the peak
// VmLck (sampled by the simulator's thread) is reported against the 64 MB goal. Like the RSS,
// it is the whole process's: the simulator's renderer and the benchmark library included.
void runService(benchmark::State& state, const char* world_file, int sim_nice,
                bool lock_memory = false) {
  const int frames = static_cast<int>(state.range(0));
  const int helpers = static_cast<int>(state.range(1));
  for (auto _ : state) {
    resetPeakRss();
    if (lock_memory) {
      (void)ssl::auv_homing::configureAllocatorForLockedMemory();
      (void)ssl::auv_homing::setThreadStackSize(ssl::auv_homing::kServiceThreadStackBytes);
      if (ssl::Status s = ssl::auv_homing::lockMemory(); !s) {
        state.SkipWithError(s.error().message.c_str());
        return;
      }
    }
    std::atomic<std::uint64_t> peak_locked{0};
    std::atomic<std::uint64_t> peak_locked_resident{0};
    auto cfg = ssl::sim_io::loadSimConfig(SSL_SOURCE_DIR "/sim/config/starbug.yaml",
                                          std::string(SSL_SOURCE_DIR "/") + world_file);
    if (!cfg) {
      state.SkipWithError(cfg.error().message.c_str());
      return;
    }
    auto w = ssl::sim::SimWorld::create(*cfg, 1);
    if (!w) {
      state.SkipWithError(w.error().message.c_str());
      return;
    }
    ssl::sim::SimWorld world(std::move(w).value());
    ssl::hal::SteadyClock clock;
    ssl::sim::SimNodesConfig nodes;
    ssl::sim::SimHal hal(world, clock, nodes, [](std::int64_t ns) {
      std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
    });
    ssl::auv_homing::ServiceParams params;
    if (ssl::Status s = ssl::auv_homing::applySimVehicle(*cfg, nodes, params); !s) {
      state.SkipWithError(s.error().message.c_str());
      return;
    }
    params.can.node.node_id = 1;
    params.controller.home.standoff_m = 2.0;
    params.tracker.num_particles = 1000;
    // As config/auv-homing-vehicle.yaml: a new demand goes out at once (off in the simulated
    // runs' defaults, see hal::ThrustersConfig).
    params.can.thrusters.send_on_new_setpoint = true;
    params.vision.helper_threads = helpers;
    ssl::hal::mock::MockGpioInput kill(0, false);
    ssl::hal::mock::MockGpioInput leak(0, false);
    const ssl::auv_homing::ServiceIo io{&hal.camera(), &hal.canBus(), &kill, &leak, nullptr};
    auto created = ssl::auv_homing::HomingService::create(params, io, clock.nowNs());
    if (!created) {
      state.SkipWithError(created.error().message.c_str());
      return;
    }
    ssl::auv_homing::HomingService& service = **created;
    const int width = params.camera.model->intrinsics().width;
    const int height = params.camera.model->intrinsics().height;
    const double fps = cfg->vehicle.camera.fps;

    std::atomic<bool> sim_stop{false};
    std::thread sim_thread([&] {
      // Linux: the nice value is per thread, so this lowers the simulator only.
      if (sim_nice != 0) (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), sim_nice);
      ssl::sim_io::RealTimePacer pacer;
      pacer.start(world.timeNs());
      int ticks = 0;
      while (!sim_stop.load(std::memory_order_relaxed)) {
        hal.advance(2'000'000);
        (void)pacer.waitUntil(world.timeNs());
        if (lock_memory && ++ticks % 100 == 0) {  // every 0.2 s of the run
          const std::uint64_t now = ssl::auv_homing::lockedBytes().value_or(0);
          if (now > peak_locked.load(std::memory_order_relaxed)) peak_locked.store(now);
          const std::uint64_t ram = ssl::auv_homing::lockedResidentBytes().value_or(0);
          if (ram > peak_locked_resident.load(std::memory_order_relaxed)) {
            peak_locked_resident.store(ram);
          }
        }
      }
    });
    ssl::auv_homing::RunOptions ro;
    ro.control_rate_hz = 1.0 / params.controller.period_s;
    // The frames asked for, and half a second for the last ones to reach the thrusters.
    ro.duration_ns = static_cast<std::int64_t>((frames / fps + 0.5) * 1e9);
    const std::atomic<bool> stop{false};
    const ssl::auv_homing::RunSummary run = ssl::auv_homing::runThreads(service, clock, ro, stop);
    sim_stop.store(true);
    sim_thread.join();

    const ssl::auv_homing::ServiceStats& st = service.stats();
    const long hwm_kb = statusKb("VmHWM");
    ssl::rt::LatencyHistogram all = st.latency_full_ns;
    all.merge(st.latency_roi_ns);
    state.counters["frames"] = static_cast<double>(st.frames);
    state.counters["full_frames"] = static_cast<double>(st.full_frames);
    state.counters["roi_frames"] = static_cast<double>(st.roi_frames);
    state.counters["frames_with_3"] = static_cast<double>(st.frames_with_three);
    state.counters["lat_full_p50_ms"] = ms(st.latency_full_ns.percentileNs(0.5));
    state.counters["lat_full_p99_ms"] = ms(st.latency_full_ns.percentileNs(0.99));
    state.counters["lat_roi_p50_ms"] = ms(st.latency_roi_ns.percentileNs(0.5));
    state.counters["lat_roi_p99_ms"] = ms(st.latency_roi_ns.percentileNs(0.99));
    state.counters["lat_max_ms"] = ms(all.maxNs());
    state.counters["lat_p99_over_goal"] = ms(all.percentileNs(0.99)) / kLatencyGoalMs;
    state.counters["lat_roi_p99_over_3ms"] =
        ms(st.latency_roi_ns.percentileNs(0.99)) / kRoiP99GoalMs;
    state.counters["lat_full_p99_over_6ms"] =
        ms(st.latency_full_ns.percentileNs(0.99)) / kFullP99GoalMs;
    state.counters["cpu_full_p50_ms"] = ms(st.vision_cpu_full_ns.percentileNs(0.5));
    state.counters["cpu_full_p99_ms"] = ms(st.vision_cpu_full_ns.percentileNs(0.99));
    state.counters["cpu_roi_p50_ms"] = ms(st.vision_cpu_roi_ns.percentileNs(0.5));
    state.counters["cpu_roi_p99_ms"] = ms(st.vision_cpu_roi_ns.percentileNs(0.99));
    state.counters["cpu_tracker_p50_ms"] = ms(st.tracker_cpu_ns.percentileNs(0.5));
    state.counters["cpu_tracker_p99_ms"] = ms(st.tracker_cpu_ns.percentileNs(0.99));
    // The baseline of the same run: what ROI scheduling saves over detecting every frame whole.
    state.counters["cpu_roi_over_full"] =
        st.vision_cpu_full_ns.meanNs() > 0.0
            ? st.vision_cpu_roi_ns.meanNs() / st.vision_cpu_full_ns.meanNs()
            : 0.0;
    state.counters["cpu_roi_share_over_goal"] =
        state.counters["cpu_roi_over_full"] / kRoiCpuShareGoal;
    state.counters["deadline_misses"] = static_cast<double>(run.control_deadline_misses);
    state.counters["obs_dropped"] = static_cast<double>(st.observations_dropped);
    // Coarse-pass bands the helper did (of 8 per full frame); the vision CPU above excludes them.
    state.counters["helper_bands"] = static_cast<double>(service.helperPool().helped());
    state.counters["peak_rss_mb"] = static_cast<double>(hwm_kb) / 1024.0;
    state.counters["rss_over_goal"] = static_cast<double>(hwm_kb) / 1024.0 / kRssGoalMb;
    if (lock_memory) {
      // VmLck counts locked mappings whole (malloc's reserves included); the resident figure
      // is the RAM locked, the one the goal is about.
      const double mib = 1024.0 * 1024.0;
      const double ram_mb = static_cast<double>(peak_locked_resident.load()) / mib;
      state.counters["peak_vmlck_mb"] = static_cast<double>(peak_locked.load()) / mib;
      state.counters["peak_locked_ram_mb"] = ram_mb;
      state.counters["locked_ram_over_goal"] = ram_mb / kRssGoalMb;
      (void)ssl::auv_homing::unlockMemory();
      (void)ssl::auv_homing::setThreadStackSize(8 * 1024 * 1024);  // glibc's default again
    }
    state.SetLabel(std::to_string(width) + "x" + std::to_string(height) + ", " +
                   std::to_string(params.tracker.num_particles) + " particles");
  }
}

// The vehicle 4 m from the target, facing it: tracking at once, mostly ROI frames.
void BM_ServiceRealTime_Facing(benchmark::State& state) {
  runService(state, "tests/integration/worlds/facing.yaml", kSimNice);
}
// Experiment A's start: the vehicle facing away, searching (full frames) until it sees it.
void BM_ServiceRealTime_Tank(benchmark::State& state) {
  runService(state, "sim/config/tank.yaml", kSimNice);
}
// As _Facing, with the memory locked as on the vehicle (threads.lock_memory): VmLck.
void BM_ServiceRealTime_FacingLocked(benchmark::State& state) {
  runService(state, "tests/integration/worlds/facing.yaml", kSimNice, true);
}
// As _Facing, the simulator's renderer competing with the service at the same priority.
void BM_ServiceRealTime_FacingSimSamePriority(benchmark::State& state) {
  runService(state, "tests/integration/worlds/facing.yaml", 0);
}

// {frames, helper threads}: the vision thread alone (the default), then with one helper
// (vision.helper_threads: 1, the vehicle's configuration): the ratio of the two runs' p99s is
// what the helper buys on this machine.
BENCHMARK(BM_ServiceRealTime_Facing)
    ->ArgNames({"frames", "helpers"})
    ->Args({600, 0})
    ->Args({600, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_ServiceRealTime_Tank)
    ->ArgNames({"frames", "helpers"})
    ->Args({600, 0})
    ->Args({600, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_ServiceRealTime_FacingLocked)
    ->ArgNames({"frames", "helpers"})
    ->Args({600, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_ServiceRealTime_FacingSimSamePriority)
    ->ArgNames({"frames", "helpers"})
    ->Args({600, 0})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
