// auv-homing: the homing service. Runs against the simulator (default) or the vehicle's HAL.
//
// The program, in the order it runs (one file each, in app/auv_homing):
//   command_line.cpp          the flags (Options)
//   startup.cpp               the configuration: file trust, overrides, the service's params
//   sim_hal_assembly.cpp      the HAL: the simulator,
//   replay_hal_assembly.cpp     a recording played back (--replay),
//   linux_hal_assembly.cpp      or the vehicle's drivers
//   attach_recording.cpp      --record: taps between the service and its camera and bus
//   run_mode.cpp              the run: lock-step, or the service's threads in real time
//   console_report.cpp        what it prints: the start, the state changes, the exit summary
#include <algorithm>
#include <atomic>
#include <csignal>
#include <ctime>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "attach_recording.hpp"
#include "command_line.hpp"
#include "console_report.hpp"
#include "hal/clock.hpp"
#include "hal_bundle.hpp"
#include "homing_service.hpp"
#include "node_identity.hpp"
#include "rt_setup.hpp"
#include "run_mode.hpp"
#include "service_runner.hpp"
#include "sim/sim_world.hpp"
#include "startup.hpp"
#include "systemd_notify.hpp"
#include "telemetry.hpp"
#include "telemetry_row.hpp"

namespace ssl::auv_homing {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void onSignal(int /*sig*/) { g_stop.store(true); }

int fail(const Error& e) {
  std::cerr << "auv-homing: " << e.message << "\n";
  return 1;
}

// mlockall when the configuration asks; false if it failed and real time is required.
bool lockMemoryAsConfigured(const config::ThreadsSection& threads) {
  if (!threads.lock_memory) return true;
  if (Status s = auv_homing::configureAllocatorForLockedMemory(); !s) {
    std::cerr << "auv-homing: " << s.error().message << "\n";
  }
  if (Status s = auv_homing::lockMemory(); !s) {
    std::cerr << "auv-homing: " << s.error().message << "\n";
    if (threads.require_rt) return false;
  }
  return true;
}

// The HAL the configuration (or --replay) names.
Result<HalBundle> assembleHal(const Options& o, Startup& s) {
  if (s.replaying) {
    return assembleReplayHal(o.replay_dir, std::move(*s.manifest), s.params.kill_switch,
                             s.lockstep);
  }
  if (s.sim) return assembleSimHal(s.config, s.lockstep);
  return assembleLinuxHal(s.config);
}

// The configured policy of the service thread `name` ("vision", "tracker", ...).
const auv_homing::ThreadPolicy& threadPolicyOf(const config::ThreadsSection& t,
                                               const std::string& name) {
  return name == "vision"          ? t.vision
         : name == "vision_helper" ? t.vision_helper
         : name == "tracker"       ? t.tracker
         : name == "control"       ? t.control
         : name == "telemetry"     ? t.telemetry
                                   : t.can;
}

// The simulator's true target position, sampled while the world may be stepping (for plots).
std::optional<Eigen::Vector3d> trueTarget(const sim::SimWorld* world) {
  if (world == nullptr) return std::nullopt;
  return world->truth().target_in_body_m;
}

// systemd's READY=1 and WATCHDOG=1 through the runner's liveness monitor: the keep-alive
// every quarter of WatchdogSec (three in a row may be withheld by a short stall before
// systemd acts), every 500 ms outside systemd's watchdog (a no-op without NOTIFY_SOCKET); the
// budgets from the camera's frame rate, the control period and the CAN thread's period.
void configureWatchdog(RunOptions& ro, const HalBundle& bundle) {
  ro.on_ready = [] { (void)systemd::ready(); };
  ro.on_keepalive = [] { (void)systemd::watchdog(); };
  if (const std::optional<std::int64_t> w = systemd::watchdogIntervalNs()) {
    ro.keepalive_period_ns = std::max<std::int64_t>(*w / 4, 1);
  }
  const double fps = bundle.io.camera->format().frame_rate_hz;
  // A camera that does not say (0) is taken as 10 fps: a generous budget rather than none.
  const auto frame_ns = static_cast<std::int64_t>(1e9 / (fps > 0.0 ? fps : 10.0));
  ro.liveness =
      livenessBudgetsFor(frame_ns, kVisionAcquireTimeoutNs,
                         static_cast<std::int64_t>(1e9 / ro.control_rate_hz), ro.can_period_ns);
}

// The exit status after an accepted RestartNode (sysexits' EX_TEMPFAIL).
constexpr int kExitRestart = 75;

int run(const Options& o) {
  // The configuration.
  Result<Startup> loaded = loadStartup(o);
  if (!loaded) return fail(loaded.error());
  Startup& startup = *loaded;
  const config::ServiceConfig& cfg = startup.config;
  if (o.check_config) {
    printConfigCheck(startup);
    return 0;
  }
  // Before any thread starts (the HAL's, the recorder's, the service's): see rt_setup.hpp.
  if (Status st = auv_homing::setThreadStackSize(auv_homing::kServiceThreadStackBytes); !st) {
    std::cerr << "auv-homing: " << st.error().message << "\n";
  }
  if (!lockMemoryAsConfigured(cfg.threads)) return 1;

  // The HAL, the recording taps on it, the service on them.
  Result<HalBundle> assembled = assembleHal(o, startup);
  if (!assembled) return fail(assembled.error());
  HalBundle& bundle = *assembled;
  const hal::Clock& clock = *bundle.clock;
  std::unique_ptr<RecordingTaps> taps;
  if (!o.record_dir.empty()) {
    Result<std::unique_ptr<RecordingTaps>> t = attachRecording(o, startup, bundle);
    if (!t) return fail(t.error());
    taps = std::move(t).value();
  }
  recording::Recorder* recorder = taps ? taps->recorder.get() : nullptr;
  startup.params.identity = auv_homing::nodeIdentity(SSL_VERSION, SSL_VCS_COMMIT);
  Result<std::unique_ptr<auv_homing::HomingService>> created =
      auv_homing::HomingService::create(startup.params, bundle.io, clock.nowNs());
  if (!created) return fail(created.error());
  auv_homing::HomingService& homing = **created;

  std::optional<auv_homing::TelemetryWriter> telemetry;
  if (!cfg.telemetry.path.empty()) {
    const std::string path = auv_homing::expandLogPath(cfg.telemetry.path, std::time(nullptr));
    auv_homing::TelemetryWriter::Options topt;
    topt.thruster_count = static_cast<int>(startup.params.can.thrusters.count);
    topt.rate_hz = cfg.telemetry.rate_hz;
    auto w = auv_homing::TelemetryWriter::open(path, topt);
    if (!w) return fail(w.error().withContext("telemetry"));
    telemetry.emplace(std::move(w).value());
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  // The run: each controller record is a state-change line and a telemetry row; each service
  // thread gets its configured policy; systemd hears READY=1 once every thread has run and
  // WATCHDOG=1 while they all advance (the runner's liveness monitor, in this thread).
  control::HomingState last = control::HomingState::kSearch;
  const std::int64_t t0 = clock.nowNs();
  std::atomic<bool> rt_failed{false};
  auv_homing::RunOptions ro;
  ro.control_rate_hz = 1.0 / startup.params.controller.period_s;
  ro.duration_ns = static_cast<std::int64_t>(cfg.sim.duration_s * 1e9);
  if (bundle.replay != nullptr) {
    // The recording's length, unless --duration says otherwise.
    ro.duration_ns = o.duration_s >= 0.0 ? static_cast<std::int64_t>(o.duration_s * 1e9)
                                         : bundle.replay->endNs() - bundle.replay->startNs();
  }
  ro.on_record = [&](const auv_homing::ControlRecord& r) {
    if (!o.quiet) printStateChange(r, last, t0);
    if (telemetry) {
      if (Status st = telemetry->write(telemetryOf(r, t0, trueTarget(bundle.world()))); !st) {
        std::cerr << "auv-homing: telemetry: " << st.error().message << "\n";
        telemetry.reset();
      }
    }
  };
  configureWatchdog(ro, bundle);
  ro.on_thread_start = [&](const char* name) {
    if (Status st = auv_homing::applyThreadPolicy(threadPolicyOf(cfg.threads, name)); !st) {
      std::cerr << "auv-homing: " << st.error().message << "\n";
      if (cfg.threads.require_rt) {
        rt_failed.store(true);
        g_stop.store(true);
      }
    }
  };
  if (!o.quiet) printStart(o, startup, bundle, ro.duration_ns, recorder);
  const auv_homing::RunSummary summary =
      runMode(homing, bundle, startup.lockstep, ro, g_stop, recorder);
  (void)auv_homing::systemd::stopping();

  // The exit summary.
  if (recorder != nullptr) {
    if (Status st = recorder->finish(clock.nowNs()); !st) {
      std::cerr << "auv-homing: record: " << st.error().message << "\n";
    }
  }
  if (telemetry) {
    (void)telemetry->close();
    if (!o.quiet) printTelemetrySummary(*telemetry);
  }
  printSummary(homing, summary);
  if (recorder != nullptr) printRecorderSummary(*recorder);
  if (bundle.replay != nullptr) printReplaySummary(*bundle.replay, startup.lockstep);
  if (homing.restartRequested()) {
    // Not 0: systemd's Restart=on-failure starts the program again (the unit also lists it
    // in RestartForceExitStatus, so it restarts whatever Restart= a site sets).
    std::cerr << "auv-homing: DroneCAN RestartNode: exiting with " << kExitRestart
              << " to be restarted\n";
    return kExitRestart;
  }
  return rt_failed.load() ? 1 : 0;
}

}  // namespace
}  // namespace ssl::auv_homing

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  ssl::auv_homing::Options o;
  if (const int rc = ssl::auv_homing::parseCommandLine(args, o); rc >= 0) return rc;
  return ssl::auv_homing::run(o);
}
