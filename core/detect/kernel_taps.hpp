// KernelTaps: the precomputed tap offsets the vector kernels walk, shared by every ISA build.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "detect/match_params.hpp"

namespace ssl::detect::detail {

// Offsets (elements) of the three taps for xi = 1..taps along one direction, and where each
// scale's window ends.
struct DirectionTaps {
  std::ptrdiff_t step = 0;  // elements from one position along the direction to the next
  std::array<std::ptrdiff_t, kMaxWindow> a{};
  std::array<std::ptrdiff_t, kMaxWindow> b{};
  std::array<std::ptrdiff_t, kMaxWindow> c{};
  std::array<int, kMaxScales> ends{};     // xi count at the end of each scale's window
  std::array<float, kMaxScales> eps{};    // taps * noise floor, per scale
  std::array<float, kMaxScales> inv_w{};  // 1 / taps, per scale (paper M)
};

struct KernelTaps {
  std::array<DirectionTaps, 8> dirs;
  int num_dirs = 4;
  int num_scales = 1;
  std::array<int, kMaxScales> windows{};      // axis window of each scale (validity)
  std::array<float, kMaxScales> eps_total{};  // sum over directions of taps * noise floor
  // p is exactly 1/2 (the printed target's ratio): the float kernels then take a path whose
  // tap pattern is known at compile time (kernel_rows.inc, halfPDirection).
  bool half_p = false;
};

// The taps of p = 1/2 as integer arithmetic, so they are constants of the build: round(xi
// sqrt(1/2)) is the largest b with (2b - 1)^2 < 2 xi^2 (xi / sqrt 2 is never a half-integer),
// and round(xi / 2) rounds halves away from zero. Equal to tapSqrtP / tapP at p = 0.5 (tested).
constexpr int halfPTapB(int xi) {
  int b = 0;
  while ((2 * b + 1) * (2 * b + 1) < 2 * xi * xi) ++b;
  return b;
}
constexpr int halfPTapC(int xi) { return (xi + 1) / 2; }

// One row of output: pixels x0 .. x0+count-1 of the row whose pixel 0 is at `row`.
// `dist_y` is the row's distance to the nearest top/bottom border.
using MatchRowFn = void (*)(const float* row, int x0, int count, int width, int dist_y,
                            const KernelTaps& k, float* out);
using ResponseRowFn = void (*)(const float* row, int x0, int count, int width, int dist_y,
                               const KernelTaps& k, float* score_out, std::uint8_t* scale_out);

using MatchRow16Fn = void (*)(const std::int16_t* row, int x0, int count, int width, int dist_y,
                              const KernelTaps& k, float* out);
using ResponseRow16Fn = void (*)(const std::int16_t* row, int x0, int count, int width, int dist_y,
                                 const KernelTaps& k, float* score_out, std::uint8_t* scale_out);

struct KernelSet {
  const char* isa;
  MatchRowFn match_row;
  ResponseRowFn response_row;
  MatchRow16Fn match_row16;
  ResponseRow16Fn response_row16;
};

// One per compiled instruction set (kernel_isa_*.cpp); null when not compiled in.
const KernelSet* kernelsAvx512();
const KernelSet* kernelsAvx2();
const KernelSet* kernelsGeneric();

}  // namespace ssl::detect::detail
