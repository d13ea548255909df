// wrapPi: angles to (-pi, pi], for yaw errors and yaw differences.
#pragma once

#include <cmath>
#include <numbers>

namespace ssl::control {

// `angle_rad` wrapped to (-pi, pi]. Finite input gives finite output; NaN stays NaN.
[[nodiscard]] inline double wrapPi(double angle_rad) noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::remainder(angle_rad, kTwoPi);  // [-pi, pi]
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

}  // namespace ssl::control
