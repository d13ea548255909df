// TargetIdentification: the latch on two supporting patterns and the small-patterns gate.
#include "control/target_identification.hpp"

#include <gtest/gtest.h>

#include <array>

namespace ssl::control {
namespace {

// The large pattern and two small ones, the small ones predicted in the image at radius_px.
std::array<PatternPrediction, 3> predicted(double small_radius_px, bool small_in_image = true) {
  return {PatternPrediction{false, true, 3.0 * small_radius_px},
          PatternPrediction{true, small_in_image, small_radius_px},
          PatternPrediction{true, small_in_image, small_radius_px}};
}

TEST(TargetIdentification, NotTrackingIsNeverAdmitted) {
  TargetIdentification id;
  EXPECT_FALSE(id.admit(false, 3, predicted(20.0)));
  EXPECT_FALSE(id.identified());  // support without tracking does not identify
}

TEST(TargetIdentification, LoneLandmarkWithTheSmallPatternsExpectedIsWithheld) {
  TargetIdentification id;
  EXPECT_FALSE(id.admit(true, 1, predicted(12.0)));
  EXPECT_FALSE(id.admit(true, 0, predicted(12.0)));
  EXPECT_FALSE(id.identified());
}

TEST(TargetIdentification, AdmittedWhileTheSmallPatternsCannotShow) {
  TargetIdentification id;
  EXPECT_TRUE(id.admit(true, 1, predicted(7.9)));          // too small to be detected
  EXPECT_TRUE(id.admit(true, 1, predicted(30.0, false)));  // out of the image
  // Only the small patterns count: a large one in view, however big, does not withhold.
  const std::array<PatternPrediction, 3> large_only{PatternPrediction{false, true, 100.0},
                                                    PatternPrediction{true, false, 30.0},
                                                    PatternPrediction{true, true, 2.0}};
  EXPECT_TRUE(id.admit(true, 1, large_only));
  EXPECT_TRUE(id.admit(true, 1, {}));  // no predictions at all
  EXPECT_FALSE(id.identified());
}

TEST(TargetIdentification, ThresholdIsInclusive) {
  TargetIdentification id(IdentificationConfig{true, 8.0});
  EXPECT_FALSE(id.admit(true, 1, predicted(8.0)));
  // One small pattern in view at the threshold is enough.
  std::array<PatternPrediction, 3> one = predicted(2.0);
  one[2].radius_px = 8.0;
  EXPECT_FALSE(id.admit(true, 1, one));
}

TEST(TargetIdentification, TwoSupportingPatternsLatchUntilTheTrackIsLost) {
  TargetIdentification id;
  EXPECT_FALSE(id.admit(true, 1, predicted(12.0)));
  EXPECT_TRUE(id.admit(true, 2, predicted(12.0)));
  EXPECT_TRUE(id.identified());
  // Identified: one pattern in later updates is enough.
  EXPECT_TRUE(id.admit(true, 1, predicted(12.0)));
  EXPECT_TRUE(id.admit(true, 0, predicted(12.0)));
  // Lost: the latch clears, and the next track must identify itself again.
  EXPECT_FALSE(id.admit(false, 0, predicted(12.0)));
  EXPECT_FALSE(id.identified());
  EXPECT_FALSE(id.admit(true, 1, predicted(12.0)));
  EXPECT_TRUE(id.admit(true, 3, predicted(12.0)));
}

TEST(TargetIdentification, DisabledAdmitsEveryTrack) {
  TargetIdentification id(IdentificationConfig{false, 8.0});
  EXPECT_TRUE(id.admit(true, 1, predicted(50.0)));
  EXPECT_FALSE(id.admit(false, 1, predicted(50.0)));
  // The latch still follows the track.
  EXPECT_TRUE(id.admit(true, 2, predicted(50.0)));
  EXPECT_TRUE(id.identified());
}

}  // namespace
}  // namespace ssl::control
