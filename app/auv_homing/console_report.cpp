// What auv-homing prints on stdout: the start, the state changes, the exit summary.
#include "console_report.hpp"

#include <cstdio>

namespace ssl::auv_homing {

void printConfigCheck(const Startup& s) {
  const config::ServiceConfig& cfg = s.config;
  const auv_homing::ServiceParams& params = s.params;
  std::printf(
      "auv-homing: %s: OK (hal: %s, camera %dx%d, %zu thrusters, %d particles, "
      "control %.0f Hz%s%s)\n",
      cfg.path.c_str(), config::halName(cfg.hal), params.camera.model->intrinsics().width,
      params.camera.model->intrinsics().height, params.can.thrusters.count,
      params.tracker.num_particles, 1.0 / params.controller.period_s, s.sim ? ", world " : "",
      s.sim ? cfg.sim.world_path.c_str() : "");
}

void printStart(const Options& o, const Startup& s, const HalBundle& bundle,
                std::int64_t duration_ns, const recording::Recorder* recorder) {
  const config::ServiceConfig& cfg = s.config;
  if (bundle.replay != nullptr) {
    std::printf("auv-homing: replay of %s (%s, %.1f s, %zu frames); config %s; state SEARCH\n",
                o.replay_dir.c_str(), s.lockstep ? "as fast as possible" : "at the recorded pace",
                1e-9 * static_cast<double>(duration_ns), bundle.replay->manifest().frames.size(),
                cfg.path.c_str());
  } else {
    std::printf("auv-homing: %s (hal: %s%s); state SEARCH\n", cfg.path.c_str(),
                config::halName(cfg.hal),
                s.sim ? (s.lockstep ? ", lock-step" : ", real time") : "");
    if (s.sim) std::printf("auv-homing: world %s\n", cfg.sim.world_path.c_str());
  }
  if (recorder != nullptr) std::printf("auv-homing: recording into %s\n", recorder->dir().c_str());
}

void printStateChange(const auv_homing::ControlRecord& r, control::HomingState& last,
                      std::int64_t t0_ns) {
  if (r.out.state == last) return;
  std::printf("[%8.2f s] %s -> %s", 1e-9 * static_cast<double>(r.t_ns - t0_ns),
              control::stateName(last), control::stateName(r.out.state));
  if (r.out.target_seen)
    std::printf("  (target at %.2f m, bearing %.1f deg)", r.out.range_m,
                r.out.bearing_rad * 57.29577951308232);
  if (r.out.failsafe.cause != 0)
    std::printf("  failsafe: %s", control::reasonName(r.out.failsafe.cause));
  std::printf("\n");
  std::fflush(stdout);
  last = r.out.state;
}

void printSummary(const auv_homing::HomingService& s, const auv_homing::RunSummary& run) {
  const auv_homing::ServiceStats& st = s.stats();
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
  // The fixed-rate loops (real time: both; lock-step: control only, CAN runs every tick).
  auto loop = [&](const char* name, const rt::DeadlineStats& d) {
    std::printf(
        "%s %llu cycles, %llu started a period or more late (%llu periods skipped), worst "
        "lateness %.2f ms, wake p99 %.3f ms, %llu overran their deadline",
        name, static_cast<unsigned long long>(d.cycles),
        static_cast<unsigned long long>(d.late_starts),
        static_cast<unsigned long long>(d.skipped_cycles), ms(d.worst_lateness_ns),
        ms(d.wake_latency.percentileNs(0.99)), static_cast<unsigned long long>(d.overruns));
  };
  std::printf("auv-homing: loop deadlines:");
  loop(" control", st.control_loop);
  if (st.can_loop.cycles > 0) loop("; can", st.can_loop);
  std::printf("\n");
  std::printf(
      "auv-homing: watchdog: %llu keep-alives; stalls (live -> stalled) vision %llu, tracker "
      "%llu, control %llu, can %llu\n",
      static_cast<unsigned long long>(run.keepalives),
      static_cast<unsigned long long>(run.stalls[0]),
      static_cast<unsigned long long>(run.stalls[1]),
      static_cast<unsigned long long>(run.stalls[2]),
      static_cast<unsigned long long>(run.stalls[3]));
  if (s.helperThreads() > 0) {
    // Whether the helpers help: each full frame's coarse pass is kCoarseBands bands (none in
    // lock-step, which starts no helper threads).
    std::printf("auv-homing: vision helpers: %d thread(s) did %llu of %llu coarse-pass bands\n",
                s.helperThreads(), static_cast<unsigned long long>(s.helperPool().helped()),
                static_cast<unsigned long long>(detect::Detector::kCoarseBands * st.full_frames));
  }
  std::printf("auv-homing: thrusters: %llu commands sent, last command zero: %s\n",
              static_cast<unsigned long long>(s.thrusters().counters().commands_sent), [&] {
                for (std::int16_t c : s.thrusters().lastCommand()) {
                  if (c != 0) return "no";
                }
                return "yes";
              }());
}

void printTelemetrySummary(const auv_homing::TelemetryWriter& telemetry) {
  std::printf(
      "auv-homing: telemetry: %llu rows in %s (plot: scripts/plot-telemetry.py %s "
      "OUTDIR)\n",
      static_cast<unsigned long long>(telemetry.rowsWritten()), telemetry.path().c_str(),
      telemetry.path().c_str());
}

void printRecorderSummary(const recording::Recorder& r) {
  const recording::RecorderCounters c = r.counters();
  auto ms = [](std::int64_t ns) { return 1e-6 * static_cast<double>(ns); };
  std::printf(
      "auv-homing: recorded %llu frames (%s) and %llu CAN frames in %s: %llu frames left out "
      "(--record-every), %llu dropped (recorder behind), %llu CAN frames dropped, %llu write "
      "errors; encode + write CPU per frame p50 %.2f p99 %.2f ms\n",
      static_cast<unsigned long long>(c.frames_written), recording::frameFormatName(r.format()),
      static_cast<unsigned long long>(c.can_written), r.dir().c_str(),
      static_cast<unsigned long long>(c.frames_skipped),
      static_cast<unsigned long long>(c.frames_dropped + c.frames_wrong_size),
      static_cast<unsigned long long>(c.can_dropped),
      static_cast<unsigned long long>(c.write_errors), ms(r.writeTimes().percentileNs(0.5)),
      ms(r.writeTimes().percentileNs(0.99)));
}

void printReplaySummary(const recording::ReplayHal& r, bool lockstep) {
  const recording::ReplayCounters& c = r.counters();
  const recording::ReplaySendCounters s = r.sendCounters();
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

}  // namespace ssl::auv_homing
