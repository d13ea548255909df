// Parameters of the SSL matching function: the paper's single-window M and our multi-scale score.
#pragma once

#include <array>
#include <cmath>

namespace ssl::detect {

// Largest window the kernel supports (limited by PaddedFrame::kMargin).
inline constexpr int kMaxWindow = 47;
inline constexpr int kMaxScales = 6;
// Scale index meaning "no scale valid / no positive response" in scale maps.
inline constexpr unsigned char kNoScale = 255;

// Arithmetic of the kernel's sums. Both give the same scores on 8-bit frames (the sums are
// of integers below 2^15, exact in either). kFloat is the design's reference arithmetic, and
// the only one for float input; kInt16 is exact for 8-bit frames and refuses a frame loaded
// from float data; kAuto takes int16 whenever the frame was loaded from 8-bit data, else
// float. Their speeds are in docs/measurements.md (the service's vision.arithmetic picks).
enum class Arithmetic { kAuto, kFloat, kInt16 };

// The paper's M(x, y) = m+x + m-x + m+y + m-y (paper-notes.md) with window w and ratio p:
//   m+x = (1/w) sum_{xi=1..w} |I(x+xi) - I(x+round(sqrt(p) xi))| - |I(x+xi) - I(x+round(p xi))|
// (the discrete integral; xi = 0 contributes nothing). Offsets are rounded half away from
// zero. Pixels whose window leaves the image (x < w, x > W-1-w, same in y) get M = 0.
struct MatchParams {
  int window = 40;  // w, taps per direction: cost is linear in w
  double p = 0.5;   // self-similarity ratio of the printed target
  Arithmetic arithmetic = Arithmetic::kAuto;
};

// Our detector's response (beyond the paper; see docs/architecture.md for the measurements):
// - several windows at once (default 7, 10, 14, 20, 28, 40: steps of sqrt 2), so patterns
//   down to ~6 px radius still fill a window and every pattern has a window near 0.8 R; the sums
//   for the smaller windows are prefixes of the larger one's, so all scales cost one pass of the
//   largest window;
// - 8 directions (the axes and the diagonals; diagonal windows have round(w / sqrt 2) taps so
//   they span the same distance as the axis ones);
// - a contrast-normalised score: with A = sum |I(xi) - I(sqrt(p) xi)| (large on a pattern:
//   sqrt(p)-antisimilar) and B = sum |I(xi) - I(p xi)| (small on a pattern: p-similar),
//   n = sum_dirs (A - B) / sum_dirs (A + B + taps * noise_floor_dn), in (-1, 1): ~1 at a
//   pattern centre whatever the contrast, ~0 on flat or random texture; noise_floor_dn stops
//   flat regions with sensor noise from scoring high. (Normalising each direction before
//   averaging, as first tried, measured within a pattern or two of this form on the quality
//   suite, and costs a reciprocal per direction and window; docs/architecture.md.)
// The score of a pixel is n maximised over the windows that fit inside the image at that
// pixel (windows leaving the image are skipped).
struct ResponseParams {
  std::array<int, kMaxScales> windows{7, 10, 14, 20, 28, 0};  // ascending
  int num_windows = 5;
  double p = 0.5;
  int directions = 8;           // 4 (axes) or 8 (axes + diagonals)
  float noise_floor_dn = 4.0F;  // per tap, in grey levels
  Arithmetic arithmetic = Arithmetic::kAuto;
  // Compute only every row_step-th row of each ROI (from its first row): the detector's
  // coarse full-frame search. Other rows of the outputs are left untouched.
  int row_step = 1;
};

// Taps for window step xi along a direction: the three offsets (in steps) of the matching
// function. Shared by the fast kernel and the reference so both round identically.
inline int tapSqrtP(int xi, double p) { return static_cast<int>(std::lround(std::sqrt(p) * xi)); }
inline int tapP(int xi, double p) { return static_cast<int>(std::lround(p * xi)); }
// Taps of a diagonal window spanning the same distance as an axis window of w taps.
inline int diagonalTaps(int window) {
  return static_cast<int>(std::lround(window / std::sqrt(2.0)));
}

}  // namespace ssl::detect
