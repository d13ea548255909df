// WaterCurrent: sum-of-sinusoids gusts about a mean current.
#include "sim/water_current.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "sim/random.hpp"

namespace ssl::sim {

std::optional<std::string> validateCurrent(const CurrentParams& p) {
  if (!p.mean_world_m_s.allFinite()) return "mean_m_s: must be finite";
  const auto bad = [](double v) { return !(v >= 0.0) || !std::isfinite(v); };
  if (bad(p.gust_sigma_m_s)) return "gust_sigma_m_s: must be >= 0";
  if (bad(p.vertical_fraction)) return "vertical_fraction: must be >= 0";
  if (!(p.gust_period_s > 0.0) || !std::isfinite(p.gust_period_s)) {
    std::ostringstream s;
    s << "gust_period_s: must be > 0, got " << p.gust_period_s;
    return s.str();
  }
  return std::nullopt;
}

WaterCurrent::WaterCurrent(const CurrentParams& params, std::uint64_t seed) : params_(params) {
  Rng rng(seed);
  const double a = params.gust_sigma_m_s * std::sqrt(2.0 / kComponents);
  for (int axis = 0; axis < 3; ++axis) {
    for (Component& c : axes_[static_cast<std::size_t>(axis)]) {
      const double period_s = params.gust_period_s * (0.5 + 1.5 * rng.uniform());
      c.amplitude_m_s = axis == 2 ? a * params.vertical_fraction : a;
      c.omega_rad_s = 2.0 * std::numbers::pi / period_s;
      c.phase_rad = 2.0 * std::numbers::pi * rng.uniform();
    }
  }
}

Eigen::Vector3d WaterCurrent::velocityWorld(double t_s) const {
  Eigen::Vector3d v = params_.mean_world_m_s;
  for (int axis = 0; axis < 3; ++axis) {
    for (const Component& c : axes_[static_cast<std::size_t>(axis)]) {
      v[axis] += c.amplitude_m_s * std::sin(c.omega_rad_s * t_s + c.phase_rad);
    }
  }
  return v;
}

Eigen::Vector3d WaterCurrent::accelerationWorld(double t_s) const {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    for (const Component& c : axes_[static_cast<std::size_t>(axis)]) {
      a[axis] += c.amplitude_m_s * c.omega_rad_s * std::cos(c.omega_rad_s * t_s + c.phase_rad);
    }
  }
  return a;
}

}  // namespace ssl::sim
