// TargetGeometry defaults and validation.
#include "target/target.hpp"

#include <cmath>
#include <sstream>

namespace ssl {

const char* toString(PatternRole role) {
  switch (role) {
    case PatternRole::kLarge:
      return "large";
    case PatternRole::kSmall:
      return "small";
  }
  return "unknown";
}

TargetGeometry TargetGeometry::defaultA3() {
  TargetGeometry t;
  t.name = "a3-default";
  t.p = 0.5;
  t.patterns = {
      {PatternRole::kLarge, 0.100, {0.0, -0.103923}},
      {PatternRole::kSmall, 0.050, {-0.090, 0.051962}},
      {PatternRole::kSmall, 0.050, {0.090, 0.051962}},
  };
  // Centre the sheet on the patterns' bounding box (y from -0.203923 to 0.101962).
  t.sheet = Sheet{0.297, 0.420, {0.0, -0.0509805}};
  return t;
}

TargetGeometry TargetGeometry::longRangeA1() {
  TargetGeometry t = defaultA3();
  t.name = "a1-long-range";
  for (Pattern& pat : t.patterns) {
    pat.radius_m *= 2.0;
    pat.centre_m *= 2.0;
  }
  t.sheet = Sheet{0.594, 0.841, t.sheet.centre_m * 2.0};
  return t;
}

const Pattern* TargetGeometry::largePattern() const {
  for (const Pattern& pat : patterns) {
    if (pat.role == PatternRole::kLarge) return &pat;
  }
  return nullptr;
}

double TargetGeometry::smallToLargeRatio() const {
  const Pattern* large = largePattern();
  for (const Pattern& pat : patterns) {
    if (pat.role == PatternRole::kSmall && large != nullptr) return pat.radius_m / large->radius_m;
  }
  return 1.0;
}

std::optional<std::string> validateTarget(const TargetGeometry& t) {
  std::ostringstream err;
  if (!(t.p > 0.0 && t.p < 1.0)) {
    err << "p: must be in (0, 1), got " << t.p;
    return err.str();
  }
  if (!(t.sheet.width_m > 0.0) || !std::isfinite(t.sheet.width_m)) {
    err << "sheet.width_m: must be > 0, got " << t.sheet.width_m;
    return err.str();
  }
  if (!(t.sheet.height_m > 0.0) || !std::isfinite(t.sheet.height_m)) {
    err << "sheet.height_m: must be > 0, got " << t.sheet.height_m;
    return err.str();
  }
  int large = 0;
  int small = 0;
  for (std::size_t i = 0; i < t.patterns.size(); ++i) {
    const Pattern& pat = t.patterns[i];
    if (!(pat.radius_m > 0.0) || !std::isfinite(pat.radius_m)) {
      err << "patterns[" << i << "].radius_m: must be > 0, got " << pat.radius_m;
      return err.str();
    }
    if (!pat.centre_m.allFinite()) {
      err << "patterns[" << i << "].centre_m: must be finite";
      return err.str();
    }
    (pat.role == PatternRole::kLarge ? large : small)++;
  }
  if (large != 1 || small != 2) {
    err << "patterns: need exactly one large and two small patterns, got " << large << " large and "
        << small << " small";
    return err.str();
  }
  const double half_w = t.sheet.width_m / 2.0;
  const double half_h = t.sheet.height_m / 2.0;
  for (std::size_t i = 0; i < t.patterns.size(); ++i) {
    const Pattern& pat = t.patterns[i];
    const Eigen::Vector2d rel = pat.centre_m - t.sheet.centre_m;
    if (std::abs(rel.x()) + pat.radius_m > half_w || std::abs(rel.y()) + pat.radius_m > half_h) {
      err << "patterns[" << i << "]: off the sheet (centre " << pat.centre_m.transpose()
          << " m, radius " << pat.radius_m << " m, sheet " << t.sheet.width_m << " x "
          << t.sheet.height_m << " m centred at " << t.sheet.centre_m.transpose() << ")";
      return err.str();
    }
    for (std::size_t j = 0; j < i; ++j) {
      const Pattern& other = t.patterns[j];
      const double d = (pat.centre_m - other.centre_m).norm();
      if (d < pat.radius_m + other.radius_m) {
        err << "patterns[" << i << "]: overlaps patterns[" << j << "] (centres " << d
            << " m apart, radii sum " << pat.radius_m + other.radius_m << " m)";
        return err.str();
      }
    }
  }
  return std::nullopt;
}

float selfSimilarWave(double x, double p) {
  if (x <= 0.0 || x > 1.0) return 1.0F;
  const double l = std::log(x) / std::log(p);
  return static_cast<float>(std::floor(2.0 * (l - std::floor(l))));
}

}  // namespace ssl
