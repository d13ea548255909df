// RadiusEstimator: log-polar radial profiles correlated with the ideal self-similar pattern.
#include "ssl/radius_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ssl {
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

RadiusEstimator::RadiusEstimator(double p)
    : p_(p), half_period_k_(static_cast<float>(std::log(std::sqrt(p)) / std::log(double{kQ}))) {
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
    auto& s1 = s1_[ru];
    auto& s2 = s2_[ru];
    s1[0] = 0.0;
    s2[0] = 0.0;
    int n = 0;
    float rho = kRho0;
    for (; n < n_samples; ++n, rho *= kQ) {
      const float v = sampleBilinear(image, valid, cx + rho * cos_[ru], cy + rho * sin_[ru]);
      if (std::isnan(v)) break;
      const auto nu = static_cast<std::size_t>(n);
      s1[nu + 1] = s1[nu] + double{v};
      s2[nu + 1] = s2[nu] + double{v} * double{v};
    }
    n_valid_[ru] = n;
  }

  // Per ray: the correlation of its profile with the ideal one for every candidate radius
  // index m, then the ray's own radius (the largest m whose correlation is within 15% of the
  // ray's best: R, not R p -- see the header). Per ray, because a tilted pattern is an
  // ellipse: every ray through the centre is still self-similar, with its own radius.
  const int m_min = -lo;
  std::array<float, kRays> ray_radius{};
  std::array<float, kRays> ray_fit{};
  int rays = 0;
  for (int r = 0; r < kRays; ++r) {
    const auto ru = static_cast<std::size_t>(r);
    const auto& s1 = s1_[ru];
    const auto& s2 = s2_[ru];
    auto sum = [&](const std::array<double, kMaxSamples + 1>& s, int a, int b) {
      return s[static_cast<std::size_t>(b + 1)] - s[static_cast<std::size_t>(a)];
    };
    std::array<float, kMaxSamples> corr{};
    float best = -1.0F;
    int m_last = m_min - 1;
    for (int m = m_min; m + hi < n_valid_[ru]; ++m) {
      const int a = m + lo;
      const int b = m + hi;
      const double n = b - a + 1;
      const double sp = sum(s1, a, b);
      const double spp = sum(s2, a, b);
      // Paper (1) outside R and on alternate bands inwards: (m, b], then every other band.
      double spt = sum(s1, m + 1, b);
      double n1 = b - m;
      bool paper = false;
      int upper = m;  // inclusive top of the current band
      for (int j = 1; upper >= a; ++j) {
        const int lower =
            std::max(a, static_cast<int>(std::lround(static_cast<double>(m) - j * double{h})) + 1);
        if (paper && lower <= upper) {
          spt += sum(s1, lower, upper);
          n1 += upper - lower + 1;
        }
        paper = !paper;
        upper = lower - 1;
      }
      const double var_p = n * spp - sp * sp;
      const double var_t = n * n1 - n1 * n1;
      const double c =
          var_p > 1e-9 && var_t > 0.0 ? (n * spt - sp * n1) / std::sqrt(var_p * var_t) : 0.0;
      corr[static_cast<std::size_t>(m)] = static_cast<float>(c);
      best = std::max(best, static_cast<float>(c));
      m_last = m;
    }
    if (m_last < m_min || best <= 0.0F) continue;
    int m = m_last;
    while (m > m_min && corr[static_cast<std::size_t>(m)] < 0.85F * best) --m;
    while (m > m_min && corr[static_cast<std::size_t>(m - 1)] > corr[static_cast<std::size_t>(m)]) {
      --m;
    }
    float delta = 0.0F;
    if (m > m_min && m < m_last) {
      const float ca = corr[static_cast<std::size_t>(m - 1)];
      const float cb = corr[static_cast<std::size_t>(m)];
      const float cc = corr[static_cast<std::size_t>(m + 1)];
      const float denom = ca - 2.0F * cb + cc;
      if (denom < 0.0F) delta = std::clamp(0.5F * (ca - cc) / denom, -0.5F, 0.5F);
    }
    ray_radius[static_cast<std::size_t>(rays)] =
        kRho0 * std::pow(kQ, static_cast<float>(m) + delta);
    ray_fit[static_cast<std::size_t>(rays)] = corr[static_cast<std::size_t>(m)];
    ++rays;
  }
  if (rays < kRays / 2) return {};
  // Missing rays (cut by the valid region) count as failed fits for the median.
  for (int r = rays; r < kRays; ++r) ray_fit[static_cast<std::size_t>(r)] = -1.0F;
  RadiusEstimate out;
  // The fit is the lower quartile over rays: on a real pattern nearly every ray fits (the
  // target keeps paper around each pattern), while stripes, edges and blobs fit along a
  // few directions only.
  std::sort(ray_fit.begin(), ray_fit.end());
  out.fit = ray_fit[kRays / 4];
  // Radius: the upper quartile of the rays' radii, i.e. the major axis of a tilted pattern
  // (what gives the range), robust to a few rays caught by a neighbour or an alias.
  std::sort(ray_radius.begin(), ray_radius.begin() + rays);
  out.radius_px = ray_radius[static_cast<std::size_t>((3 * rays) / 4)];
  // A projected circle is an ellipse: the rays' radii stay within the axis ratio (2 at a
  // tilt of 60 degrees). Far more spread means the rays found unrelated structure.
  const float r_low = ray_radius[static_cast<std::size_t>(rays / 4)];
  if (r_low <= 0.0F || out.radius_px / r_low > kMaxAxisRatio) out.fit = -1.0F;
  return out;
}

}  // namespace ssl
