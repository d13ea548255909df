// ssl-bench: time per frame of the SSL kernels and the whole detection, with speed-up ratios.
//
// Every ratio is against a baseline measured in the same run (the naive reference kernel,
// the paper's 2.8 FPS), so the figures survive a noisy or different machine.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "auv_homing/helper_pool.hpp"
#include "base/image.hpp"
#include "detect/detector.hpp"
#include "detect/match_kernel.hpp"
#include "detect/match_reference.hpp"
#include "detect/padded_frame.hpp"
#include "render/target_renderer.hpp"
#include "target/target.hpp"

namespace {

using ssl::Image;
using ssl::Rect;

// A rendered target at 1.5 m on a mid-grey background with noise: kernel cost does not depend
// on content, the detection's does a little (candidate peaks), so use a realistic frame.
Image<std::uint8_t> sampleFrame(int width, int height) {
  ssl::render::PinholeIntrinsics cam;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = 500.0 * width / 640.0;
  cam.cx = (width - 1) / 2.0;
  cam.cy = (height - 1) / 2.0;
  ssl::render::RenderOptions opt;
  opt.noise_sigma_dn = 3.0F;
  return ssl::render::renderTarget(ssl::TargetGeometry::defaultA3(), cam,
                                   ssl::render::poseFacingCamera(1.5, 0.3, 0.2), opt);
}

struct Fixture {
  Fixture(int w, int h) : frame(w, h), out(w, h), scale(w, h) {
    const Image<std::uint8_t> img = sampleFrame(w, h);
    (void)frame.load(img.view());
  }
  ssl::detect::PaddedFrame frame;
  Image<float> out;
  Image<std::uint8_t> scale;
};

void setFps(benchmark::State& state) {
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

ssl::detect::MatchParams matchParams(ssl::detect::Arithmetic a) {
  ssl::detect::MatchParams p{40, 0.5};
  p.arithmetic = a;
  return p;
}

void matchFull(benchmark::State& state, int w, int h,
               ssl::detect::Arithmetic a = ssl::detect::Arithmetic::kAuto) {
  Fixture f(w, h);
  const Rect full{0, 0, w, h};
  for (auto _ : state) {
    (void)ssl::detect::computeMatch(f.frame, std::span<const Rect>(&full, 1), matchParams(a),
                                    f.out.view());
    benchmark::DoNotOptimize(f.out.data());
    benchmark::ClobberMemory();
  }
  setFps(state);
}
void BM_MatchW40_640x480(benchmark::State& s) { matchFull(s, 640, 480); }
void BM_MatchW40_320x240(benchmark::State& s) { matchFull(s, 320, 240); }
void BM_MatchW40Float_640x480(benchmark::State& s) {
  matchFull(s, 640, 480, ssl::detect::Arithmetic::kFloat);
}

void matchRois(benchmark::State& state,
               ssl::detect::Arithmetic a = ssl::detect::Arithmetic::kAuto) {
  Fixture f(640, 480);
  const std::vector<Rect> rois{{270, 100, 100, 100}, {180, 260, 100, 100}, {360, 260, 100, 100}};
  for (auto _ : state) {
    (void)ssl::detect::computeMatch(f.frame, rois, matchParams(a), f.out.view());
    benchmark::DoNotOptimize(f.out.data());
    benchmark::ClobberMemory();
  }
  setFps(state);
}
void BM_MatchW40_3Rois100_640x480(benchmark::State& s) { matchRois(s); }
void BM_MatchW40Float_3Rois100_640x480(benchmark::State& s) {
  matchRois(s, ssl::detect::Arithmetic::kFloat);
}

void response(benchmark::State& state, ssl::detect::Arithmetic a = ssl::detect::Arithmetic::kAuto) {
  Fixture f(640, 480);
  const Rect full{0, 0, 640, 480};
  ssl::detect::ResponseParams p;
  p.arithmetic = a;
  for (auto _ : state) {
    (void)ssl::detect::computeResponse(f.frame, std::span<const Rect>(&full, 1), p, f.out.view(),
                                       f.scale.view());
    benchmark::DoNotOptimize(f.out.data());
    benchmark::ClobberMemory();
  }
  setFps(state);
}
void BM_ResponseAllScales8Dir_640x480(benchmark::State& s) { response(s); }
void BM_ResponseAllScales8DirFloat_640x480(benchmark::State& s) {
  response(s, ssl::detect::Arithmetic::kFloat);
}

// The whole detection of a full frame: response (5 windows x 8 directions), peaks, radial
// profile checks, roles; and a frame of three 100x100 ROIs around the landmarks. With
// `helper`, a full frame's coarse pass is split with one helper thread (the service's
// HelperPool, vision.helper_threads: 1): wall time, against the same without in main().
void detect(benchmark::State& state, bool rois, bool helper = false,
            ssl::detect::Arithmetic a = ssl::detect::Arithmetic::kAuto) {
  const Image<std::uint8_t> img = sampleFrame(640, 480);
  ssl::detect::DetectorConfig config;
  config.response.arithmetic = a;
  auto det = ssl::detect::Detector::create(config, ssl::TargetGeometry::defaultA3(), 640, 480);
  if (!det) {
    state.SkipWithError(det.error().message.c_str());
    return;
  }
  ssl::auv_homing::HelperPool pool;
  std::atomic<bool> stop{false};
  std::thread helper_thread;
  if (helper) {
    helper_thread = std::thread([&] { pool.serve(stop); });
    while (pool.serving() == 0) std::this_thread::yield();
    det->setParallel(&pool);
  }
  ssl::LandmarkList lm;
  (void)det->detect(img.view(), {}, lm);
  const std::uint64_t helped_before = pool.helped();
  std::vector<Rect> roi_list;
  for (const ssl::Landmark& l : lm) {
    roi_list.push_back(Rect{static_cast<int>(l.x) - 50, static_cast<int>(l.y) - 50, 100, 100});
  }
  for (auto _ : state) {
    (void)det->detect(img.view(), rois ? std::span<const Rect>(roi_list) : std::span<const Rect>(),
                      lm);
    benchmark::DoNotOptimize(lm.count);
  }
  if (helper) {
    stop.store(true);
    helper_thread.join();
    state.counters["helper_share"] =
        static_cast<double>(pool.helped() - helped_before) /
        (ssl::detect::Detector::kCoarseBands * static_cast<double>(state.iterations()));
  }
  state.counters["landmarks"] = lm.count;
  setFps(state);
}
void BM_Detect_640x480(benchmark::State& s) { detect(s, false); }
void BM_Detect3Rois_640x480(benchmark::State& s) { detect(s, true); }
void BM_DetectFloat_640x480(benchmark::State& s) {
  detect(s, false, false, ssl::detect::Arithmetic::kFloat);
}
void BM_DetectFloat3Rois_640x480(benchmark::State& s) {
  detect(s, true, false, ssl::detect::Arithmetic::kFloat);
}
void BM_Detect_640x480_OneHelper(benchmark::State& s) { detect(s, false, true); }

void BM_MatchReferenceW40_640x480(benchmark::State& state) {
  Fixture f(640, 480);
  for (auto _ : state) {
    ssl::detect::computeMatchReference(f.frame.view(), ssl::detect::MatchParams{40, 0.5},
                                       f.out.view());
    benchmark::DoNotOptimize(f.out.data());
    benchmark::ClobberMemory();
  }
  setFps(state);
}

BENCHMARK(BM_MatchReferenceW40_640x480)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_MatchW40_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MatchW40_320x240)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MatchW40Float_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MatchW40_3Rois100_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MatchW40Float_3Rois100_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ResponseAllScales8Dir_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ResponseAllScales8DirFloat_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Detect_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DetectFloat_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Detect3Rois_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DetectFloat3Rois_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Detect_640x480_OneHelper)->Unit(benchmark::kMillisecond)->UseRealTime();

// Records each benchmark's real and CPU time per iteration so main() can print ratios: the
// median of the repetitions when run with --benchmark_repetitions (timings here are noisy),
// else the single run.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const double to_ms = benchmark::GetTimeUnitMultiplier(benchmark::kMillisecond) /
                           benchmark::GetTimeUnitMultiplier(r.time_unit);
      const Times t{r.GetAdjustedRealTime() * to_ms, r.GetAdjustedCPUTime() * to_ms};
      if (r.run_type == Run::RT_Iteration) {
        last_[r.benchmark_name()] = t;
      } else if (r.aggregate_name == "median") {
        median_[r.run_name.str()] = t;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  [[nodiscard]] double ms(const std::string& name) const { return find(name).real; }
  [[nodiscard]] double cpuMs(const std::string& name) const { return find(name).cpu; }

 private:
  struct Times {
    double real = 0.0;
    double cpu = 0.0;
  };
  [[nodiscard]] Times find(const std::string& name) const {
    if (const auto it = median_.find(name); it != median_.end()) return it->second;
    const auto it = last_.find(name);
    return it == last_.end() ? Times{} : it->second;
  }
  std::map<std::string, Times> last_;
  std::map<std::string, Times> median_;
};

}  // namespace

int main(int argc, char** argv) {
  // --kernel_isa=avx2 (or generic): the narrower kernel builds, to time what a CPU without
  // AVX-512 runs (the float/int16 ratios differ: match_kernel.hpp, limitKernelIsa).
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--kernel_isa=", 0) == 0) {
      ssl::detect::limitKernelIsa(arg.substr(std::string("--kernel_isa=").size()));
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RecordingReporter reporter;
  std::printf("kernel ISA (runtime dispatch): %s\n", ssl::detect::kernelIsa());
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double paper_ms = 1000.0 / 2.8;  // the paper's 640x480 whole-image rate, Pentium IV
  const double ref = reporter.ms("BM_MatchReferenceW40_640x480/min_time:1.000");
  auto ratio = [&](const char* name, const char* what) {
    const double t = reporter.ms(name);
    if (t <= 0.0) return;
    std::printf("%-44s %8.3f ms  %7.1f FPS", what, t, 1000.0 / t);
    if (ref > 0.0) std::printf("  x%6.1f vs naive reference", ref / t);
    std::printf("  x%6.1f vs paper (2.8 FPS)\n", paper_ms / t);
  };
  std::printf("\n== ratios (same run) ==\n");
  ratio("BM_MatchReferenceW40_640x480/min_time:1.000", "naive reference M, w=40, 640x480");
  ratio("BM_MatchW40_640x480", "M kernel, w=40, 640x480 (int16, exact)");
  ratio("BM_MatchW40Float_640x480", "M kernel, w=40, 640x480 (float)");
  ratio("BM_MatchW40_320x240", "M kernel, w=40, 320x240");
  ratio("BM_MatchW40_3Rois100_640x480", "M kernel, w=40, three 100x100 ROIs");
  ratio("BM_ResponseAllScales8Dir_640x480", "response, 5 windows x 8 dirs, 640x480");
  ratio("BM_Detect_640x480", "whole detection, full 640x480 frame");
  ratio("BM_Detect3Rois_640x480", "whole detection, three 100x100 ROIs");
  ratio("BM_Detect_640x480_OneHelper/real_time", "whole detection, full frame, one helper");
  ratio("BM_MatchW40Float_3Rois100_640x480", "M kernel, w=40, three 100x100 ROIs (float)");
  ratio("BM_ResponseAllScales8DirFloat_640x480", "response, 5 windows x 8 dirs (float)");
  ratio("BM_DetectFloat_640x480", "whole detection, full frame (float)");
  ratio("BM_DetectFloat3Rois_640x480", "whole detection, three ROIs (float)");
  const double one = reporter.ms("BM_Detect_640x480");
  const double helped = reporter.ms("BM_Detect_640x480_OneHelper/real_time");
  if (one > 0.0 && helped > 0.0) {
    std::printf("full frame with one helper / alone (wall, same run): %.2f\n", helped / one);
  }
  // The float kernel against the int16 one on the same 8-bit frame (vision.arithmetic picks
  // between them; docs/measurements.md). CPU time as well as wall time: on a shared machine
  // a preempted repetition inflates the wall time of one side only.
  std::printf("\n== float / int16 (same run, 8-bit frame) ==  wall    cpu\n");
  auto versus = [&](const char* float_name, const char* int16_name, const char* what) {
    const double f = reporter.ms(float_name);
    const double i = reporter.ms(int16_name);
    if (f > 0.0 && i > 0.0) {
      std::printf("%-44s %5.2f  %5.2f\n", what, f / i,
                  reporter.cpuMs(float_name) / reporter.cpuMs(int16_name));
    }
  };
  versus("BM_MatchW40Float_640x480", "BM_MatchW40_640x480", "M kernel, w=40, 640x480");
  versus("BM_MatchW40Float_3Rois100_640x480", "BM_MatchW40_3Rois100_640x480",
         "M kernel, w=40, three 100x100 ROIs");
  versus("BM_ResponseAllScales8DirFloat_640x480", "BM_ResponseAllScales8Dir_640x480",
         "response, 5 windows x 8 dirs, 640x480");
  versus("BM_DetectFloat_640x480", "BM_Detect_640x480", "whole detection, full frame");
  versus("BM_DetectFloat3Rois_640x480", "BM_Detect3Rois_640x480", "whole detection, three ROIs");
  benchmark::Shutdown();
  return 0;
}
