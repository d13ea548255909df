// WaterCurrent: a constant current plus seeded gusts, as a smooth function of time.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace ssl::sim {

struct CurrentParams {
  // Mean water velocity, NED (m/s): e.g. (0, 0.2, 0) is a 0.2 m/s current towards the east.
  Eigen::Vector3d mean_world_m_s = Eigen::Vector3d::Zero();
  // RMS of the gusts on each horizontal axis (m/s); the vertical axis gets
  // vertical_fraction of it. 0 disables the gusts.
  double gust_sigma_m_s = 0.0;
  double vertical_fraction = 0.2;
  // Typical period of a gust (s): the components' periods spread over [0.5, 2] times it.
  double gust_period_s = 8.0;
};

std::optional<std::string> validateCurrent(const CurrentParams& params);

// v(t) = mean + sum_k a sin(omega_k t + phi_k) per axis, kComponents sinusoids whose
// periods and phases are drawn from the seed, with a = sigma sqrt(2 / kComponents) so each
// axis has the configured RMS. Smooth, with an exact derivative, and a pure function of
// time (the integrator evaluates it at its stage times). It is a gust model, not turbulence:
// the water is uniform over the vehicle and irrotational.
class WaterCurrent {
 public:
  static constexpr int kComponents = 4;

  WaterCurrent() = default;
  WaterCurrent(const CurrentParams& params, std::uint64_t seed);

  [[nodiscard]] Eigen::Vector3d velocityWorld(double t_s) const;
  [[nodiscard]] Eigen::Vector3d accelerationWorld(double t_s) const;
  [[nodiscard]] const CurrentParams& params() const { return params_; }

 private:
  struct Component {
    double amplitude_m_s = 0.0;
    double omega_rad_s = 0.0;
    double phase_rad = 0.0;
  };
  CurrentParams params_;
  std::array<std::array<Component, kComponents>, 3> axes_{};
};

}  // namespace ssl::sim
