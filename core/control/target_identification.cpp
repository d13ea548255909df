// TargetIdentification: the identification latch and the small-patterns-expected gate.
#include "control/target_identification.hpp"

namespace ssl::control {

bool TargetIdentification::admit(bool tracking, int num_supported,
                                 std::span<const PatternPrediction> patterns) noexcept {
  // Latched per track, cleared when it is lost.
  if (!tracking) {
    identified_ = false;
  } else if (num_supported >= 2) {
    identified_ = true;
  }
  if (!tracking || identified_ || !config_.enabled) return tracking;
  bool small_expected = false;
  for (const PatternPrediction& p : patterns) {
    small_expected =
        small_expected || (p.small && p.in_image && p.radius_px >= config_.min_small_radius_px);
  }
  return !small_expected;
}

}  // namespace ssl::control
