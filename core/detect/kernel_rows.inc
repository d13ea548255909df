// The vector row kernels, compiled once per instruction set by kernel_isa_*.cpp.
//
// Included with SSL_KERNEL_NS (namespace name) and SSL_KERNEL_LANES (floats per native
// vector) defined; the including file is compiled with that ISA's flags. See
// match_kernel.cpp for the idea. No intrinsics: GCC/Clang vector extensions only.
//
// Each kernel exists for two element types with one template: float (the reference
// arithmetic of the design) and int16 (exact for 8-bit input: |a - b| <= 255 summed over at
// most 47 taps stays below 2^15, and float sums of such integers are exact too, so both give
// identical scores; int16 does twice the pixels per instruction and per load).

#include <algorithm>
#include <bit>
#include <cstring>
#include <type_traits>
#include <utility>

#include "detect/kernel_taps.hpp"
#include "detect/padded_frame.hpp"

namespace ssl::detect::detail::SSL_KERNEL_NS {
namespace {

constexpr int kLanes = SSL_KERNEL_LANES;  // floats per native vector

#define SSL_INLINE inline __attribute__((always_inline))

// Native float vectors, and double-width ones (the int16 path converts a native int16
// vector, i.e. 2 * kLanes values, to floats at each window end; GCC splits the wide type).
using VF = float __attribute__((vector_size(kLanes * 4)));
using VI = std::int32_t __attribute__((vector_size(kLanes * 4)));
using VF2 = float __attribute__((vector_size(kLanes * 8)));
using VI2 = std::int32_t __attribute__((vector_size(kLanes * 8)));
using VS = std::int16_t __attribute__((vector_size(kLanes * 4)));
using VU = std::uint16_t __attribute__((vector_size(kLanes * 4)));
using VB = std::int8_t __attribute__((vector_size(kLanes)));
using VB2 = std::int8_t __attribute__((vector_size(kLanes * 2)));
using VSH = std::int16_t __attribute__((vector_size(kLanes * 2)));  // half a native vector
using VUH = std::uint16_t __attribute__((vector_size(kLanes * 2)));

template <typename V, typename T>
SSL_INLINE V loadu(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

// Per element type: the vector of the hot loop, its lane count, |a - b|, and the float
// (and int32) vectors of the same lane count used once per window end.
struct FloatPath {
  using Elem = float;
  using Half = FloatPath;  // no narrower float block
  using V = VF;
  using Float = VF;
  using Int = VI;
  using Bytes = VB;
  static constexpr int kN = kLanes;
  static SSL_INLINE V absDiff(V a, V b) {
    return std::bit_cast<VF>(std::bit_cast<VI>(a - b) & 0x7fffffff);
  }
  static SSL_INLINE Float toFloat(V v) { return v; }
  static SSL_INLINE Float toFloatUnsigned(V v) { return v; }
};

// int16 in half a native vector (kLanes values): the last block of a narrow ROI row, so a
// 100-pixel ROI costs 64 + 32 + 16 lanes on AVX-512 instead of 64 + 64.
struct Int16HalfPath {
  using Elem = std::int16_t;
  using V = VSH;
  using Float = VF;
  using Int = VI;
  using Bytes = VB;
  using Half = Int16HalfPath;
  static constexpr int kN = kLanes;
  static SSL_INLINE V absDiff(V a, V b) {
    const V d = a - b;
    return d < 0 ? -d : d;
  }
  static SSL_INLINE Float toFloat(V v) { return __builtin_convertvector(v, VF); }
  static SSL_INLINE Float toFloatUnsigned(V v) {
    return __builtin_convertvector(std::bit_cast<VUH>(v), VF);
  }
};

struct Int16Path {
  using Elem = std::int16_t;
  using Half = Int16HalfPath;
  using V = VS;
  using Float = VF2;
  using Int = VI2;
  using Bytes = VB2;
  static constexpr int kN = 2 * kLanes;
  static SSL_INLINE V absDiff(V a, V b) {
    const V d = a - b;
    return d < 0 ? -d : d;
  }
  static SSL_INLINE Float toFloat(V v) { return __builtin_convertvector(v, VF2); }
  // A sum of two directions' A + B reaches 4 * 47 * 255 = 47940: read as unsigned.
  static SSL_INLINE Float toFloatUnsigned(V v) {
    return __builtin_convertvector(std::bit_cast<VU>(v), VF2);
  }
};

template <typename P>
SSL_INLINE typename P::Float splatF(float f) {
  return typename P::Float{} + f;
}
template <typename P>
SSL_INLINE typename P::Int splatI(std::int32_t i) {
  return typename P::Int{} + i;
}

// 1 / x for x > 0 without a divide: vector division is slow (a 16-lane divide issues every
// ~16 cycles on current x86, and the normalised score needs one per direction and window),
// so start from the classic exponent-flip guess (~12% error) and run two Newton steps
// (the error squares each step: ~2e-4 relative; the score is a ranking value in (-1, 1), and
// the tests compare it with the exactly divided reference to 1e-3).
template <typename P>
SSL_INLINE typename P::Float reciprocal(typename P::Float x) {
  using F = typename P::Float;
  F r = std::bit_cast<F>(splatI<P>(0x7EF311C3) - std::bit_cast<typename P::Int>(x));
  const F two = splatF<P>(2.0F);
  r = r * (two - x * r);
  r = r * (two - x * r);
  return r;
}

// Directions are processed in groups of four (the axes, then the diagonals): the four
// directions of a group share their window lengths, so their sums advance together and stay
// in registers (8 vectors) for the whole xi loop, and at each window end the group adds its
// contribution to acc[scale] (touched once per window, not per tap).
constexpr int kGroup = 4;

// One block of P::kN pixels starting at `px`, one group of directions.
// Vectors per block: two where there are 32 vector registers (AVX-512, and NEON's 32 q
// registers would allow it too but the generic build also serves SSE2's 16), so each tap
// offset loaded serves two vectors; one elsewhere, where 2 x 8 sums would spill.
constexpr int kVecs = kLanes >= 16 ? 2 : 1;

// One block of kV * P::kN pixels starting at `px`, one group of directions.
template <typename P, bool kNormalised, int kV>
SSL_INLINE void blockGroup(const typename P::Elem* px, const DirectionTaps* t, int num_scales,
                           typename P::Float (&acc)[kMaxScales][kVecs],
                           typename P::Float (&acc_sum)[kMaxScales][kVecs]) {
  using V = typename P::V;
  V sa[kGroup][kV] = {};
  V sb[kGroup][kV] = {};
  int xi = 0;
  for (int s = 0; s < num_scales; ++s) {
    const auto su = static_cast<std::size_t>(s);
    const int end = t[0].ends[su];
    for (; xi < end; ++xi) {
      const auto xu = static_cast<std::size_t>(xi);
      // The group is two pairs of opposite directions (+-x and +-y, or the two diagonals):
      // the second of a pair uses the first's offsets negated, which saves half the
      // offset loads.
#pragma GCC unroll 2
      for (int q = 0; q < kGroup / 2; ++q) {
        const std::ptrdiff_t oa = t[2 * q].a[xu];
        const std::ptrdiff_t ob = t[2 * q].b[xu];
        const std::ptrdiff_t oc = t[2 * q].c[xu];
#pragma GCC unroll 2
        for (int v = 0; v < kV; ++v) {
          const typename P::Elem* pv = px + v * P::kN;
          const V va = loadu<V>(pv + oa);
          sa[2 * q][v] += P::absDiff(va, loadu<V>(pv + ob));
          sb[2 * q][v] += P::absDiff(va, loadu<V>(pv + oc));
          const V vn = loadu<V>(pv - oa);
          sa[2 * q + 1][v] += P::absDiff(vn, loadu<V>(pv - ob));
          sb[2 * q + 1][v] += P::absDiff(vn, loadu<V>(pv - oc));
        }
      }
    }
    // Pairs of opposite directions: their difference and sum stay within 16 bits (int16
    // path), so each pair costs one conversion of each.
#pragma GCC unroll 2
    for (int q = 0; q < kGroup / 2; ++q) {
#pragma GCC unroll 2
      for (int v = 0; v < kV; ++v) {
        acc[s][v] +=
            P::toFloat((sa[2 * q][v] - sb[2 * q][v]) + (sa[2 * q + 1][v] - sb[2 * q + 1][v]));
        if constexpr (kNormalised) {
          acc_sum[s][v] += P::toFloatUnsigned((sa[2 * q][v] + sb[2 * q][v]) +
                                              (sa[2 * q + 1][v] + sb[2 * q + 1][v]));
        }
      }
    }
  }
}

// The float path at p = 1/2 (the printed target). The generic loop above loads three taps
// per step and direction, although the b and c taps (round(xi sqrt p), round(xi p)) are
// positions an earlier step's a tap already loaded. Float runs the same instructions as int16
// on half the lanes, so it took ~1.8x int16's time, and 1.28x even with every load aligned
// (all directions vertical, the best a transposed or sheared copy could do). With the pattern
// known at compile time, each position along the direction is loaded once into pos[], and
// the b and c taps of later steps are registers: the window of live positions is xi / 2 .. xi
// (21 vectors at w = 40, 15 for the response's 28 taps), which fits in 32 vector registers
// (blockSums says where it runs). The sums are the same integers as the generic loop's on
// 8-bit frames (exact in float), so scores are bit-identical; on float input only the order
// of the additions differs. docs/measurements.md has the figures.
template <typename P, bool kNormalised, int... Ks>
SSL_INLINE void halfPDirection(const typename P::Elem* px, const DirectionTaps& t, int num_scales,
                               int v, typename P::Float (&acc)[kMaxScales][kVecs],
                               typename P::Float (&acc_sum)[kMaxScales][kVecs],
                               std::integer_sequence<int, Ks...> /*steps*/) {
  using V = typename P::V;
  V pos[kMaxWindow + 1];
  // Four sums each, by step modulo 4: one chain of dependent adds per sum was latency-bound
  // (40 adds of ~3 cycles per direction, too long for the out-of-order window to overlap the
  // next direction); two chains ran 3% slower than four.
  V sa[4] = {};
  V sb[4] = {};
  const std::ptrdiff_t step = t.step;
  // The next window end in a register: one compare per step, and the walk stops at the last.
  int s = 0;
  int next_end = t.ends[0];
  auto tap = [&]<int K>() __attribute__((always_inline)) {
    constexpr int kB = halfPTapB(K);
    constexpr int kC = halfPTapC(K);
    static_assert(kB >= 1 && kB <= K && kC >= 1 && kC <= K, "b and c taps were loaded");
    pos[K] = loadu<V>(px + K * step);
    sa[K & 3] += P::absDiff(pos[K], pos[kB]);
    sb[K & 3] += P::absDiff(pos[K], pos[kC]);
    if (K != next_end) return true;
    const V a = (sa[0] + sa[1]) + (sa[2] + sa[3]);
    const V b = (sb[0] + sb[1]) + (sb[2] + sb[3]);
    // Several scales can end at the same step (diagonal taps are rounded: windows 5 and 6
    // both have 4).
    do {
      acc[s][v] += P::toFloat(a - b);
      if constexpr (kNormalised) acc_sum[s][v] += P::toFloatUnsigned(a + b);
      if (++s == num_scales) return false;
      next_end = t.ends[static_cast<std::size_t>(s)];
    } while (next_end == K);
    return true;
  };
  (tap.template operator()<Ks + 1>() && ...);
}

// One block of kV * P::kN pixels, directions [0, num_dirs), at p = 1/2: one direction and one
// vector at a time, so the live window of positions gets the registers.
template <typename P, bool kNormalised, int kV>
SSL_INLINE void blockHalfP(const typename P::Elem* px, const DirectionTaps* t, int num_dirs,
                           int num_scales, typename P::Float (&acc)[kMaxScales][kVecs],
                           typename P::Float (&acc_sum)[kMaxScales][kVecs]) {
  // Not unrolled: one direction's walk is ~500 instructions, and eight copies of it overflow
  // the op cache.
#pragma GCC unroll 1
  for (int v = 0; v < kV; ++v) {
#pragma GCC unroll 1
    for (int d = 0; d < num_dirs; ++d) {
      halfPDirection<P, kNormalised>(px + v * P::kN, t[d], num_scales, v, acc, acc_sum,
                                     std::make_integer_sequence<int, kMaxWindow>{});
    }
  }
}

// Every direction's sums of one block into acc (and acc_sum), by the loop that suits the
// element type, p and the register file. The p = 1/2 walk needs 32 vector registers: with 16
// (AVX2, SSE2) its spills made it slower than the generic loop (measured 1.1-1.3x); NEON has
// 32 but shares the generic build with SSE2. The int16 path keeps the generic loop: it is the
// faster one already, and its 32-lane vectors would need twice the registers per window.
template <typename P, bool kNormalised, int kV>
SSL_INLINE void blockSums(const typename P::Elem* px, const KernelTaps& k,
                          typename P::Float (&acc)[kMaxScales][kVecs],
                          typename P::Float (&acc_sum)[kMaxScales][kVecs]) {
  if constexpr (std::is_same_v<P, FloatPath> && kLanes >= 16) {
    if (k.half_p) {
      blockHalfP<P, kNormalised, kV>(px, k.dirs.data(), k.num_dirs, k.num_scales, acc, acc_sum);
      return;
    }
  }
  for (int g = 0; g < k.num_dirs; g += kGroup) {
    blockGroup<P, kNormalised, kV>(px, k.dirs.data() + g, k.num_scales, acc, acc_sum);
  }
}

// Lane i's pixel index offset, to build "x0 + lane" vectors without per-lane inserts.
alignas(64) constexpr std::int32_t kIota[64] = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
    22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43,
    44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63};

// Distance of each lane's pixel (x0 + lane) to the nearest border.
template <typename P>
SSL_INLINE typename P::Int borderDistance(int x0, int width, int dist_y) {
  static_assert(P::kN <= 64, "kIota covers a block");
  const typename P::Int xs = splatI<P>(x0) + loadu<typename P::Int>(kIota);
  const typename P::Int right = splatI<P>(width - 1) - xs;
  const typename P::Int d = xs < right ? xs : right;
  const typename P::Int dy = splatI<P>(dist_y);
  return d < dy ? d : dy;
}

// Scores kV * P::kN pixels (writing the first n) of the paper's M.
template <typename P, int kV>
SSL_INLINE void matchBlock(const typename P::Elem* px, int x, int n, int width, int dist_y,
                           const KernelTaps& k, float* out) {
  using F = typename P::Float;
  F acc[kMaxScales][kVecs] = {};
  F unused[kMaxScales][kVecs];
  blockSums<P, false, kV>(px, k, acc, unused);
  const F inv_w = splatF<P>(k.dirs[0].inv_w[0]);
  float tmp[kVecs * P::kN];
#pragma GCC unroll 2
  for (int v = 0; v < kV; ++v) {
    const auto valid = borderDistance<P>(x + v * P::kN, width, dist_y) >= splatI<P>(k.windows[0]);
    const F m = valid ? acc[0][v] * inv_w : splatF<P>(0.0F);
    std::memcpy(tmp + v * P::kN, &m, sizeof(m));
  }
  std::memcpy(out, tmp, sizeof(float) * static_cast<std::size_t>(n));
}

// Scores kV * P::kN pixels (writing the first n) of the multi-scale response.
template <typename P, int kV>
SSL_INLINE void responseBlock(const typename P::Elem* px, int x, int n, int width, int dist_y,
                              const KernelTaps& k, float* score_out, std::uint8_t* scale_out) {
  using F = typename P::Float;
  using I = typename P::Int;
  using Bytes = typename P::Bytes;
  F acc[kMaxScales][kVecs] = {};
  F acc_sum[kMaxScales][kVecs] = {};
  blockSums<P, true, kV>(px, k, acc, acc_sum);
  float tmp[kVecs * P::kN];
  std::int8_t idx_tmp[kVecs * P::kN];
#pragma GCC unroll 2
  for (int v = 0; v < kV; ++v) {
    const I dist = borderDistance<P>(x + v * P::kN, width, dist_y);
    F best = splatF<P>(0.0F);
    I idx = splatI<P>(kNoScale);
    for (int s = 0; s < k.num_scales; ++s) {
      const auto su = static_cast<std::size_t>(s);
      const F val = acc[s][v] * reciprocal<P>(acc_sum[s][v] + k.eps_total[su]);
      const I better = (dist >= splatI<P>(k.windows[su])) & (val > best);
      best = better ? val : best;
      idx = better ? splatI<P>(s) : idx;
    }
    std::memcpy(tmp + v * P::kN, &best, sizeof(best));
    const Bytes idx8 = __builtin_convertvector(idx, Bytes);
    std::memcpy(idx_tmp + v * P::kN, &idx8, sizeof(idx8));
  }
  std::memcpy(score_out, tmp, sizeof(float) * static_cast<std::size_t>(n));
  std::memcpy(scale_out, idx_tmp, static_cast<std::size_t>(n));
}

// Walks a row in blocks of kVecs vectors; the row's last block takes the narrowest variant
// that covers what is left (one vector, or half a vector for int16), so narrow ROIs do not
// pay for lanes past their end.
template <typename P, typename Block>
SSL_INLINE void forEachBlock(int count, Block&& block) {
  using H = typename P::Half;
  for (int bx = 0; bx < count;) {
    const int rest = count - bx;
    if (rest >= kVecs * P::kN) {
      block.template operator()<P, kVecs>(bx, kVecs * P::kN);
      bx += kVecs * P::kN;
    } else if (std::is_same_v<H, P> || rest > H::kN) {
      block.template operator()<P, 1>(bx, std::min(rest, P::kN));
      bx += P::kN;
    } else {
      block.template operator()<H, 1>(bx, rest);
      bx += H::kN;
    }
  }
}

template <typename P>
void matchRow(const typename P::Elem* row, int x0, int count, int width, int dist_y,
              const KernelTaps& k, float* out) {
  forEachBlock<P>(count, [&]<typename Q, int kV>(int bx, int n) {
    matchBlock<Q, kV>(row + x0 + bx, x0 + bx, n, width, dist_y, k, out + bx);
  });
}

template <typename P>
void responseRow(const typename P::Elem* row, int x0, int count, int width, int dist_y,
                 const KernelTaps& k, float* score_out, std::uint8_t* scale_out) {
  forEachBlock<P>(count, [&]<typename Q, int kV>(int bx, int n) {
    responseBlock<Q, kV>(row + x0 + bx, x0 + bx, n, width, dist_y, k, score_out + bx,
                         scale_out + bx);
  });
}

static_assert(PaddedFrame::kRightSlack >= kVecs * Int16Path::kN, "block overrun stays in padding");
static_assert(PaddedFrame::kMargin > kMaxWindow, "windows stay in the padding");

#undef SSL_INLINE

}  // namespace

const KernelSet kSet{SSL_KERNEL_ISA_NAME, &matchRow<FloatPath>, &responseRow<FloatPath>,
                     &matchRow<Int16Path>, &responseRow<Int16Path>};

}  // namespace ssl::detect::detail::SSL_KERNEL_NS
