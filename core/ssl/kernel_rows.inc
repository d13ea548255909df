// The vector row kernels, compiled once per instruction set by kernel_isa_*.cpp.
//
// Included with SSL_KERNEL_NS (namespace name) and SSL_KERNEL_LANES (floats per native
// vector) defined; the including file is compiled with that ISA's flags. See
// match_kernel.cpp for the idea. No intrinsics: GCC/Clang vector extensions only.

#include <algorithm>
#include <bit>
#include <cstring>

#include "ssl/kernel_taps.hpp"
#include "ssl/padded_frame.hpp"

namespace ssl::detail::SSL_KERNEL_NS {
namespace {

constexpr int kLanes = SSL_KERNEL_LANES;
// Two to four independent vectors per block keep enough sums in flight to hide the add
// latency without running out of registers (16 on SSE2/AVX2, 32 on AVX-512/NEON).
constexpr int kVecs = kLanes >= 16 ? 2 : 4;
constexpr int kBlock = kLanes * kVecs;
static_assert(PaddedFrame::kRightSlack >= kBlock, "block overrun stays in the padding");
static_assert(PaddedFrame::kMargin > kMaxWindow, "windows stay in the padding");

using VF = float __attribute__((vector_size(kLanes * sizeof(float))));
using VI = std::int32_t __attribute__((vector_size(kLanes * sizeof(std::int32_t))));

#define SSL_INLINE inline __attribute__((always_inline))

SSL_INLINE VF loadu(const float* p) {
  VF v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
SSL_INLINE void storeu(float* p, VF v) { std::memcpy(p, &v, sizeof(v)); }
SSL_INLINE VF vabs(VF v) { return std::bit_cast<VF>(std::bit_cast<VI>(v) & 0x7fffffff); }
SSL_INLINE VF splat(float f) { return VF{} + f; }
SSL_INLINE VI splati(std::int32_t i) { return VI{} + i; }
SSL_INLINE VI iota() {
  VI v{};
  for (int i = 0; i < kLanes; ++i) v[i] = i;
  return v;
}

// One block of kBlock pixels starting at `px`, one direction: runs xi over every scale and
// adds each scale's contribution (normalised or raw) to acc[scale].
template <bool kNormalised>
SSL_INLINE void blockDirection(const float* px, const DirectionTaps& t, int num_scales,
                               VF (&acc)[kMaxScales][kVecs]) {
  VF sa[kVecs] = {};
  VF sb[kVecs] = {};
  int xi = 0;
  for (int s = 0; s < num_scales; ++s) {
    const int end = t.ends[static_cast<std::size_t>(s)];
    for (; xi < end; ++xi) {
      const float* pa = px + t.a[static_cast<std::size_t>(xi)];
      const float* pb = px + t.b[static_cast<std::size_t>(xi)];
      const float* pc = px + t.c[static_cast<std::size_t>(xi)];
#pragma GCC unroll 8
      for (int v = 0; v < kVecs; ++v) {
        const VF va = loadu(pa + v * kLanes);
        sa[v] += vabs(va - loadu(pb + v * kLanes));
        sb[v] += vabs(va - loadu(pc + v * kLanes));
      }
    }
    const auto su = static_cast<std::size_t>(s);
#pragma GCC unroll 8
    for (int v = 0; v < kVecs; ++v) {
      if constexpr (kNormalised) {
        acc[s][v] += (sa[v] - sb[v]) / (sa[v] + sb[v] + t.eps[su]);
      } else {
        acc[s][v] += (sa[v] - sb[v]) * t.inv_w[su];
      }
    }
  }
}

// Distance of each lane's pixel (x0 + v * kLanes + lane) to the nearest border.
SSL_INLINE VI borderDistance(int x0, int v, int width, int dist_y) {
  const VI xs = splati(x0 + v * kLanes) + iota();
  const VI right = splati(width - 1) - xs;
  const VI d = xs < right ? xs : right;
  const VI dy = splati(dist_y);
  return d < dy ? d : dy;
}

void matchRow(const float* row, int x0, int count, int width, int dist_y, const KernelTaps& k,
              float* out) {
  const int w = k.windows[0];
  for (int bx = 0; bx < count; bx += kBlock) {
    VF acc[kMaxScales][kVecs] = {};
    const float* px = row + x0 + bx;
    for (int d = 0; d < k.num_dirs; ++d) {
      blockDirection<false>(px, k.dirs[static_cast<std::size_t>(d)], 1, acc);
    }
    float tmp[kBlock];
#pragma GCC unroll 8
    for (int v = 0; v < kVecs; ++v) {
      const VI valid = borderDistance(x0 + bx, v, width, dist_y) >= splati(w);
      storeu(tmp + v * kLanes, valid ? acc[0][v] : splat(0.0F));
    }
    const int n = std::min(kBlock, count - bx);
    std::memcpy(out + bx, tmp, sizeof(float) * static_cast<std::size_t>(n));
  }
}

void responseRow(const float* row, int x0, int count, int width, int dist_y, const KernelTaps& k,
                 float* score_out, std::uint8_t* scale_out) {
  const VF inv_dirs = splat(1.0F / static_cast<float>(k.num_dirs));
  for (int bx = 0; bx < count; bx += kBlock) {
    VF acc[kMaxScales][kVecs] = {};
    const float* px = row + x0 + bx;
    for (int d = 0; d < k.num_dirs; ++d) {
      blockDirection<true>(px, k.dirs[static_cast<std::size_t>(d)], k.num_scales, acc);
    }
    float tmp[kBlock];
    std::int32_t idx_tmp[kBlock];
#pragma GCC unroll 8
    for (int v = 0; v < kVecs; ++v) {
      const VI dist = borderDistance(x0 + bx, v, width, dist_y);
      VF best = splat(0.0F);
      VI idx = splati(kNoScale);
      for (int s = 0; s < k.num_scales; ++s) {
        const VF val = acc[s][v] * inv_dirs;
        const VI better = (dist >= splati(k.windows[static_cast<std::size_t>(s)])) & (val > best);
        best = better ? val : best;
        idx = better ? splati(s) : idx;
      }
      storeu(tmp + v * kLanes, best);
      std::memcpy(idx_tmp + v * kLanes, &idx, sizeof(idx));
    }
    const int n = std::min(kBlock, count - bx);
    std::memcpy(score_out + bx, tmp, sizeof(float) * static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) scale_out[bx + i] = static_cast<std::uint8_t>(idx_tmp[i]);
  }
}

#undef SSL_INLINE

}  // namespace

const KernelSet kSet{SSL_KERNEL_ISA_NAME, &matchRow, &responseRow};

}  // namespace ssl::detail::SSL_KERNEL_NS
