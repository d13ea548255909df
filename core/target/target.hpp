// TargetGeometry: the printed target (self-similarity ratio p, patterns, sheet) and its checks.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace ssl {

enum class PatternRole { kLarge, kSmall };

const char* toString(PatternRole role);

// One circular self-similar pattern: intensity s_p(rho / radius) about its centre.
struct Pattern {
  PatternRole role = PatternRole::kLarge;
  double radius_m = 0.0;
  // Centre in the target frame: origin at the centroid of the pattern centres, x right and
  // y down on the printed sheet, z into the sheet. Patterns lie in the plane z = 0.
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
};

// The paper sheet the patterns are printed on (white paper is the background the detector
// relies on: every pattern needs white around it).
struct Sheet {
  double width_m = 0.297;
  double height_m = 0.420;
  // Centre of the sheet in the target frame.
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
};

struct TargetGeometry {
  std::string name = "a3-default";
  // Self-similarity ratio in (0, 1): the pattern is p-similar and sqrt(p)-antisimilar.
  double p = 0.5;
  std::vector<Pattern> patterns;
  Sheet sheet;

  // The paper's geometry (paper-notes.md): one large R = 0.100 m and two small R = 0.050 m
  // patterns on an equilateral triangle of side 0.180 m, A3 portrait.
  static TargetGeometry defaultA3();
  // Long-range layout: the default scaled by 2 on A1 portrait, so the small patterns (which
  // limit full pose at range) stay >= 8 px twice as far away.
  static TargetGeometry longRangeA1();

  [[nodiscard]] const Pattern* largePattern() const;
  // Radius of the small patterns over the large one (0.5 for the default).
  [[nodiscard]] double smallToLargeRatio() const;
};

// Checks a target; returns a message naming the offending field (e.g.
// "patterns[1].radius_m: must be > 0, got -0.05") or nothing when the target is valid.
// Rules: p in (0, 1); exactly one large and two small patterns (what the pose solver
// uses); positive radii; no two patterns overlapping; every pattern inside the sheet.
std::optional<std::string> validateTarget(const TargetGeometry& target);

// The self-similar square wave s_p(x) = floor(2 (log_p x - floor(log_p x))) for x in (0, 1]:
// 0 (ink) on the outermost band, alternating inwards. Returns 1 for x <= 0 or x > 1
// (paper), which is what a renderer wants outside the pattern.
float selfSimilarWave(double x, double p);

}  // namespace ssl
