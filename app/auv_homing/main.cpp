// auv-homing: the homing service. Runs against the simulator (default) or the vehicle's HAL.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "hal/clock.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim/io/real_time_pacer.hpp"
#include "sim/io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void onSignal(int /*sig*/) { g_stop.store(true); }

struct Options {
  std::string vehicle = SSL_SOURCE_DIR "/sim/config/starbug.yaml";
  std::string world = SSL_SOURCE_DIR "/sim/config/tank.yaml";
  bool lockstep = false;
  double duration_s = 0.0;
  std::uint64_t seed = 1;
  bool quiet = false;
};

constexpr const char* kUsage =
    "usage: auv-homing [--world FILE] [--vehicle FILE] [--lockstep] [--duration S] [--seed N]\n"
    "                  [--quiet] [--help] [--version]\n"
    "\n"
    "Runs the homing service against the built-in simulator: search, align, home, dock.\n"
    "  --world FILE     scenario (sim/config/tank.yaml: the paper's experiment A)\n"
    "  --vehicle FILE   simulated vehicle (sim/config/starbug.yaml)\n"
    "  --lockstep       deterministic, as fast as the CPU allows (default: real time)\n"
    "  --duration S     stop after S seconds of (simulated) time; default: until SIGINT\n"
    "  --seed N         simulator seed (noise, gusts)\n"
    "  --quiet          no state-change lines\n";

int parse(const std::vector<std::string_view>& args, Options& o) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size()) {
        std::cerr << "auv-homing: " << a << " needs a value\n";
        return false;
      }
      out = std::string(args[++i]);
      return true;
    };
    std::string v;
    if (a == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--version") {
      std::cout << "auv-homing " << SSL_VERSION << "\n";
      return 0;
    } else if (a == "--world") {
      if (!value(o.world)) return 2;
    } else if (a == "--vehicle") {
      if (!value(o.vehicle)) return 2;
    } else if (a == "--lockstep") {
      o.lockstep = true;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--duration" || a == "--seed") {
      if (!value(v)) return 2;
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(d >= 0.0)) {
        std::cerr << "auv-homing: " << a << ": expected a number >= 0, got '" << v << "'\n";
        return 2;
      }
      if (a == "--duration") {
        o.duration_s = d;
      } else {
        o.seed = static_cast<std::uint64_t>(d);
      }
    } else {
      std::cerr << "auv-homing: unknown argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  return -1;
}

void printRecord(const ssl::service::ControlRecord& r, ssl::control::HomingState& last,
                 std::int64_t t0_ns) {
  if (r.out.state == last) return;
  std::printf("[%8.2f s] %s -> %s", 1e-9 * static_cast<double>(r.t_ns - t0_ns),
              ssl::control::stateName(last), ssl::control::stateName(r.out.state));
  if (r.out.target_seen)
    std::printf("  (target at %.2f m, bearing %.1f deg)", r.out.range_m,
                r.out.bearing_rad * 57.29577951308232);
  if (r.out.failsafe.cause != 0)
    std::printf("  failsafe: %s", ssl::control::reasonName(r.out.failsafe.cause));
  std::printf("\n");
  std::fflush(stdout);
  last = r.out.state;
}

void printSummary(const ssl::service::HomingService& s, const ssl::service::RunSummary& run) {
  const ssl::service::ServiceStats& st = s.stats();
  auto ms = [](std::int64_t ns) { return 1e-6 * static_cast<double>(ns); };
  std::printf(
      "auv-homing: ran %.1f s: %llu frames (%llu full, %llu ROI, %llu with 3 landmarks), "
      "%llu detect errors, %llu observations dropped\n",
      1e-9 * static_cast<double>(run.ran_ns), static_cast<unsigned long long>(st.frames),
      static_cast<unsigned long long>(st.full_frames),
      static_cast<unsigned long long>(st.roi_frames),
      static_cast<unsigned long long>(st.frames_with_three),
      static_cast<unsigned long long>(st.detect_errors),
      static_cast<unsigned long long>(st.observations_dropped));
  std::printf(
      "auv-homing: frame -> thruster command latency: full frames p50 %.2f p99 %.2f "
      "max %.2f ms (%llu); ROI frames p50 %.2f p99 %.2f max %.2f ms (%llu)\n",
      ms(st.latency_full_ns.percentileNs(0.5)), ms(st.latency_full_ns.percentileNs(0.99)),
      ms(st.latency_full_ns.maxNs()), static_cast<unsigned long long>(st.latency_full_ns.count()),
      ms(st.latency_roi_ns.percentileNs(0.5)), ms(st.latency_roi_ns.percentileNs(0.99)),
      ms(st.latency_roi_ns.maxNs()), static_cast<unsigned long long>(st.latency_roi_ns.count()));
  std::printf(
      "auv-homing: vision per frame: full p50 %.2f p99 %.2f ms, ROI p50 %.2f p99 %.2f "
      "ms; tracker p50 %.2f p99 %.2f ms; control deadline misses %llu of %llu\n",
      ms(st.vision_full_ns.percentileNs(0.5)), ms(st.vision_full_ns.percentileNs(0.99)),
      ms(st.vision_roi_ns.percentileNs(0.5)), ms(st.vision_roi_ns.percentileNs(0.99)),
      ms(st.tracker_ns.percentileNs(0.5)), ms(st.tracker_ns.percentileNs(0.99)),
      static_cast<unsigned long long>(run.control_deadline_misses),
      static_cast<unsigned long long>(run.control_cycles));
  std::printf("auv-homing: thrusters: %llu commands sent, last command zero: %s\n",
              static_cast<unsigned long long>(s.thrusters().counters().commands_sent), [&] {
                for (std::int16_t c : s.thrusters().lastCommand()) {
                  if (c != 0) return "no";
                }
                return "yes";
              }());
}

int run(const Options& o) {
  ssl::Result<ssl::sim::SimConfig> simcfg = ssl::sim::io::loadSimConfig(o.vehicle, o.world);
  if (!simcfg) {
    std::cerr << "auv-homing: " << simcfg.error().message << "\n";
    return 1;
  }
  ssl::Result<ssl::sim::SimWorld> world = ssl::sim::SimWorld::create(*simcfg, o.seed);
  if (!world) {
    std::cerr << "auv-homing: " << world.error().message << "\n";
    return 1;
  }
  ssl::service::ServiceParams params;
  const ssl::sim::SimNodesConfig nodes;
  if (ssl::Status s = ssl::service::applySimVehicle(*simcfg, nodes, params); !s) {
    std::cerr << "auv-homing: " << s.error().message << "\n";
    return 1;
  }
  params.node.node_id = 1;
  params.controller.period_s = 0.05;

  ssl::sim::SimTimeClock sim_clock(*world);
  ssl::hal::SteadyClock steady;
  const ssl::hal::Clock& clock =
      o.lockstep ? static_cast<const ssl::hal::Clock&>(sim_clock) : steady;
  ssl::sim::SimHal hal(*world, clock, nodes,
                       o.lockstep ? ssl::sim::SimCameraDevice::SleepFn{}
                                  : ssl::sim::SimCameraDevice::SleepFn([](std::int64_t ns) {
                                      std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
                                    }));
  // The simulated vehicle's kill switch and leak sensor: never asserted in these runs.
  ssl::hal::mock::MockGpioInput kill(0, false);
  ssl::hal::mock::MockGpioInput leak(0, false);
  ssl::service::ServiceIo io{&hal.camera(), &hal.canBus(), &kill, &leak, nullptr};
  auto service = ssl::service::HomingService::create(params, io, clock.nowNs());
  if (!service) {
    std::cerr << "auv-homing: " << service.error().message << "\n";
    return 1;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  ssl::control::HomingState last = ssl::control::HomingState::kSearch;
  const std::int64_t t0 = clock.nowNs();
  ssl::service::RunOptions ro;
  ro.control_rate_hz = 1.0 / params.controller.period_s;
  ro.duration_ns = static_cast<std::int64_t>(o.duration_s * 1e9);
  ro.on_record = [&](const ssl::service::ControlRecord& r) {
    if (!o.quiet) printRecord(r, last, t0);
  };
  if (!o.quiet) {
    std::printf("auv-homing: %s simulation, world %s; state SEARCH\n",
                o.lockstep ? "lock-step" : "real-time", o.world.c_str());
  }
  ssl::service::RunSummary summary;
  if (o.lockstep) {
    summary = ssl::service::runLockstep(
        **service, clock, [&](std::int64_t dt) { hal.advance(dt); }, ro, g_stop);
  } else {
    // The world runs in its own thread, paced to the wall clock, in 2 ms slices.
    std::atomic<bool> sim_stop{false};
    std::thread sim_thread([&] {
      ssl::sim::io::RealTimePacer pacer;
      pacer.start(world->timeNs());
      while (!sim_stop.load(std::memory_order_relaxed)) {
        hal.advance(2'000'000);
        (void)pacer.waitUntil(world->timeNs());
      }
    });
    summary = ssl::service::runThreads(**service, clock, ro, g_stop);
    sim_stop.store(true);
    sim_thread.join();
  }
  printSummary(**service, summary);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  Options o;
  if (const int rc = parse(args, o); rc >= 0) return rc;
  return run(o);
}
