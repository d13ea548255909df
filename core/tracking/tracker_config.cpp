// validateConfig: range checks of every TrackerConfig field, naming the field.
#include "tracking/tracker_config.hpp"

#include <cmath>
#include <sstream>

namespace ssl::tracking {
namespace {

template <typename T>
std::optional<std::string> outside(const char* field, T value, T lo, T hi, bool lo_open = false,
                                   bool hi_open = false) {
  const bool finite = std::isfinite(static_cast<double>(value));
  const bool below = lo_open ? !(value > lo) : !(value >= lo);
  const bool above = hi_open ? !(value < hi) : !(value <= hi);
  if (finite && !below && !above) return std::nullopt;
  std::ostringstream os;
  os << field << ": must be in " << (lo_open ? "(" : "[") << lo << ", " << hi
     << (hi_open ? ")" : "]") << ", got " << value;
  return os.str();
}

}  // namespace

std::optional<std::string> validateConfig(const TrackerConfig& c) {
  constexpr double kInf = 1e300;
  constexpr double kPi = 3.14159265358979323846;
  // Open bounds where 0 would divide or make a log of 0; probabilities kept away from 1 so
  // that (1 - d) stays a usable floor.
  if (auto e = outside("num_particles", c.num_particles, 1, 1000000)) return e;
  if (auto e = outside("pixel_sigma_px", c.pixel_sigma_px, 0.0, 1000.0, true)) return e;
  if (auto e = outside("radius_log_sigma", c.radius_log_sigma, 0.0, 10.0, true)) return e;
  if (auto e = outside("outline_sigma", c.outline_sigma, 0.0, 10.0)) return e;
  if (auto e = outside("detection_probability", c.detection_probability, 0.0, 0.99, true)) return e;
  if (auto e = outside("false_landmarks_per_frame", c.false_landmarks_per_frame, 0.0, 1000.0, true))
    return e;
  if (auto e = outside("role_error_probability", c.role_error_probability, 0.0, 0.5)) return e;
  if (auto e = outside("min_detectable_radius_px", c.min_detectable_radius_px, 0.0, 1000.0, true))
    return e;
  if (auto e = outside("max_view_angle_rad", c.max_view_angle_rad, 0.0, kPi / 2, true)) return e;
  if (auto e = outside("marginal_detectability", c.marginal_detectability, 0.0, 1.0)) return e;
  if (auto e = outside("edge_margin_px", c.edge_margin_px, 0.0, 1000.0)) return e;
  if (auto e = outside("max_landmarks", c.max_landmarks, 1, 32)) return e;
  if (auto e = outside("target_position_walk_m_per_sqrt_s", c.target_position_walk_m_per_sqrt_s,
                       0.0, 100.0))
    return e;
  if (auto e = outside("target_manoeuvre_walk_m_per_sqrt_s", c.target_manoeuvre_walk_m_per_sqrt_s,
                       0.0, 100.0))
    return e;
  if (auto e = outside("target_manoeuvre_fraction", c.target_manoeuvre_fraction, 0.0, 1.0))
    return e;
  if (auto e = outside("target_rotation_walk_rad_per_sqrt_s", c.target_rotation_walk_rad_per_sqrt_s,
                       0.0, 10.0))
    return e;
  if (auto e = outside("resample_ess_fraction", c.resample_ess_fraction, 0.0, 1.0)) return e;
  if (auto e = outside("loss_timeout_s", c.loss_timeout_s, 0.0, kInf, true)) return e;
  if (auto e = outside("reinit_after_updates", c.reinit_after_updates, 1, 1000)) return e;
  if (auto e = outside("reinit_fraction", c.reinit_fraction, 0.0, 1.0, true)) return e;
  if (auto e = outside("reinit_min_case", c.reinit_min_case, 1, 4)) return e;
  if (auto e = outside("candidate_injection_fraction", c.candidate_injection_fraction, 0.0, 0.5))
    return e;
  if (auto e = outside("confirm_updates", c.confirm_updates, 0, 1000)) return e;
  if (auto e =
          outside("tentative_restart_after_updates", c.tentative_restart_after_updates, 1, 1000))
    return e;
  if (auto e = outside("init_range_sigma_fraction", c.init_range_sigma_fraction, 0.0, 10.0))
    return e;
  if (auto e = outside("init_lateral_sigma_rad", c.init_lateral_sigma_rad, 0.0, 1.0)) return e;
  if (auto e = outside("init_rotation_sigma_rad", c.init_rotation_sigma_rad, 0.0, kPi)) return e;
  if (auto e = outside("init_tilt_sigma_rad", c.init_tilt_sigma_rad, 0.0, kPi)) return e;
  if (auto e = outside("confidence_relative_sigma", c.confidence_relative_sigma, 0.0, 10.0, true))
    return e;
  return std::nullopt;
}

}  // namespace ssl::tracking
