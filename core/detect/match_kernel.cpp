// The fast SSL kernels' entry points: tap tables, validation and run-time ISA dispatch.
//
// The idea. For a fixed window step xi the matching function's three taps along a direction
// are constant offsets from the scored pixel: o_a = xi * step, o_b = round(sqrt(p) xi) * step,
// o_c = round(p xi) * step, where step is +-1 (horizontal), +-stride (vertical) or
// +-stride +-1 (diagonal). So for a block of consecutive pixels of a row each tap is one
// contiguous vector load, and the block's sums A and B stay in registers for the whole xi
// loop; the only memory written is the final score. Because the smaller windows' sums are
// prefixes of the larger one's (xi runs 1..w), the multi-scale response snapshots them at
// each window length on the way: all scales for the price of the largest. The row kernels
// themselves are in kernel_rows.inc.
//
// Vectors are GCC/Clang vector extensions of the native width, no intrinsics: the row
// kernels are compiled once per instruction set (kernel_isa_*.cpp: AVX-512 and AVX2 with
// their -m flags on x86-64, the baseline -- SSE2, or NEON on AArch64 -- always) and the
// widest one the CPU supports is picked at first use (__builtin_cpu_supports). We do this by
// hand rather than with target_clones because a clone keeps the vector width of its source:
// the 16-float code built for AVX2 ran the w = 40 M kernel in 24 ms, against 5.7 ms on the
// AVX-512 clone; per-ISA widths need per-ISA code anyway.
#include "detect/match_kernel.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <string>
#include <string_view>

#include "detect/kernel_taps.hpp"

namespace ssl::detect {
namespace {

using detail::DirectionTaps;
using detail::KernelTaps;

struct Direction {
  int dx;
  int dy;
};
// Same order as the reference (axes, then diagonals). Each direction is followed by its
// opposite: the row kernels take the second of each pair as the first's offsets negated.
constexpr std::array<Direction, 8> kDirections{
    {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}}};

void fillDirection(DirectionTaps& t, Direction d, std::ptrdiff_t stride, double p,
                   const std::array<int, kMaxScales>& ends, int num_scales, float noise_floor) {
  const std::ptrdiff_t step = d.dy * stride + d.dx;
  const int taps = ends[static_cast<std::size_t>(num_scales - 1)];
  t.step = step;
  for (int xi = 1; xi <= taps; ++xi) {
    const auto i = static_cast<std::size_t>(xi - 1);
    t.a[i] = xi * step;
    t.b[i] = tapSqrtP(xi, p) * step;
    t.c[i] = tapP(xi, p) * step;
  }
  for (int s = 0; s < num_scales; ++s) {
    const auto su = static_cast<std::size_t>(s);
    t.ends[su] = ends[su];
    t.eps[su] = static_cast<float>(ends[su]) * noise_floor;
    t.inv_w[su] = 1.0F / static_cast<float>(ends[su]);
  }
}

// The kernel sets compiled in, widest first; bestFor() picks the first this CPU runs.
const detail::KernelSet* bestKernels(std::string_view limit) {
#if defined(__x86_64__)
  const bool any = limit.empty();
  __builtin_cpu_init();
  if (any || limit == "avx512") {
    if (const auto* k = detail::kernelsAvx512();
        k != nullptr && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq")) {
      return k;
    }
  }
  if (any || limit == "avx512" || limit == "avx2") {
    if (const auto* k = detail::kernelsAvx2();
        k != nullptr && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
      return k;
    }
  }
#else
  (void)limit;  // one kernel set on other architectures
#endif
  return detail::kernelsGeneric();
}

std::atomic<const detail::KernelSet*> g_kernels{nullptr};

const detail::KernelSet& kernels() {
  const detail::KernelSet* k = g_kernels.load(std::memory_order_acquire);
  if (k == nullptr) {
    k = bestKernels("");
    g_kernels.store(k, std::memory_order_release);
  }
  return *k;
}

// Whether the int16 kernel runs (see Arithmetic); an error for kInt16 without an int16 plane.
Result<bool> useInt16(const PaddedFrame& frame, Arithmetic a) {
  switch (a) {
    case Arithmetic::kFloat:
      return false;
    case Arithmetic::kInt16:
      if (!frame.hasInt16()) {
        return Error{"arithmetic: int16 needs a frame loaded from 8-bit data (this one was float)"};
      }
      return true;
    case Arithmetic::kAuto:
      break;
  }
  return frame.hasInt16();
}

Status checkFrame(const PaddedFrame& frame, int out_w, int out_h) {
  if (frame.width() <= 0) return Error{"detector: no frame loaded"};
  if (out_w != frame.width() || out_h != frame.height()) {
    return Error{"detector: output map " + std::to_string(out_w) + "x" + std::to_string(out_h) +
                 " does not match the frame " + std::to_string(frame.width()) + "x" +
                 std::to_string(frame.height())};
  }
  return {};
}

template <typename RowFn>
void forEachRoiRow(const PaddedFrame& frame, std::span<const Rect> rois, int row_step, RowFn&& fn) {
  const Rect full{0, 0, frame.width(), frame.height()};
  for (const Rect& roi : rois) {
    const Rect r = roi.clippedTo(full);
    for (int y = r.y; y < r.bottom(); y += row_step) {
      const int dist_y = std::min(y, frame.height() - 1 - y);
      fn(r.x, r.width, y, dist_y);
    }
  }
}

}  // namespace

Status validate(const MatchParams& params) {
  if (params.window < 1 || params.window > kMaxWindow) {
    return Error{"window: must be in [1, " + std::to_string(kMaxWindow) + "], got " +
                 std::to_string(params.window)};
  }
  if (!(params.p > 0.0 && params.p < 1.0)) return Error{"p: must be in (0, 1)"};
  return {};
}

Status validate(const ResponseParams& params) {
  if (params.num_windows < 1 || params.num_windows > kMaxScales) {
    return Error{"windows: need 1 to " + std::to_string(kMaxScales) + " windows"};
  }
  for (int s = 0; s < params.num_windows; ++s) {
    const int w = params.windows[static_cast<std::size_t>(s)];
    if (w < 2 || w > kMaxWindow) {
      return Error{"windows[" + std::to_string(s) + "]: must be in [2, " +
                   std::to_string(kMaxWindow) + "], got " + std::to_string(w)};
    }
    if (s > 0 && w <= params.windows[static_cast<std::size_t>(s - 1)]) {
      return Error{"windows: must be strictly ascending"};
    }
  }
  if (!(params.p > 0.0 && params.p < 1.0)) return Error{"p: must be in (0, 1)"};
  if (params.directions != 4 && params.directions != 8) return Error{"directions: must be 4 or 8"};
  if (!(params.noise_floor_dn > 0.0F)) return Error{"noise_floor_dn: must be > 0"};
  if (params.row_step < 1) return Error{"row_step: must be >= 1"};
  return {};
}

Status computeMatch(const PaddedFrame& frame, std::span<const Rect> rois, const MatchParams& params,
                    ImageView<float> out) {
  if (Status s = validate(params); !s) return s;
  if (Status s = checkFrame(frame, out.width, out.height); !s) return s;
  KernelTaps k;
  k.num_dirs = 4;
  k.num_scales = 1;
  k.windows[0] = params.window;
  k.half_p = params.p == 0.5;
  const std::array<int, kMaxScales> ends{params.window};
  for (int d = 0; d < 4; ++d) {
    fillDirection(k.dirs[static_cast<std::size_t>(d)], kDirections[static_cast<std::size_t>(d)],
                  frame.view().stride, params.p, ends, 1, 1.0F);
  }
  const Result<bool> int16 = useInt16(frame, params.arithmetic);
  if (!int16) return int16.error();
  const bool use16 = *int16;
  const detail::KernelSet& ks = kernels();
  forEachRoiRow(frame, rois, 1, [&](int x0, int count, int y, int dist_y) {
    if (use16) {
      ks.match_row16(frame.view16().row(y), x0, count, frame.width(), dist_y, k, out.row(y) + x0);
    } else {
      ks.match_row(frame.view().row(y), x0, count, frame.width(), dist_y, k, out.row(y) + x0);
    }
  });
  return {};
}

Status computeResponse(const PaddedFrame& frame, std::span<const Rect> rois,
                       const ResponseParams& params, ImageView<float> score,
                       ImageView<std::uint8_t> scale) {
  if (Status s = validate(params); !s) return s;
  if (Status s = checkFrame(frame, score.width, score.height); !s) return s;
  if (Status s = checkFrame(frame, scale.width, scale.height); !s) return s;
  KernelTaps k;
  k.num_dirs = params.directions;
  k.num_scales = params.num_windows;
  k.half_p = params.p == 0.5;
  std::array<int, kMaxScales> diag_ends{};
  for (int s = 0; s < params.num_windows; ++s) {
    const auto su = static_cast<std::size_t>(s);
    k.windows[su] = params.windows[su];
    diag_ends[su] = diagonalTaps(params.windows[su]);
  }
  for (int d = 0; d < params.directions; ++d) {
    fillDirection(k.dirs[static_cast<std::size_t>(d)], kDirections[static_cast<std::size_t>(d)],
                  frame.view().stride, params.p, d < 4 ? params.windows : diag_ends,
                  params.num_windows, params.noise_floor_dn);
  }
  const Result<bool> int16 = useInt16(frame, params.arithmetic);
  if (!int16) return int16.error();
  const bool use16 = *int16;
  const detail::KernelSet& ks = kernels();
  for (int s = 0; s < params.num_windows; ++s) {
    const auto su = static_cast<std::size_t>(s);
    for (int d = 0; d < params.directions; ++d)
      k.eps_total[su] += k.dirs[static_cast<std::size_t>(d)].eps[su];
  }
  forEachRoiRow(frame, rois, params.row_step, [&](int x0, int count, int y, int dist_y) {
    if (use16) {
      ks.response_row16(frame.view16().row(y), x0, count, frame.width(), dist_y, k,
                        score.row(y) + x0, scale.row(y) + x0);
      return;
    }
    ks.response_row(frame.view().row(y), x0, count, frame.width(), dist_y, k, score.row(y) + x0,
                    scale.row(y) + x0);
  });
  return {};
}

const char* kernelIsa() { return kernels().isa; }

const char* limitKernelIsa(std::string_view isa) {
  const detail::KernelSet* k = bestKernels(isa);
  g_kernels.store(k, std::memory_order_release);
  return k->isa;
}

}  // namespace ssl::detect
