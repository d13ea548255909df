// auv-homing.yaml's `tracker:`: every field of tracking::TrackerConfig, then its validation.
#include <limits>
#include <string>
#include <vector>

#include "config/service/section_readers.hpp"

namespace ssl::config::service_sections {

yaml::Fail readTracker(const yaml::Section& root, tracking::TrackerConfig* t) {
  struct RealField {
    const char* key;
    double* value;
  };
  struct IntField {
    const char* key;
    int* value;
  };
  const std::vector<RealField> reals = {
      {"pixel_sigma_px", &t->pixel_sigma_px},
      {"radius_log_sigma", &t->radius_log_sigma},
      {"outline_sigma", &t->outline_sigma},
      {"detection_probability", &t->detection_probability},
      {"false_landmarks_per_frame", &t->false_landmarks_per_frame},
      {"role_error_probability", &t->role_error_probability},
      {"min_detectable_radius_px", &t->min_detectable_radius_px},
      {"max_view_angle_rad", &t->max_view_angle_rad},
      {"marginal_detectability", &t->marginal_detectability},
      {"edge_margin_px", &t->edge_margin_px},
      {"target_position_walk_m_per_sqrt_s", &t->target_position_walk_m_per_sqrt_s},
      {"target_manoeuvre_walk_m_per_sqrt_s", &t->target_manoeuvre_walk_m_per_sqrt_s},
      {"target_manoeuvre_fraction", &t->target_manoeuvre_fraction},
      {"target_rotation_walk_rad_per_sqrt_s", &t->target_rotation_walk_rad_per_sqrt_s},
      {"resample_ess_fraction", &t->resample_ess_fraction},
      {"loss_timeout_s", &t->loss_timeout_s},
      {"reinit_fraction", &t->reinit_fraction},
      {"init_range_sigma_fraction", &t->init_range_sigma_fraction},
      {"init_lateral_sigma_rad", &t->init_lateral_sigma_rad},
      {"init_rotation_sigma_rad", &t->init_rotation_sigma_rad},
      {"init_tilt_sigma_rad", &t->init_tilt_sigma_rad},
      {"confidence_relative_sigma", &t->confidence_relative_sigma},
  };
  const std::vector<IntField> ints = {
      {"num_particles", &t->num_particles},
      {"max_landmarks", &t->max_landmarks},
      {"reinit_after_updates", &t->reinit_after_updates},
      {"reinit_min_case", &t->reinit_min_case},
      {"confirm_updates", &t->confirm_updates},
  };
  std::vector<std::string> keys = {"seed"};
  for (const RealField& f : reals) keys.emplace_back(f.key);
  for (const IntField& f : ints) keys.emplace_back(f.key);
  yaml::Section s;
  if (auto f = root.open("tracker", keys, &s)) return f;
  for (const RealField& f : reals) {
    if (auto fail = s.real(f.key, f.value)) return fail;
  }
  // Wide bounds here (what an int holds); validateConfig() says what is sensible.
  for (const IntField& f : ints) {
    if (auto fail = s.integer(f.key, -1'000'000'000, 1'000'000'000, f.value)) return fail;
  }
  if (auto f =
          s.integer<std::uint64_t>("seed", 0, std::numeric_limits<long long>::max(), &t->seed)) {
    return f;
  }
  if (auto e = tracking::validateConfig(*t)) {
    const std::string key = e->substr(0, e->find(':'));
    const int line = s.has(key) ? s.keyLine(key) : s.line();
    return yaml::Failure{line, "tracker." + *e};
  }
  return std::nullopt;
}

}  // namespace ssl::config::service_sections
