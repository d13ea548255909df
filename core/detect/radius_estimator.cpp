// RadiusEstimator: log-polar radial profiles correlated with the ideal self-similar pattern.
#include "detect/radius_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#ifdef SSL_RADIUS_DEBUG
#include <cstdio>
#endif

namespace ssl::detect {
namespace {

// Bilinear sample, or NaN when the 2x2 neighbourhood is not inside `valid`.
float sampleBilinear(ImageView<const float> img, const Rect& valid, float x, float y) {
  const float fx = std::floor(x);
  const float fy = std::floor(y);
  const int ix = static_cast<int>(fx);
  const int iy = static_cast<int>(fy);
  if (ix < valid.x || iy < valid.y || ix + 1 >= valid.right() || iy + 1 >= valid.bottom()) {
    return std::nanf("");
  }
  const float ax = x - fx;
  const float ay = y - fy;
  const float* r0 = img.row(iy) + ix;
  const float* r1 = img.row(iy + 1) + ix;
  const float top = r0[0] + ax * (r0[1] - r0[0]);
  const float bottom = r1[0] + ax * (r1[1] - r1[0]);
  return top + ay * (bottom - top);
}

}  // namespace

// Least-squares fit of 1 / R(theta)^2 = A cos^2 + B sin^2 + C sin cos (an ellipse centred on
// the landmark) to the diameters, then again without the worst one while it is off by more
// than 25% (a diameter locked on an alias: the sheet's edge, a neighbour), at most twice and
// keeping at least 5 of 8. 3x3 normal equations by Cramer's rule.
RadiusEstimator::EllipseFit RadiusEstimator::fitEllipse(const std::array<float, kRays / 2>& diam,
                                                        const std::array<int, kRays / 2>& ray,
                                                        int n) const {
  EllipseFit best;
  std::array<bool, kRays / 2> skip{};
  for (int pass = 0; pass < 3; ++pass) {
    double m[3][3] = {};
    double v[3] = {};
    int used = 0;
    for (int i = 0; i < n; ++i) {
      if (skip[static_cast<std::size_t>(i)]) continue;
      const auto ru = static_cast<std::size_t>(ray[static_cast<std::size_t>(i)]);
      const double c = cos_[ru];
      const double s = sin_[ru];
      const double f[3] = {c * c, s * s, s * c};
      const double r = diam[static_cast<std::size_t>(i)];
      const double y = 1.0 / (r * r);
      for (int a = 0; a < 3; ++a) {
        v[a] += f[a] * y;
        for (int b = 0; b < 3; ++b) m[a][b] += f[a] * f[b];
      }
      ++used;
    }
    if (used < 4) return best;
    auto det3 = [](const double(&q)[3][3]) {
      return q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
             q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
             q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
    };
    const double d = det3(m);
    if (std::abs(d) < 1e-12) return best;
    double sol[3];
    for (int k = 0; k < 3; ++k) {
      double mk[3][3];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) mk[a][b] = b == k ? v[a] : m[a][b];
      sol[k] = det3(mk) / d;
    }
    // Eigenvalues of [[A, C/2], [C/2, B]]: 1 / axis^2.
    const double mean = 0.5 * (sol[0] + sol[1]);
    const double half =
        std::sqrt(0.25 * (sol[0] - sol[1]) * (sol[0] - sol[1]) + 0.25 * sol[2] * sol[2]);
    const double l_min = mean - half;
    const double l_max = mean + half;
    if (!(l_min > 0.0)) return best;
    EllipseFit e;
    e.ok = true;
    e.major = static_cast<float>(1.0 / std::sqrt(l_min));
    e.minor = static_cast<float>(1.0 / std::sqrt(l_max));
    // The minor axis is the eigenvector of the larger eigenvalue, at 0.5 atan2(C, A - B) for
    // the form A c^2 + B s^2 + C s c; the major axis is perpendicular to it.
    double angle = 0.5 * std::atan2(sol[2], sol[0] - sol[1]) + 0.5 * std::numbers::pi;
    if (angle >= std::numbers::pi) angle -= std::numbers::pi;
    if (angle < 0.0) angle += std::numbers::pi;
    e.angle_rad = static_cast<float>(angle);
    double worst = 0.0;
    int worst_i = -1;
    double ss = 0.0;
    for (int i = 0; i < n; ++i) {
      if (skip[static_cast<std::size_t>(i)]) continue;
      const auto ru = static_cast<std::size_t>(ray[static_cast<std::size_t>(i)]);
      const double c = cos_[ru];
      const double s = sin_[ru];
      const double pred =
          1.0 / std::sqrt(std::max(1e-12, sol[0] * c * c + sol[1] * s * s + sol[2] * s * c));
      const double rel = std::abs(double{diam[static_cast<std::size_t>(i)]} - pred) / pred;
      ss += rel * rel;
      if (rel > worst) {
        worst = rel;
        worst_i = i;
      }
    }
    e.rms_rel = static_cast<float>(std::sqrt(ss / used));
    best = e;
    if (worst > 0.25 && used > 5) {
      skip[static_cast<std::size_t>(worst_i)] = true;
    } else {
      break;
    }
  }
  return best;
}

RadiusEstimator::RadiusEstimator(double p)
    : half_period_k_(static_cast<float>(std::log(std::sqrt(p)) / std::log(double{kQ}))) {
  for (int k = 0; k < kMaxSamples; ++k) {
    rho_[static_cast<std::size_t>(k)] = static_cast<float>(double{kRho0} * std::pow(double{kQ}, k));
  }
  for (int r = 0; r < kRays; ++r) {
    // Offset by half a step so no ray runs exactly along a pixel row or column.
    const double theta = (r + 0.5) * 2.0 * std::numbers::pi / kRays;
    cos_[static_cast<std::size_t>(r)] = static_cast<float>(std::cos(theta));
    sin_[static_cast<std::size_t>(r)] = static_cast<float>(std::sin(theta));
  }
}

RadiusEstimate RadiusEstimator::estimate(ImageView<const float> image, const Rect& valid, float cx,
                                         float cy, float max_radius_px) {
  // Window of a candidate at index m: samples m + lo .. m + hi, rho in [0.3 R, 1.25 R].
  const double log_q = std::log(double{kQ});
  const int lo = static_cast<int>(std::lround(std::log(0.3) / log_q));
  const int hi = static_cast<int>(std::lround(std::log(1.25) / log_q));
  const float h = -half_period_k_;  // samples per band (> 0)
  const int m_max_radius = static_cast<int>(
      std::floor(std::log(double{std::max(max_radius_px, kRho0) / kRho0}) / log_q));
  const int n_samples = std::min(kMaxSamples, m_max_radius + hi + 1);

  for (int r = 0; r < kRays; ++r) {
    const auto ru = static_cast<std::size_t>(r);
    auto& s0 = s0_[ru];
    auto& s1 = s1_[ru];
    auto& s2 = s2_[ru];
    s0[0] = 0.0;
    s1[0] = 0.0;
    s2[0] = 0.0;
    int n = 0;
    for (; n < n_samples; ++n) {
      const auto nu = static_cast<std::size_t>(n);
      const float rho = rho_[nu];
      const float v = sampleBilinear(image, valid, cx + rho * cos_[ru], cy + rho * sin_[ru]);
      if (std::isnan(v)) break;
      // Every sample weighs the same: uniform in log radius, so each band counts equally.
      // (Weighting by rho, uniform in radius, was tried: it raised the fits of blurred
      // patterns and of look-alikes alike.)
      s0[nu + 1] = s0[nu] + 1.0;
      s1[nu + 1] = s1[nu] + double{v};
      s2[nu + 1] = s2[nu] + double{v} * double{v};
    }
    n_valid_[ru] = n;
  }

  auto sum = [](const std::array<double, kMaxSamples + 1>& acc, int a, int b) {
    return acc[static_cast<std::size_t>(b) + 1] - acc[static_cast<std::size_t>(a)];
  };
  // Pass 1, per ray: the correlation of its profile with the ideal one for every candidate
  // radius index m (kNoFit where the ray is too short).
  const int m_min = -lo;
  int m_end = m_min;  // one past the last candidate any ray reaches
  for (int r = 0; r < kRays; ++r) {
    const auto ru = static_cast<std::size_t>(r);
    const auto& s0 = s0_[ru];
    const auto& s1 = s1_[ru];
    const auto& s2 = s2_[ru];
    auto& corr = corr_[ru];
    corr.fill(kNoFit);
    for (int m = m_min; m + hi < n_valid_[ru]; ++m) {
      const int a = m + lo;
      const int b = m + hi;
      const double n = sum(s0, a, b);
      const double sp = sum(s1, a, b);
      const double spp = sum(s2, a, b);
      // Paper (1) outside R and on alternate bands inwards: (m, b], then every other band.
      double spt = sum(s1, m + 1, b);
      double n1 = sum(s0, m + 1, b);
      bool paper = false;
      int upper = m;  // inclusive top of the current band
      for (int j = 1; upper >= a; ++j) {
        const int lower =
            std::max(a, static_cast<int>(std::lround(static_cast<double>(m) - j * double{h})) + 1);
        if (paper && lower <= upper) {
          spt += sum(s1, lower, upper);
          n1 += sum(s0, lower, upper);
        }
        paper = !paper;
        upper = lower - 1;
      }
      const double var_p = n * spp - sp * sp;
      const double var_t = n * n1 - n1 * n1;
      const double c = var_p > 1e-9 * n * n && var_t > 0.0
                           ? (n * spt - sp * n1) / std::sqrt(var_p * var_t)
                           : 0.0;
      corr[static_cast<std::size_t>(m)] = static_cast<float>(c);
      m_end = std::max(m_end, m + 1);
    }
  }
#ifdef SSL_RADIUS_DEBUG
  for (int r = 0; r < kRays; ++r) {
    std::fprintf(stderr, "ray %d:", r);
    for (int mm = m_min; mm < m_end; mm += 4) {
      std::fprintf(stderr, " %.0f:%.2f", double{kRho0 * std::pow(kQ, static_cast<float>(mm))},
                   double{corr_[static_cast<std::size_t>(r)][static_cast<std::size_t>(mm)]});
    }
    std::fprintf(stderr, "\n");
  }
#endif

  // Pass 2, per ray: its own radius, the largest whose fit is within 15% of the ray's best
  // (R, not R p: see the header), climbed to its local maximum. Per ray, because a tilted
  // pattern is an ellipse, and every ray through its centre is still self-similar with its
  // own radius.
  std::array<int, kRays> ray_m{};
  std::array<int, kRays> sorted_m{};
  int n_m = 0;
  for (int r = 0; r < kRays; ++r) {
    const auto& corr = corr_[static_cast<std::size_t>(r)];
    float best = kNoFit;
    int m = -1;
    for (int k = m_min; k < m_end; ++k) best = std::max(best, corr[static_cast<std::size_t>(k)]);
    if (best > 0.0F) {
      for (int k = m_end - 1; k >= m_min && m < 0; --k) {
        if (corr[static_cast<std::size_t>(k)] >= 0.85F * best) m = k;
      }
      while (m > m_min &&
             corr[static_cast<std::size_t>(m - 1)] > corr[static_cast<std::size_t>(m)]) {
        --m;
      }
      sorted_m[static_cast<std::size_t>(n_m++)] = m;
    }
    ray_m[static_cast<std::size_t>(r)] = m;
  }
  if (n_m < kRays / 2) return {};
  std::nth_element(sorted_m.begin(), sorted_m.begin() + n_m / 2, sorted_m.begin() + n_m);
  const int m_median = sorted_m[static_cast<std::size_t>(n_m / 2)];

  std::array<float, kRays> ray_radius{};  // by ray index, 0 = not measured
  std::array<float, kRays> ray_fit{};
  std::array<float, kRays> ray_level{};
  const int lo_inner = static_cast<int>(std::lround(std::log(0.1) / log_q));
  int rays = 0;
  for (int r = 0; r < kRays; ++r) {
    const auto ru = static_cast<std::size_t>(r);
    const auto& s0 = s0_[ru];
    const auto& s1 = s1_[ru];
    const auto& corr = corr_[ru];
    const int m = ray_m[ru];
    if (m < 0) continue;
    // A ray cut short by the frame (or the loaded ROI) before it could test the radius the
    // other rays agree on may have settled for an alias R p of it: it counts as missing.
    if (n_valid_[ru] - hi - 1 < m_median) continue;
    const int a_m = m_min;
    const int b_m = m_end - 1;
    float delta = 0.0F;
    if (m > a_m && m < b_m && corr[static_cast<std::size_t>(m + 1)] != kNoFit) {
      const float ca = corr[static_cast<std::size_t>(m - 1)];
      const float cb = corr[static_cast<std::size_t>(m)];
      const float cc = corr[static_cast<std::size_t>(m + 1)];
      const float denom = ca - 2.0F * cb + cc;
      if (denom < 0.0F) delta = std::clamp(0.5F * (ca - cc) / denom, -0.5F, 0.5F);
    }
    ray_radius[ru] = kRho0 * std::pow(kQ, static_cast<float>(m) + delta);
    ray_fit[static_cast<std::size_t>(rays)] = corr[static_cast<std::size_t>(m)];
    // Inner level: where the mean of rho in [0.1 R, 0.3 R] sits between the ink level
    // (outer band, [sqrt(p) R, R]) and the paper level ([R, 1.25 R]). A self-similar pattern
    // keeps alternating bands all the way in, so its interior averages to about half way
    // (still true once blur has merged the bands into grey); a nested shape (a dark blob in
    // a ring, an icon) fits the outer bands just as well but its interior is solid.
    const int inner_end = m + lo - 1;
    const int inner_begin = std::max(0, m + lo_inner);
    float level = 0.5F;
    if (inner_end - inner_begin >= 4) {
      const double n_in = sum(s0, inner_begin, inner_end);
      const int ink_begin = static_cast<int>(std::lround(static_cast<double>(m) - double{h})) + 1;
      const double ink = sum(s1, ink_begin, m) / sum(s0, ink_begin, m);
      const double paper = sum(s1, m + 1, m + hi) / sum(s0, m + 1, m + hi);
      if (paper - ink > 1e-6) {
        level = static_cast<float>((sum(s1, inner_begin, inner_end) / n_in - ink) / (paper - ink));
      } else {
        level = 0.0F;  // no contrast between paper and ink: not our pattern
      }
    }
    ray_level[static_cast<std::size_t>(rays)] = level;
    ++rays;
  }
  if (rays < kRays / 2) return {};
  // Missing rays (cut by the valid region) count as failed fits.
  for (int r = rays; r < kRays; ++r) ray_fit[static_cast<std::size_t>(r)] = -1.0F;
  RadiusEstimate out;
  // The fit is the lower quartile over rays: on a real pattern nearly every ray fits (the
  // target keeps paper around each pattern), while stripes, edges and blobs fit along a
  // few directions only.
  std::sort(ray_fit.begin(), ray_fit.end());
  out.fit = ray_fit[kRays / 4];
  auto level_mid = ray_level.begin() + rays / 2;
  std::nth_element(ray_level.begin(), level_mid, ray_level.begin() + rays);
  out.inner_level = *level_mid;
  // A projected circle is an ellipse, symmetric about its centre: opposite rays see the same
  // radius. A ray that runs into a neighbouring pattern may fit its rings too (at ~2 R), but
  // the opposite ray does not, so each diameter takes the smaller of its two radii. The
  // radius is the longest diameter (the major axis: what gives the range).
  std::array<float, kRays / 2> diam{};
  std::array<int, kRays / 2> diam_ray{};
  int diameters = 0;
  for (int r = 0; r < kRays / 2; ++r) {
    const float a = ray_radius[static_cast<std::size_t>(r)];
    const float b = ray_radius[static_cast<std::size_t>(r + kRays / 2)];
    if (a > 0.0F && b > 0.0F) {
      diam[static_cast<std::size_t>(diameters)] = std::min(a, b);
      diam_ray[static_cast<std::size_t>(diameters++)] = r;
    }
  }
  if (diameters < kRays / 4) return {};
  const EllipseFit e = fitEllipse(diam, diam_ray, diameters);
  // The diameters must be those of an ellipse with the axis ratio of a tilt up to ~65
  // degrees: stripes (a degenerate, infinitely long "ellipse"), checkerboards (4-fold, not
  // 2-fold, symmetry) and texture do not fit one.
  if (!e.ok || e.major / e.minor > kMaxAxisRatio || e.rms_rel > kMaxEllipseResidual) {
    out.fit = -1.0F;
  }
  out.radius_px = e.ok ? e.major : 0.0F;
  out.minor_px = e.ok ? e.minor : 0.0F;
  out.axis_angle_rad = e.ok ? e.angle_rad : 0.0F;
  return out;
}

}  // namespace ssl::detect
