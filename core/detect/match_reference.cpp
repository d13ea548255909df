// Naive per-pixel SSL kernels, written for clarity: the fast kernels are tested against these.
#include "detect/match_reference.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace ssl::detect {
namespace {

struct Direction {
  int dx;
  int dy;
};
// Axis directions first, then diagonals: the fast kernel sums in this same order.
constexpr std::array<Direction, 8> kDirections{
    {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}}};

// Sums A = sum |I(xi) - I(sqrt(p) xi)| and B = sum |I(xi) - I(p xi)| over xi = 1..taps,
// snapshotting (A, B) after each xi listed in `ends` (ascending).
template <std::size_t N>
void directionSums(ImageView<const float> img, int x, int y, Direction d, double p,
                   const std::array<int, N>& ends, int num_ends, std::array<float, N>& a_out,
                   std::array<float, N>& b_out) {
  float a = 0.0F;
  float b = 0.0F;
  int e = 0;
  for (int xi = 1; xi <= ends[static_cast<std::size_t>(num_ends - 1)]; ++xi) {
    const int sb = tapSqrtP(xi, p);
    const int sc = tapP(xi, p);
    const float ia = img.at(x + d.dx * xi, y + d.dy * xi);
    const float ib = img.at(x + d.dx * sb, y + d.dy * sb);
    const float ic = img.at(x + d.dx * sc, y + d.dy * sc);
    a += std::fabs(ia - ib);
    b += std::fabs(ia - ic);
    while (e < num_ends && xi == ends[static_cast<std::size_t>(e)]) {
      a_out[static_cast<std::size_t>(e)] = a;
      b_out[static_cast<std::size_t>(e)] = b;
      ++e;
    }
  }
}

int borderDistance(int x, int y, int w, int h) {
  return std::min(std::min(x, w - 1 - x), std::min(y, h - 1 - y));
}

}  // namespace

void computeMatchReference(ImageView<const float> image, const MatchParams& params,
                           ImageView<float> out) {
  const int w = params.window;
  const std::array<int, 1> ends{w};
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (borderDistance(x, y, image.width, image.height) < w) {
        out.at(x, y) = 0.0F;
        continue;
      }
      float m = 0.0F;
      for (int d = 0; d < 4; ++d) {
        std::array<float, 1> a{};
        std::array<float, 1> b{};
        directionSums(image, x, y, kDirections[static_cast<std::size_t>(d)], params.p, ends, 1, a,
                      b);
        m += a[0] - b[0];
      }
      out.at(x, y) = m / static_cast<float>(w);
    }
  }
}

void computeResponseReference(ImageView<const float> image, const ResponseParams& params,
                              ImageView<float> score, ImageView<std::uint8_t> scale) {
  const int ns = params.num_windows;
  std::array<int, kMaxScales> axis_ends{};
  std::array<int, kMaxScales> diag_ends{};
  for (int s = 0; s < ns; ++s) {
    axis_ends[static_cast<std::size_t>(s)] = params.windows[static_cast<std::size_t>(s)];
    diag_ends[static_cast<std::size_t>(s)] =
        diagonalTaps(params.windows[static_cast<std::size_t>(s)]);
  }
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const int dist = borderDistance(x, y, image.width, image.height);
      // Per window: sum over directions of A - B, and of A + B + taps * noise floor.
      std::array<float, kMaxScales> diff{};
      std::array<float, kMaxScales> total{};
      // Only scales whose window fits are evaluated (the largest one that fits bounds xi).
      int fit = 0;
      while (fit < ns && params.windows[static_cast<std::size_t>(fit)] <= dist) ++fit;
      float best = 0.0F;
      std::uint8_t best_s = kNoScale;
      if (fit > 0) {
        for (int d = 0; d < params.directions; ++d) {
          const bool diag = d >= 4;
          std::array<float, kMaxScales> a{};
          std::array<float, kMaxScales> b{};
          directionSums(image, x, y, kDirections[static_cast<std::size_t>(d)], params.p,
                        diag ? diag_ends : axis_ends, fit, a, b);
          for (int s = 0; s < fit; ++s) {
            const auto su = static_cast<std::size_t>(s);
            const float taps = static_cast<float>(diag ? diag_ends[su] : axis_ends[su]);
            diff[su] += a[su] - b[su];
            total[su] += a[su] + b[su] + taps * params.noise_floor_dn;
          }
        }
        for (int s = 0; s < fit; ++s) {
          const auto su = static_cast<std::size_t>(s);
          const float v = diff[su] / total[su];
          if (v > best) {
            best = v;
            best_s = static_cast<std::uint8_t>(s);
          }
        }
      }
      score.at(x, y) = best;
      scale.at(x, y) = best_s;
    }
  }
}

}  // namespace ssl::detect
