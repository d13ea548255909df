// soak-run: the homing service lock-step on the simulator for a long simulated time, in a
// world that keeps it busy; measures heap, handoffs and per-frame cost, start against end.
//
// usage: soak-run DURATION_S [--seed N] [--warmup S] [--window S] [--max-heap-growth-kib K]
//                 [--world FILE] [--progress S] [--verbose]
//   DURATION_S simulated seconds (e.g. 7200 for two hours). The world (tests/soak/
//   soak_world.yaml) gets a 120 s cycle repeated for the whole run: the target drifts 0.4 m
//   right, is taken out for 15 s (LOST -> SEARCH, reacquired when it is back), drifts back.
//   Heap in use (glibc mallinfo2: uordblks + hblkhd) is read after --warmup (default 120 s:
//   one whole cycle, every code path has run once) and at the end; per-frame figures are
//   compared between the first and the last --window simulated seconds after the warm-up
//   (default 600: ten minutes, less when the run is too short for two).
//   Exit status 0 when: heap growth after the warm-up <= --max-heap-growth-kib (default 256),
//   no handoff message lost (every one consumed or counted as dropped), the cycle kept
//   running (the target reacquired after every occlusion but the last) and the service never
//   went SAFE. 1 otherwise (the reason printed), 2 on bad arguments. --verbose prints every
//   state change; --progress S a line (time, heap, frames) every S simulated s (600).
#include <malloc.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "rt/latency_histogram.hpp"
#include "scenario_runner.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace {

using ssl::auv_homing::ServiceStats;
using ssl::control::HomingState;
using ssl::rt::LatencyHistogram;

constexpr double kCycleS = 120.0;

std::size_t heapInUseBytes() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

double processCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wallS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The cycle's events, one after another from t = 0 to the end of the run.
void appendCycles(double duration_s, std::vector<ssl::sim::TargetEvent>& schedule) {
  using ssl::sim::TargetEvent;
  using ssl::sim::TargetEventKind;
  for (double t = 0.0; t < duration_s; t += kCycleS) {
    TargetEvent right;
    right.t_s = t + 20.0;
    right.kind = TargetEventKind::kMove;
    right.by_m = Eigen::Vector3d(0.4, 0.0, 0.0);
    right.duration_s = 10.0;
    TargetEvent out;
    out.t_s = t + 50.0;
    out.kind = TargetEventKind::kRemove;
    TargetEvent back;
    back.t_s = t + 65.0;
    back.kind = TargetEventKind::kReplace;
    TargetEvent left = right;
    left.t_s = t + 95.0;
    left.by_m = Eigen::Vector3d(-0.4, 0.0, 0.0);
    for (const TargetEvent& e : {right, out, back, left}) {
      if (e.t_s < duration_s) schedule.push_back(e);
    }
  }
}

// Everything read at one instant of the run (fixed size: taking it allocates nothing).
struct Snapshot {
  double t_s = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  std::size_t heap_bytes = 0;
  ServiceStats stats;
};

// The samples `later` has beyond `earlier`, at quantile q (bucket upper edges, as
// LatencyHistogram::percentileNs), in ms; and their count.
double windowPercentileMs(const LatencyHistogram& earlier, const LatencyHistogram& later,
                          double q) {
  const std::uint64_t n = later.count() - earlier.count();
  if (n == 0) return 0.0;
  const auto want = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n)));
  std::uint64_t seen = 0;
  for (int i = 0; i < LatencyHistogram::kBuckets; ++i) {
    seen += later.bucketCount(i) - earlier.bucketCount(i);
    if (seen >= std::max<std::uint64_t>(want, 1)) {
      return 1e-6 * static_cast<double>(LatencyHistogram::bucketUpperNs(i));
    }
  }
  return 1e-6 * static_cast<double>(later.maxNs());
}

void printWindow(const char* name, const Snapshot& a, const Snapshot& b) {
  const ServiceStats& s0 = a.stats;
  const ServiceStats& s1 = b.stats;
  const std::uint64_t frames = s1.frames - s0.frames;
  const double per_frame = frames > 0 ? 1e3 / static_cast<double>(frames) : 0.0;
  std::printf(
      "soak-run: %s [%.0f, %.0f] s: %llu frames (%llu full, %llu ROI); per frame: wall %.2f ms, "
      "process CPU %.2f ms (simulator's rendering included)\n",
      name, a.t_s, b.t_s, static_cast<unsigned long long>(frames),
      static_cast<unsigned long long>(s1.full_frames - s0.full_frames),
      static_cast<unsigned long long>(s1.roi_frames - s0.roi_frames),
      (b.wall_s - a.wall_s) * per_frame, (b.cpu_s - a.cpu_s) * per_frame);
  std::printf(
      "soak-run: %s   vision CPU full p50 %.2f p99 %.2f ms, ROI p50 %.2f p99 %.2f ms; tracker "
      "CPU p50 %.2f p99 %.2f ms; frame -> command (simulated) full p50 %.1f p99 %.1f ms, ROI "
      "p50 %.1f p99 %.1f ms\n",
      name, windowPercentileMs(s0.vision_cpu_full_ns, s1.vision_cpu_full_ns, 0.5),
      windowPercentileMs(s0.vision_cpu_full_ns, s1.vision_cpu_full_ns, 0.99),
      windowPercentileMs(s0.vision_cpu_roi_ns, s1.vision_cpu_roi_ns, 0.5),
      windowPercentileMs(s0.vision_cpu_roi_ns, s1.vision_cpu_roi_ns, 0.99),
      windowPercentileMs(s0.tracker_cpu_ns, s1.tracker_cpu_ns, 0.5),
      windowPercentileMs(s0.tracker_cpu_ns, s1.tracker_cpu_ns, 0.99),
      windowPercentileMs(s0.latency_full_ns, s1.latency_full_ns, 0.5),
      windowPercentileMs(s0.latency_full_ns, s1.latency_full_ns, 0.99),
      windowPercentileMs(s0.latency_roi_ns, s1.latency_roi_ns, 0.5),
      windowPercentileMs(s0.latency_roi_ns, s1.latency_roi_ns, 0.99));
}

int usage() {
  std::fprintf(stderr,
               "usage: soak-run DURATION_S [--seed N] [--warmup S] [--window S] "
               "[--max-heap-growth-kib K] [--world FILE] [--progress S] [--verbose]\n");
  return 2;
}

bool number(const char* text, double* out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v < 0.0) return false;
  *out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  double duration_s = 0.0;
  double seed = 1.0;
  double warmup_s = kCycleS;
  double window_s = 600.0;
  double max_growth_kib = 256.0;
  bool verbose = false;
  double progress_s = 600.0;
  std::string world_path = SSL_SOURCE_DIR "/tests/soak/soak_world.yaml";
  if (!number(argv[1], &duration_s) || duration_s < 2.0 * kCycleS) {
    std::fprintf(stderr, "soak-run: DURATION_S: expected a number >= %.0f, got '%s'\n",
                 2.0 * kCycleS, argv[1]);
    return 2;
  }
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--verbose") {
      verbose = true;
      continue;
    }
    if (i + 1 >= argc) return usage();
    const char* v = argv[++i];
    bool ok = true;
    if (a == "--seed") {
      ok = number(v, &seed);
    } else if (a == "--warmup") {
      ok = number(v, &warmup_s);
    } else if (a == "--window") {
      ok = number(v, &window_s) && window_s > 0.0;
    } else if (a == "--max-heap-growth-kib") {
      ok = number(v, &max_growth_kib);
    } else if (a == "--progress") {
      ok = number(v, &progress_s) && progress_s > 0.0;
    } else if (a == "--world") {
      world_path = v;
    } else {
      ok = false;
    }
    if (!ok) return usage();
  }
  if (warmup_s >= duration_s) {
    std::fprintf(stderr, "soak-run: --warmup must be shorter than the run\n");
    return 2;
  }
  window_s = std::min(window_s, 0.5 * (duration_s - warmup_s));

  auto cfg = ssl::sim_io::loadSimConfig(SSL_SOURCE_DIR "/sim/config/starbug.yaml", world_path);
  if (!cfg) {
    std::fprintf(stderr, "soak-run: %s\n", cfg.error().message.c_str());
    return 1;
  }
  ssl::sim::SimConfig sim_config = *cfg;
  appendCycles(duration_s, sim_config.world.placement.schedule);
  const auto useed = static_cast<std::uint64_t>(seed);
  auto w = ssl::sim::SimWorld::create(sim_config, useed);
  if (!w) {
    std::fprintf(stderr, "soak-run: %s\n", w.error().message.c_str());
    return 1;
  }
  auto world = std::make_unique<ssl::sim::SimWorld>(std::move(w).value());
  ssl::sim::SimTimeClock clock(*world);
  ssl::sim::SimNodesConfig nodes;
  ssl::sim::SimHal hal(*world, clock, nodes);
  ssl::hal::mock::MockGpioInput kill(0, false);
  ssl::hal::mock::MockGpioInput leak(0, false);
  ssl::auv_homing::ServiceParams params;
  if (ssl::Status s = ssl::auv_homing::applySimVehicle(sim_config, nodes, params); !s) {
    std::fprintf(stderr, "soak-run: %s\n", s.error().message.c_str());
    return 1;
  }
  params.can.node.node_id = 1;
  ssl::scenarios::applyStarbugTuning(params);
  params.controller.home.standoff_m = 2.0;
  params.controller.failsafe.esc_timeout_s = 1.0;  // as config/auv-homing.yaml
  params.tracker.seed = useed;
  const ssl::auv_homing::ServiceIo io{&hal.camera(), &hal.canBus(), &kill, &leak, nullptr};
  auto created = ssl::auv_homing::HomingService::create(params, io, clock.nowNs());
  if (!created) {
    std::fprintf(stderr, "soak-run: %s\n", created.error().message.c_str());
    return 1;
  }
  ssl::auv_homing::HomingService& service = **created;

  // Snapshots: after the warm-up, the end of the first window, the start of the last one.
  auto snaps = std::make_unique<Snapshot[]>(4);
  const double marks_s[3] = {warmup_s, warmup_s + window_s, duration_s - window_s};
  int next_mark = 0;
  const double t0_s = 1e-9 * static_cast<double>(clock.nowNs());
  auto take = [&](Snapshot& s) {
    s.t_s = 1e-9 * static_cast<double>(clock.nowNs()) - t0_s;
    s.wall_s = wallS();
    s.cpu_s = processCpuS();
    s.stats = service.stats();
    s.heap_bytes = heapInUseBytes();  // last: the copies above allocate nothing either
  };

  // State changes, counted in the record callback.
  std::uint64_t records = 0;
  std::uint64_t lost = 0;
  std::uint64_t search = 0;
  std::uint64_t reacquired = 0;  // LOST or SEARCH -> ALIGN after the first acquisition
  std::uint64_t home = 0;
  std::uint64_t safe = 0;
  double last_home_s = 0.0;
  bool acquired = false;
  HomingState last = HomingState::kSearch;
  ssl::auv_homing::RunOptions ro;
  ro.control_rate_hz = 1.0 / params.controller.period_s;
  ro.duration_ns = static_cast<std::int64_t>(duration_s * 1e9);
  ro.on_record = [&](const ssl::auv_homing::ControlRecord& r) {
    ++records;
    if (r.out.state == last) return;
    const double t = 1e-9 * static_cast<double>(r.t_ns) - t0_s;
    if (verbose) {
      std::printf("soak-run: [%8.1f s] %s -> %s\n", t, ssl::control::stateName(last),
                  ssl::control::stateName(r.out.state));
    }
    switch (r.out.state) {
      case HomingState::kLost:
        ++lost;
        break;
      case HomingState::kSearch:
        ++search;
        break;
      case HomingState::kAlign:
        if (acquired && (last == HomingState::kLost || last == HomingState::kSearch)) {
          ++reacquired;
        }
        acquired = true;
        break;
      case HomingState::kHome:
        ++home;
        last_home_s = t;
        break;
      case HomingState::kSafe:
        ++safe;
        std::printf("soak-run: [%8.1f s] SAFE: %s\n", t,
                    ssl::control::reasonName(r.out.failsafe.cause));
        break;
      case HomingState::kDocked:
        break;
    }
    last = r.out.state;
  };

  std::printf("soak-run: %.0f s simulated, seed %llu, world %s; warm-up %.0f s, windows %.0f s\n",
              duration_s, static_cast<unsigned long long>(useed), world_path.c_str(), warmup_s,
              window_s);
  std::fflush(stdout);
  const double wall0 = wallS();
  double next_progress_s = progress_s;
  double next_truth_s = 0.0;
  std::atomic<bool> stop{false};
  const ssl::auv_homing::RunSummary summary = ssl::auv_homing::runLockstep(
      service, clock,
      [&](std::int64_t dt) {
        const double t = 1e-9 * static_cast<double>(clock.nowNs()) - t0_s;
        while (next_mark < 3 && t >= marks_s[next_mark]) take(snaps[next_mark++]);
        if (verbose && t >= next_truth_s) {
          const ssl::sim::Truth truth = world->truth();
          std::printf(
              "soak-run: [%8.1f s] target in body %.2f %.2f %.2f m, vehicle %.2f %.2f %.2f\n", t,
              truth.target_in_body_m.x(), truth.target_in_body_m.y(), truth.target_in_body_m.z(),
              truth.vehicle.p_world_m.x(), truth.vehicle.p_world_m.y(),
              truth.vehicle.p_world_m.z());
          next_truth_s += 5.0;
        }
        if (t >= next_progress_s) {
          std::printf("soak-run: [%6.0f s] %.0f s wall, heap %.1f KiB, %llu frames\n", t,
                      wallS() - wall0, static_cast<double>(heapInUseBytes()) / 1024.0,
                      static_cast<unsigned long long>(service.stats().frames));
          std::fflush(stdout);
          next_progress_s += progress_s;
        }
        hal.advance(dt);
      },
      ro, stop);
  Snapshot& end = snaps[3];
  take(end);
  const Snapshot& warm = snaps[0];
  const double wall_s = wallS() - wall0;

  // Handoffs: every message pushed is consumed or counted as dropped.
  const ServiceStats& st = end.stats;
  const ssl::hal::CameraCounters cam = hal.camera().counters();
  const auto lost_frames =
      static_cast<std::int64_t>(cam.frames_ok) -
      static_cast<std::int64_t>(st.frames + st.detect_errors + st.frozen_frames);
  const auto lost_observations =
      static_cast<std::int64_t>(st.frames) -
      static_cast<std::int64_t>(st.tracker_ns.count() + st.observations_dropped);
  const auto lost_records = static_cast<std::int64_t>(st.control_steps) -
                            static_cast<std::int64_t>(records + st.records_dropped);
  const ssl::hal::CanBusCounters can = hal.canBus().counters();

  std::printf("soak-run: ran %.0f s simulated in %.0f s wall (%.1fx real time), %.0f s CPU\n",
              end.t_s, wall_s, end.t_s / wall_s, end.cpu_s);
  std::printf(
      "soak-run: states: %llu LOST, %llu SEARCH, %llu reacquisitions, %llu HOME, %llu SAFE; "
      "%llu control steps, %llu deadline misses\n",
      static_cast<unsigned long long>(lost), static_cast<unsigned long long>(search),
      static_cast<unsigned long long>(reacquired), static_cast<unsigned long long>(home),
      static_cast<unsigned long long>(safe), static_cast<unsigned long long>(st.control_steps),
      static_cast<unsigned long long>(summary.control_deadline_misses));
  const double growth_kib =
      (static_cast<double>(end.heap_bytes) - static_cast<double>(warm.heap_bytes)) / 1024.0;
  std::printf(
      "soak-run: heap in use (mallinfo2 uordblks + hblkhd): %.1f KiB after the warm-up (%.0f "
      "s), %.1f KiB at the end: growth %.1f KiB (bound %.0f KiB)\n",
      static_cast<double>(warm.heap_bytes) / 1024.0, warm.t_s,
      static_cast<double>(end.heap_bytes) / 1024.0, growth_kib, max_growth_kib);
  std::printf(
      "soak-run: handoffs: camera %llu frames acquired = %llu processed + %llu detect errors + "
      "%llu repeated (lost %lld; %llu dropped by the camera for want of a buffer); "
      "vision -> tracker %llu = %llu consumed + %llu dropped (lost %lld); attitude dropped "
      "%llu; records %llu = %llu consumed + %llu dropped (lost %lld); CAN rx %llu, rx "
      "overflow %llu, tx rejected %llu\n",
      static_cast<unsigned long long>(cam.frames_ok), static_cast<unsigned long long>(st.frames),
      static_cast<unsigned long long>(st.detect_errors),
      static_cast<unsigned long long>(st.frozen_frames), static_cast<long long>(lost_frames),
      static_cast<unsigned long long>(hal.cameraDevice().droppedNoBuffer()),
      static_cast<unsigned long long>(st.frames),
      static_cast<unsigned long long>(st.tracker_ns.count()),
      static_cast<unsigned long long>(st.observations_dropped),
      static_cast<long long>(lost_observations),
      static_cast<unsigned long long>(st.attitude_dropped),
      static_cast<unsigned long long>(st.control_steps), static_cast<unsigned long long>(records),
      static_cast<unsigned long long>(st.records_dropped), static_cast<long long>(lost_records),
      static_cast<unsigned long long>(can.rx_ok), static_cast<unsigned long long>(can.rx_overflow),
      static_cast<unsigned long long>(can.tx_rejected));
  printWindow("first", snaps[0], snaps[1]);
  printWindow("last ", snaps[2], end);

  std::vector<std::string> failures;
  if (growth_kib > max_growth_kib) failures.emplace_back("heap growth over the bound");
  if (lost_frames != 0 || lost_observations != 0 || lost_records != 0) {
    failures.emplace_back("handoff messages lost (neither consumed nor counted)");
  }
  if (safe != 0) failures.emplace_back("the service went SAFE");
  // Every occlusion but the last one (which may fall at the very end) must be recovered.
  const auto cycles = static_cast<std::uint64_t>(std::floor((duration_s - 65.0) / kCycleS)) + 1;
  if (reacquired + 1 < cycles) {
    failures.emplace_back("the target was not reacquired after every occlusion (" +
                          std::to_string(reacquired) + " of " + std::to_string(cycles) + ")");
  }
  if (duration_s - last_home_s > kCycleS + 60.0) {
    failures.emplace_back("no HOME in the last cycle");
  }
  for (const std::string& f : failures) std::printf("soak-run: FAIL: %s\n", f.c_str());
  if (failures.empty()) std::printf("soak-run: PASS\n");
  return failures.empty() ? 0 : 1;
}
