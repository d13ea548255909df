// auv-homing: the homing service. Runs against the simulator (default) or the vehicle's HAL.
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "config/service_config.hpp"
#include "drivers/gpiod_line.hpp"
#include "drivers/socketcan_bus.hpp"
#include "drivers/v4l2_camera.hpp"
#include "hal/clock.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "recording/recorder.hpp"
#include "recording/recording_manifest.hpp"
#include "recording/recording_taps.hpp"
#include "recording/replay_hal.hpp"
#include "rt_setup.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim/io/real_time_pacer.hpp"
#include "sim/io/sim_yaml.hpp"
#include "sim_params.hpp"
#include "systemd_notify.hpp"
#include "telemetry.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void onSignal(int /*sig*/) { g_stop.store(true); }

struct Options {
  std::string config = SSL_DEFAULT_CONFIG;
  bool check_config = false;
  // Overrides of the configuration file's sim section and telemetry path (empty / < 0: none).
  std::string vehicle;
  std::string world;
  std::string telemetry;
  int lockstep = -1;  // 1: --lockstep, 0: --realtime
  double duration_s = -1.0;
  double seed = -1.0;
  bool quiet = false;
  bool config_given = false;
  // Record and replay (app/recording).
  std::string record_dir;
  int record_every = 1;
  ssl::recording::FrameFormat record_format = ssl::recording::FrameFormat::kPng;
  std::string replay_dir;
  bool as_fast_as_possible = false;
  // Development on the simulator only: files writable by others warn instead of refusing.
  bool insecure_files = false;
};

// The lock-step tick (runLockstep's default; a recording keeps the one it was made with).
constexpr std::int64_t kLockstepTickNs = 2'000'000;

constexpr const char* kUsage =
    "usage: auv-homing [--config FILE] [--check-config] [--world FILE] [--vehicle FILE]\n"
    "                  [--lockstep | --realtime] [--duration S] [--seed N] [--telemetry CSV]\n"
    "                  [--record DIR [--record-every N] [--record-format png|raw]]\n"
    "                  [--replay DIR [--as-fast-as-possible]] [--insecure-files] [--quiet]\n"
    "                  [--help] [--version]\n"
    "\n"
    "The homing service: search, align, home, dock. On the vehicle (hal: linux) or against\n"
    "the built-in simulator (hal: sim), as the configuration file says.\n"
    "  --config FILE    the configuration (default: " SSL_DEFAULT_CONFIG
    ")\n"
    "  --check-config   load and check the configuration, print what it says, exit\n"
    "  --world FILE     simulator: the scenario (sim/config/tank.yaml: experiment A)\n"
    "  --vehicle FILE   simulator: the vehicle (sim/config/starbug.yaml)\n"
    "  --lockstep       simulator: deterministic, as fast as the CPU allows\n"
    "  --realtime       simulator: paced against the wall clock (the default)\n"
    "  --duration S     stop after S seconds of (simulated) time; default: until SIGTERM\n"
    "  --seed N         simulator seed (noise, gusts)\n"
    "  --telemetry CSV  telemetry log (overrides telemetry.path; 'none' for no log)\n"
    "  --record DIR     record the frames, the CAN traffic (both ways) and a manifest into DIR\n"
    "  --record-every N record one frame in N (default 1: every frame)\n"
    "  --record-format F  png (lossless, compressed; the default) or raw (uncompressed PGM)\n"
    "  --replay DIR     play a recording back instead of the HAL (with its recorded config\n"
    "                   unless --config is given), at the recorded pace\n"
    "  --as-fast-as-possible  replay: lock-step, deterministic, as fast as the CPU allows\n"
    "  --insecure-files development, hal: sim only: run although a configuration file (or one\n"
    "                   it names) is writable by another user or owned by one (a warning);\n"
    "                   without it, and always with hal: linux, such a file stops the start\n"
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
    } else if (a == "--config") {
      if (!value(o.config)) return 2;
      o.config_given = true;
    } else if (a == "--record") {
      if (!value(o.record_dir)) return 2;
    } else if (a == "--replay") {
      if (!value(o.replay_dir)) return 2;
    } else if (a == "--as-fast-as-possible") {
      o.as_fast_as_possible = true;
    } else if (a == "--record-format") {
      if (!value(v)) return 2;
      const auto f = ssl::recording::parseFrameFormat(v);
      if (!f) {
        std::cerr << "auv-homing: --record-format: expected png or raw, got '" << v << "'\n";
        return 2;
      }
      o.record_format = *f;
    } else if (a == "--record-every") {
      if (!value(v)) return 2;
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || n < 1 || n > 1'000'000) {
        std::cerr << "auv-homing: --record-every: expected an integer >= 1, got '" << v << "'\n";
        return 2;
      }
      o.record_every = static_cast<int>(n);
    } else if (a == "--insecure-files") {
      o.insecure_files = true;
    } else if (a == "--check-config") {
      o.check_config = true;
    } else if (a == "--telemetry") {
      if (!value(o.telemetry)) return 2;
    } else if (a == "--realtime") {
      o.lockstep = 0;
    } else if (a == "--world") {
      if (!value(o.world)) return 2;
    } else if (a == "--vehicle") {
      if (!value(o.vehicle)) return 2;
    } else if (a == "--lockstep") {
      o.lockstep = 1;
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
        o.seed = d;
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
      "%llu detect errors, %llu repeated (frozen) frames dropped, %llu camera errors, %llu "
      "frames missed (vision behind), %llu observations dropped\n",
      1e-9 * static_cast<double>(run.ran_ns), static_cast<unsigned long long>(st.frames),
      static_cast<unsigned long long>(st.full_frames),
      static_cast<unsigned long long>(st.roi_frames),
      static_cast<unsigned long long>(st.frames_with_three),
      static_cast<unsigned long long>(st.detect_errors),
      static_cast<unsigned long long>(st.frozen_frames),
      static_cast<unsigned long long>(st.camera_errors),
      static_cast<unsigned long long>(st.frames_missed),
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
  std::printf(
      "auv-homing: CPU per frame: vision full p50 %.2f p99 %.2f ms, ROI p50 %.2f p99 %.2f ms; "
      "tracker p50 %.2f p99 %.2f ms\n",
      ms(st.vision_cpu_full_ns.percentileNs(0.5)), ms(st.vision_cpu_full_ns.percentileNs(0.99)),
      ms(st.vision_cpu_roi_ns.percentileNs(0.5)), ms(st.vision_cpu_roi_ns.percentileNs(0.99)),
      ms(st.tracker_cpu_ns.percentileNs(0.5)), ms(st.tracker_cpu_ns.percentileNs(0.99)));
  if (s.helperThreads() > 0) {
    // Whether the helpers help: each full frame's coarse pass is kCoarseBands bands (none in
    // lock-step, which starts no helper threads).
    std::printf("auv-homing: vision helpers: %d thread(s) did %llu of %llu coarse-pass bands\n",
                s.helperThreads(), static_cast<unsigned long long>(s.helperPool().helped()),
                static_cast<unsigned long long>(ssl::Detector::kCoarseBands * st.full_frames));
  }
  std::printf("auv-homing: thrusters: %llu commands sent, last command zero: %s\n",
              static_cast<unsigned long long>(s.thrusters().counters().commands_sent), [&] {
                for (std::int16_t c : s.thrusters().lastCommand()) {
                  if (c != 0) return "no";
                }
                return "yes";
              }());
}

ssl::service::TelemetryRecord telemetryOf(const ssl::service::ControlRecord& r, std::int64_t t0_ns,
                                          const ssl::sim::SimWorld* world) {
  ssl::service::TelemetryRecord t;
  t.t_s = 1e-9 * static_cast<double>(r.t_ns - t0_ns);
  t.state = r.out.state;
  t.landmarks = static_cast<std::uint8_t>(std::clamp(r.landmarks, 0, 255));
  t.failsafe_reasons = r.out.failsafe.active;
  t.yaw_rad = r.sensors.attitude.yaw_rad;
  t.yaw_demand_rad = r.out.yaw_demand_rad;
  t.depth_m = r.sensors.depth_m;
  t.depth_demand_m = r.out.depth_demand_m;
  const bool seen = r.track_status == ssl::tracking::TrackStatus::kTracking;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  t.range_m = seen ? r.range_m : nan;
  t.target_x_m = seen ? r.target_vehicle_m.x() : nan;
  t.target_y_m = seen ? r.target_vehicle_m.y() : nan;
  t.target_z_m = seen ? r.target_vehicle_m.z() : nan;
  t.confidence = r.confidence;
  t.collision_adc = r.sensors.collision_adc;
  for (std::size_t i = 0; i < t.thruster_cmd.size(); ++i) {
    t.thruster_cmd[i] = i < static_cast<std::size_t>(r.out.thruster_count)
                            ? static_cast<float>(r.out.thrusters[static_cast<Eigen::Index>(i)])
                            : 0.0F;
  }
  t.latency_ms = r.latency_ms;
  t.deadline_misses = r.deadline_misses;
  if (world != nullptr) {
    // Read in the telemetry thread while the world may be stepping: a sample, for plots.
    const ssl::sim::Truth truth = world->truth();
    t.true_target_x_m = truth.target_in_body_m.x();
    t.true_target_y_m = truth.target_in_body_m.y();
    t.true_target_z_m = truth.target_in_body_m.z();
    t.true_range_m = truth.target_in_body_m.norm();
  } else {
    t.true_target_x_m = t.true_target_y_m = t.true_target_z_m = t.true_range_m = nan;
  }
  return t;
}

void printRecorderSummary(const ssl::recording::Recorder& r) {
  const ssl::recording::RecorderCounters c = r.counters();
  auto ms = [](std::int64_t ns) { return 1e-6 * static_cast<double>(ns); };
  std::printf(
      "auv-homing: recorded %llu frames (%s) and %llu CAN frames in %s: %llu frames left out "
      "(--record-every), %llu dropped (recorder behind), %llu CAN frames dropped, %llu write "
      "errors; encode + write CPU per frame p50 %.2f p99 %.2f ms\n",
      static_cast<unsigned long long>(c.frames_written),
      ssl::recording::frameFormatName(r.format()), static_cast<unsigned long long>(c.can_written),
      r.dir().c_str(), static_cast<unsigned long long>(c.frames_skipped),
      static_cast<unsigned long long>(c.frames_dropped + c.frames_wrong_size),
      static_cast<unsigned long long>(c.can_dropped),
      static_cast<unsigned long long>(c.write_errors), ms(r.writeTimes().percentileNs(0.5)),
      ms(r.writeTimes().percentileNs(0.99)));
}

void printReplaySummary(const ssl::recording::ReplayHal& r, bool lockstep) {
  const ssl::recording::ReplayCounters& c = r.counters();
  const ssl::recording::ReplaySendCounters s = r.sendCounters();
  std::printf(
      "auv-homing: replay: %llu frames delivered (%llu unreadable, %llu dropped, %llu manifest "
      "lines refused), %llu CAN frames received (%llu bad log lines)\n",
      static_cast<unsigned long long>(c.frames_delivered),
      static_cast<unsigned long long>(c.frames_unreadable),
      static_cast<unsigned long long>(c.frames_dropped),
      static_cast<unsigned long long>(c.manifest_errors),
      static_cast<unsigned long long>(c.can_delivered),
      static_cast<unsigned long long>(c.can_bad_lines));
  if (lockstep) {
    std::printf(
        "auv-homing: replay: the service sent %llu CAN frames: %llu as recorded, %llu differ, "
        "%llu beyond the recording (%llu recorded sends replayed)\n",
        static_cast<unsigned long long>(s.sent), static_cast<unsigned long long>(s.as_recorded),
        static_cast<unsigned long long>(s.differing), static_cast<unsigned long long>(s.unrecorded),
        static_cast<unsigned long long>(c.can_sends_recorded));
  } else {
    // Paced, the service's threads run on the wall clock: its sends cannot fall on the
    // recorded microsecond, so only the counts are worth a line.
    std::printf("auv-homing: replay: the service sent %llu CAN frames (%llu recorded)\n",
                static_cast<unsigned long long>(s.sent),
                static_cast<unsigned long long>(c.can_sends_recorded));
  }
}

int run(const Options& o) {
  // A replay reads its manifest first: it names the configuration the run used.
  std::optional<ssl::recording::Manifest> manifest;
  if (!o.replay_dir.empty()) {
    ssl::Result<ssl::recording::Manifest> m = ssl::recording::loadManifest(o.replay_dir);
    if (!m) {
      std::cerr << "auv-homing: replay: " << m.error().message << "\n";
      return 1;
    }
    manifest = std::move(m).value();
  }
  const bool replaying = manifest.has_value();
  const std::string config_path =
      replaying && !o.config_given && !manifest->header.config_path.empty()
          ? manifest->header.config_path
          : o.config;
  // The files that say what the service does must be writable by root or its own user only
  // (sshd's StrictModes): the configuration before it is parsed, then the files it names.
  const ssl::config::FileTrust trust = ssl::config::processFileTrust();
  std::vector<std::string> untrusted;  // what --insecure-files let through
  auto trusted = [&](const std::vector<ssl::config::InputFile>& files) {
    for (const ssl::config::InputFile& f : files) {
      if (ssl::Status s = ssl::config::checkTrustedFiles({f}, trust); !s) {
        if (!o.insecure_files) {
          std::cerr << "auv-homing: refusing to start: " << s.error().message << "\n";
          return false;
        }
        untrusted.push_back(s.error().message);
      }
    }
    return true;
  };
  if (!trusted({{"", config_path}})) return 1;
  ssl::Result<ssl::config::ServiceConfig> loaded = ssl::config::loadServiceConfig(config_path);
  if (!loaded) {
    std::cerr << "auv-homing: " << loaded.error().message << "\n";
    return 1;
  }
  ssl::config::ServiceConfig& cfg = *loaded;
  const bool sim = cfg.hal == ssl::config::HalKind::kSim;
  if (o.insecure_files && !sim) {
    std::cerr << "auv-homing: --insecure-files is for development on the simulator; refused "
                 "with hal: linux ("
              << cfg.path << ")\n";
    return 1;
  }
  std::string vehicle_file = o.vehicle;
  std::string world_file = o.world;
  if (replaying && sim) {
    // The simulator's files define the camera model, the target and the thrusters.
    if (vehicle_file.empty()) vehicle_file = manifest->header.sim_vehicle_path;
    if (world_file.empty()) world_file = manifest->header.sim_world_path;
  }
  if (sim && (!world_file.empty() || !vehicle_file.empty())) {
    ssl::Result<ssl::sim::SimConfig> s =
        ssl::sim::io::loadSimConfig(vehicle_file.empty() ? cfg.sim.vehicle_path : vehicle_file,
                                    world_file.empty() ? cfg.sim.world_path : world_file);
    if (!s) {
      std::cerr << "auv-homing: " << s.error().message << "\n";
      return 1;
    }
    cfg.sim.config = *s;
    if (!world_file.empty()) cfg.sim.world_path = world_file;
    if (!vehicle_file.empty()) cfg.sim.vehicle_path = vehicle_file;
  }
  {
    std::vector<ssl::config::InputFile> named = ssl::config::inputFiles(cfg);
    if (!named.empty() && named.front().field.empty()) named.erase(named.begin());  // checked
    if (!trusted(named)) return 1;
    for (const std::string& m : untrusted) {
      std::cerr << "auv-homing: warning (--insecure-files): " << m << "\n";
    }
  }
  if (replaying) {
    const ssl::Result<std::uint64_t> h = ssl::recording::hashFile(cfg.path);
    if (h && *h != manifest->header.config_hash) {
      std::cerr << "auv-homing: replay: warning: " << cfg.path
                << " is not the configuration the recording was made with (its bytes differ): "
                   "the outputs may differ\n";
    }
  }
  if (o.lockstep >= 0) cfg.sim.realtime = o.lockstep == 0;
  if (o.duration_s >= 0.0) cfg.sim.duration_s = o.duration_s;
  if (o.seed >= 0.0) cfg.sim.seed = static_cast<std::uint64_t>(o.seed);
  if (!o.telemetry.empty()) cfg.telemetry.path = o.telemetry == "none" ? "" : o.telemetry;

  ssl::service::ServiceParams params = ssl::service::serviceParamsOf(cfg);
  const ssl::sim::SimNodesConfig nodes;
  if (sim) {
    if (ssl::Status s = ssl::service::applySimVehicle(*cfg.sim.config, nodes, params); !s) {
      std::cerr << "auv-homing: " << o.config << ": " << s.error().message << "\n";
      return 1;
    }
  }
  if (o.check_config) {
    std::printf(
        "auv-homing: %s: OK (hal: %s, camera %dx%d, %zu thrusters, %d particles, "
        "control %.0f Hz%s%s)\n",
        cfg.path.c_str(), ssl::config::halName(cfg.hal), params.camera.model->intrinsics().width,
        params.camera.model->intrinsics().height, params.can.thrusters.count,
        params.tracker.num_particles, 1.0 / params.controller.period_s, sim ? ", world " : "",
        sim ? cfg.sim.world_path.c_str() : "");
    return 0;
  }
  const bool lockstep =
      replaying ? (o.as_fast_as_possible || o.lockstep == 1) : (sim && !cfg.sim.realtime);
  if (replaying) {
    // A replay is a desktop tool: real-time scheduling is used where allowed, never required.
    cfg.threads.require_rt = false;
    cfg.threads.lock_memory = false;
  }

  if (cfg.threads.lock_memory) {
    if (ssl::Status s = ssl::service::lockMemory(); !s) {
      std::cerr << "auv-homing: " << s.error().message << "\n";
      if (cfg.threads.require_rt) return 1;
    }
  }

  // The HAL: the simulated vehicle, or the Linux drivers.
  std::optional<ssl::sim::SimWorld> world;
  std::optional<ssl::sim::SimTimeClock> sim_clock;
  std::optional<ssl::sim::SimHal> sim_hal;
  ssl::hal::SteadyClock steady;
  const ssl::hal::Clock* clock = &steady;
  ssl::hal::mock::MockGpioInput sim_kill(0, false);
  ssl::hal::mock::MockGpioInput sim_leak(0, false);
  // A replay has no GPIO recorded: the kill switch reads "run" and the leak sensor "dry".
  ssl::hal::mock::MockGpioInput replay_kill(0, !params.kill_switch.kill_when_active);
  std::optional<ssl::recording::PacedClock> paced_clock;
  std::unique_ptr<ssl::recording::ReplayHal> replay;
  std::unique_ptr<ssl::drivers::V4l2Camera> v4l2;
  std::unique_ptr<ssl::drivers::SocketCanBus> can;
  std::unique_ptr<ssl::drivers::GpiodInput> kill_line;
  std::unique_ptr<ssl::drivers::GpiodInput> leak_line;
  std::unique_ptr<ssl::drivers::GpiodOutput> lights_line;
  ssl::service::ServiceIo io;
  auto sleep_ns = [](std::int64_t ns) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
  };
  if (replaying) {
    ssl::recording::ReplayHal::Options ropt;
    if (!lockstep) {
      paced_clock.emplace(steady, manifest->header.start_ns);
      ropt.clock = &*paced_clock;
      ropt.sleep_for = sleep_ns;
    }
    ropt.on_error = [](const std::string& m) { std::cerr << "auv-homing: replay: " << m << "\n"; };
    auto r = ssl::recording::ReplayHal::open(o.replay_dir, std::move(*manifest), ropt);
    if (!r) {
      std::cerr << "auv-homing: replay: " << r.error().message << "\n";
      return 1;
    }
    replay = std::move(r).value();
    clock = &replay->clock();
    io = ssl::service::ServiceIo{&replay->camera(), &replay->canBus(), &replay_kill, &sim_leak,
                                 nullptr};
  } else if (sim) {
    ssl::Result<ssl::sim::SimWorld> w = ssl::sim::SimWorld::create(*cfg.sim.config, cfg.sim.seed);
    if (!w) {
      std::cerr << "auv-homing: " << w.error().message << "\n";
      return 1;
    }
    world.emplace(std::move(w).value());
    sim_clock.emplace(*world);
    if (lockstep) clock = &*sim_clock;
    sim_hal.emplace(*world, *clock, nodes,
                    lockstep ? ssl::sim::SimCameraDevice::SleepFn{}
                             : ssl::sim::SimCameraDevice::SleepFn([](std::int64_t ns) {
                                 std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
                               }));
    // The simulated vehicle's kill switch and leak sensor: never asserted in these runs.
    io = ssl::service::ServiceIo{&sim_hal->camera(), &sim_hal->canBus(), &sim_kill, &sim_leak,
                                 nullptr};
  } else {
    auto cam = ssl::drivers::V4l2Camera::create(cfg.camera.device);
    if (!cam) {
      std::cerr << "auv-homing: camera: " << cam.error().message << "\n";
      return 1;
    }
    v4l2 = std::move(cam).value();
    auto bus = ssl::drivers::SocketCanBus::open(cfg.can.bus);
    if (!bus) {
      std::cerr << "auv-homing: can: " << bus.error().message << "\n";
      return 1;
    }
    can = std::move(bus).value();
    if (cfg.gpio.kill_switch) {
      auto l = ssl::drivers::GpiodInput::open(cfg.gpio.kill_switch->line);
      if (!l) {
        std::cerr << "auv-homing: gpio.kill_switch: " << l.error().message << "\n";
        return 1;
      }
      kill_line = std::move(l).value();
    }
    if (cfg.gpio.leak) {
      auto l = ssl::drivers::GpiodInput::open(*cfg.gpio.leak);
      if (!l) {
        std::cerr << "auv-homing: gpio.leak: " << l.error().message << "\n";
        return 1;
      }
      leak_line = std::move(l).value();
    }
    if (cfg.gpio.lights) {
      auto l = ssl::drivers::GpiodOutput::open(cfg.gpio.lights->line);
      if (!l) {
        std::cerr << "auv-homing: gpio.lights: " << l.error().message << "\n";
        return 1;
      }
      lights_line = std::move(l).value();
    }
    io = ssl::service::ServiceIo{v4l2.get(), can.get(), kill_line.get(), leak_line.get(),
                                 lights_line.get()};
  }

  // A replay keeps the tick it was recorded with.
  const std::int64_t lockstep_tick_ns = replay && replay->manifest().header.tick_ns > 0
                                            ? replay->manifest().header.tick_ns
                                            : kLockstepTickNs;

  // Recording: taps between the service and its camera and bus (declared before the service,
  // which sends a last zero through them when it is destroyed).
  std::unique_ptr<ssl::recording::Recorder> recorder;
  std::optional<ssl::recording::RecordingCamera> recording_camera;
  std::optional<ssl::recording::RecordingCanBus> recording_can;
  if (!o.record_dir.empty()) {
    ssl::recording::RecorderOptions ropt;
    ropt.dir = o.record_dir;
    ropt.record_every = o.record_every;
    ssl::recording::RecordingHeader& h = ropt.header;
    const ssl::hal::CameraFormat fmt = io.camera->format();
    h.width = fmt.width;
    h.height = fmt.height;
    h.frame_rate_hz = fmt.frame_rate_hz;
    h.format = o.record_format;
    h.start_ns = clock->nowNs();
    h.tick_ns = lockstep ? lockstep_tick_ns : 0;
    std::error_code ec;
    h.config_path = std::filesystem::absolute(cfg.path, ec).string();
    if (const ssl::Result<std::uint64_t> hash = ssl::recording::hashFile(cfg.path); hash) {
      h.config_hash = *hash;
    }
    if (sim) {
      h.sim_vehicle_path = std::filesystem::absolute(cfg.sim.vehicle_path, ec).string();
      h.sim_world_path = std::filesystem::absolute(cfg.sim.world_path, ec).string();
    }
    ropt.can_interface = replaying ? "replay0" : sim ? "sim0" : cfg.can.bus.interface;
    ropt.config_file = cfg.path;
    auto r = ssl::recording::Recorder::open(
        ropt, [](const std::string& m) { std::cerr << "auv-homing: " << m << "\n"; });
    if (!r) {
      std::cerr << "auv-homing: record: " << r.error().message << "\n";
      return 1;
    }
    recorder = std::move(r).value();
    recording_camera.emplace(*io.camera, *recorder);
    recording_can.emplace(*io.can, *recorder, *clock);
    io.camera = &*recording_camera;
    io.can = &*recording_can;
  }
  auto service = ssl::service::HomingService::create(params, io, clock->nowNs());
  if (!service) {
    std::cerr << "auv-homing: " << service.error().message << "\n";
    return 1;
  }

  std::optional<ssl::service::TelemetryWriter> telemetry;
  if (!cfg.telemetry.path.empty()) {
    const std::string path = ssl::service::expandLogPath(cfg.telemetry.path, std::time(nullptr));
    ssl::service::TelemetryWriter::Options topt;
    topt.thruster_count = static_cast<int>(params.can.thrusters.count);
    topt.rate_hz = cfg.telemetry.rate_hz;
    auto w = ssl::service::TelemetryWriter::open(path, topt);
    if (!w) {
      std::cerr << "auv-homing: telemetry: " << w.error().message << "\n";
      return 1;
    }
    telemetry.emplace(std::move(w).value());
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  ssl::control::HomingState last = ssl::control::HomingState::kSearch;
  const std::int64_t t0 = clock->nowNs();
  std::atomic<bool> rt_failed{false};
  std::int64_t last_watchdog_ns = 0;
  ssl::service::RunOptions ro;
  ro.control_rate_hz = 1.0 / params.controller.period_s;
  ro.duration_ns = static_cast<std::int64_t>(cfg.sim.duration_s * 1e9);
  if (replay) {
    // The recording's length, unless --duration says otherwise.
    ro.duration_ns = o.duration_s >= 0.0 ? static_cast<std::int64_t>(o.duration_s * 1e9)
                                         : replay->endNs() - replay->startNs();
  }
  ro.on_record = [&](const ssl::service::ControlRecord& r) {
    if (!o.quiet) printRecord(r, last, t0);
    if (telemetry) {
      if (ssl::Status s = telemetry->write(telemetryOf(r, t0, world ? &*world : nullptr)); !s) {
        std::cerr << "auv-homing: telemetry: " << s.error().message << "\n";
        telemetry.reset();
      }
    }
    // The watchdog is fed while the controller produces records: a stalled loop stops it.
    const std::int64_t now = steady.nowNs();
    if (now - last_watchdog_ns > 500'000'000) {
      (void)ssl::service::systemd::watchdog();
      last_watchdog_ns = now;
    }
  };
  ro.on_thread_start = [&](const char* name) {
    const ssl::config::ThreadsSection& t = cfg.threads;
    const std::string n(name);
    const ssl::service::ThreadPolicy& p = n == "vision"          ? t.vision
                                          : n == "vision_helper" ? t.vision_helper
                                          : n == "tracker"       ? t.tracker
                                          : n == "control"       ? t.control
                                                                 : t.can;
    if (ssl::Status s = ssl::service::applyThreadPolicy(p); !s) {
      std::cerr << "auv-homing: " << s.error().message << "\n";
      if (t.require_rt) {
        rt_failed.store(true);
        g_stop.store(true);
      }
    }
  };
  if (!o.quiet) {
    if (replay) {
      std::printf("auv-homing: replay of %s (%s, %.1f s, %zu frames); config %s; state SEARCH\n",
                  o.replay_dir.c_str(), lockstep ? "as fast as possible" : "at the recorded pace",
                  1e-9 * static_cast<double>(ro.duration_ns), replay->manifest().frames.size(),
                  cfg.path.c_str());
    } else {
      std::printf("auv-homing: %s (hal: %s%s); state SEARCH\n", cfg.path.c_str(),
                  ssl::config::halName(cfg.hal),
                  sim ? (lockstep ? ", lock-step" : ", real time") : "");
      if (sim) std::printf("auv-homing: world %s\n", cfg.sim.world_path.c_str());
    }
    if (recorder) std::printf("auv-homing: recording into %s\n", recorder->dir().c_str());
  }
  (void)ssl::service::systemd::ready();
  ssl::service::RunSummary summary;
  if (recorder && !lockstep) recorder->start();
  if (lockstep) {
    // Lock-step: the recorder writes between ticks, in this thread (nothing is dropped).
    summary = ssl::service::runLockstep(
        **service, *clock,
        [&](std::int64_t dt) {
          if (replay) {
            replay->advance(dt);
          } else {
            sim_hal->advance(dt);
          }
          if (recorder) recorder->drain();
        },
        ro, g_stop, lockstep_tick_ns);
  } else if (replay) {
    // The feeder hands frames and CAN lines over as the paced clock reaches them.
    paced_clock->start();
    std::atomic<bool> feed_stop{false};
    std::thread feeder([&] {
      while (!feed_stop.load(std::memory_order_relaxed)) {
        replay->deliverUntil(clock->nowNs());
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
    summary = ssl::service::runThreads(**service, *clock, ro, g_stop);
    feed_stop.store(true);
    feeder.join();
  } else if (sim) {
    // The world runs in its own thread, paced to the wall clock, in 2 ms slices.
    std::atomic<bool> sim_stop{false};
    std::thread sim_thread([&] {
      ssl::sim::io::RealTimePacer pacer;
      pacer.start(world->timeNs());
      while (!sim_stop.load(std::memory_order_relaxed)) {
        sim_hal->advance(2'000'000);
        (void)pacer.waitUntil(world->timeNs());
      }
    });
    summary = ssl::service::runThreads(**service, *clock, ro, g_stop);
    sim_stop.store(true);
    sim_thread.join();
  } else {
    summary = ssl::service::runThreads(**service, *clock, ro, g_stop);
  }
  (void)ssl::service::systemd::stopping();
  if (recorder) {
    if (ssl::Status s = recorder->finish(clock->nowNs()); !s) {
      std::cerr << "auv-homing: record: " << s.error().message << "\n";
    }
  }
  if (telemetry) {
    (void)telemetry->close();
    if (!o.quiet) {
      std::printf(
          "auv-homing: telemetry: %llu rows in %s (plot: scripts/plot-telemetry.py %s "
          "OUTDIR)\n",
          static_cast<unsigned long long>(telemetry->rowsWritten()), telemetry->path().c_str(),
          telemetry->path().c_str());
    }
  }
  printSummary(**service, summary);
  if (recorder) printRecorderSummary(*recorder);
  if (replay) printReplaySummary(*replay, lockstep);
  return rt_failed.load() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  Options o;
  if (const int rc = parse(args, o); rc >= 0) return rc;
  return run(o);
}
