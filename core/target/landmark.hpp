// Landmark: one detected self-similar pattern in an image.
#pragma once

#include <array>
#include <cstdint>

namespace ssl {

enum class LandmarkRole : std::uint8_t { kUnknown, kLarge, kSmall };

const char* toString(LandmarkRole role);

struct Landmark {
  // Sub-pixel centre, OpenCV convention ((0, 0) is the centre of the top-left pixel).
  float x = 0.0F;
  float y = 0.0F;
  // Contrast-normalised detector score in (0, 1]: mean over directions of
  // (A - B) / (A + B + noise floor) at the best window (match_params.hpp).
  float score = 0.0F;
  // Apparent outer radius in pixels from the radial profile (0 if it could not be measured).
  float radius_px = 0.0F;
  // The fitted outline ellipse: minor semi-axis (px, 0 if not measured) and the direction of
  // the major axis (rad in [0, pi), from +x towards +y). radius_px is the major semi-axis.
  float minor_px = 0.0F;
  float axis_angle_rad = 0.0F;
  // How well the radial profile matches the self-similar square wave at that radius
  // (median over rays of a correlation, in [-1, 1]).
  float profile_fit = 0.0F;
  // Window (taps) at which the score peaked.
  std::uint8_t window = 0;
  LandmarkRole role = LandmarkRole::kUnknown;
};

// Fixed-capacity list of landmarks: the detector never allocates per frame.
struct LandmarkList {
  static constexpr int kCapacity = 32;
  std::array<Landmark, kCapacity> items{};
  int count = 0;
  // Candidates dropped because the list was full (counted, never silently lost).
  int overflow = 0;

  [[nodiscard]] const Landmark* begin() const { return items.data(); }
  [[nodiscard]] const Landmark* end() const { return items.data() + count; }
  Landmark& operator[](int i) { return items[static_cast<std::size_t>(i)]; }
  const Landmark& operator[](int i) const { return items[static_cast<std::size_t>(i)]; }
  void clear() {
    count = 0;
    overflow = 0;
  }
  bool push(const Landmark& l) {
    if (count >= kCapacity) {
      ++overflow;
      return false;
    }
    items[static_cast<std::size_t>(count++)] = l;
    return true;
  }
};

}  // namespace ssl
