// Parameters of the SSL matching function: the paper's single-window M and our multi-scale score.
#pragma once

#include <array>
#include <cmath>

namespace ssl {

// Largest window the kernel supports (limited by PaddedFrame::kMargin).
inline constexpr int kMaxWindow = 47;
inline constexpr int kMaxScales = 6;
// Scale index meaning "no scale valid / no positive response" in scale maps.
inline constexpr unsigned char kNoScale = 255;

// The paper's M(x, y) = m+x + m-x + m+y + m-y (paper-notes.md) with window w and ratio p:
//   m+x = (1/w) sum_{xi=1..w} |I(x+xi) - I(x+round(sqrt(p) xi))| - |I(x+xi) - I(x+round(p xi))|
// (the discrete integral; xi = 0 contributes nothing). Offsets are rounded half away from
// zero. Pixels whose window leaves the image (x < w, x > W-1-w, same in y) get M = 0.
struct MatchParams {
  int window = 40;  // w, taps per direction: cost is linear in w
  double p = 0.5;   // self-similarity ratio of the printed target
};

// Our detector's response (beyond the paper; see docs/architecture.md for the measurements):
// - several windows at once (default 7, 10, 14, 20, 28, 40: steps of sqrt 2), so patterns
//   down to ~6 px radius still fill a window and every pattern has a window near 0.8 R; the sums
//   for the smaller windows are prefixes of the larger one's, so all scales cost one pass of the
//   largest window;
// - 8 directions (the axes and the diagonals; diagonal windows have round(w / sqrt 2) taps so
//   they span the same distance as the axis ones);
// - per direction, a contrast-normalised score n = (A - B) / (A + B + taps * noise_floor_dn)
//   where A = sum |I(xi) - I(sqrt(p) xi)| (large on a pattern: sqrt(p)-antisimilar) and
//   B = sum |I(xi) - I(p xi)| (small on a pattern: p-similar). n is in (-1, 1), ~1 at a
//   pattern centre whatever the contrast, ~0 on flat or random texture; noise_floor_dn stops
//   flat regions with sensor noise from scoring high.
// The score of a pixel is the mean of n over the directions, maximised over the windows
// that fit inside the image at that pixel (windows leaving the image are skipped).
struct ResponseParams {
  std::array<int, kMaxScales> windows{7, 10, 14, 20, 28, 40};  // ascending
  int num_windows = 6;
  double p = 0.5;
  int directions = 8;           // 4 (axes) or 8 (axes + diagonals)
  float noise_floor_dn = 2.0F;  // per tap, in grey levels
};

// Taps for window step xi along a direction: the three offsets (in steps) of the matching
// function. Shared by the fast kernel and the reference so both round identically.
inline int tapSqrtP(int xi, double p) { return static_cast<int>(std::lround(std::sqrt(p) * xi)); }
inline int tapP(int xi, double p) { return static_cast<int>(std::lround(p * xi)); }
// Taps of a diagonal window spanning the same distance as an axis window of w taps.
inline int diagonalTaps(int window) {
  return static_cast<int>(std::lround(window / std::sqrt(2.0)));
}

}  // namespace ssl
