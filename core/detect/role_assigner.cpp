// Role assignment from radii and spacing: exhaustive over the (few) landmarks of a frame.
#include "detect/role_assigner.hpp"

#include <cmath>
#include <limits>

namespace ssl::detect {
namespace {

struct Layout {
  double small_ratio;  // R_small / R_large
  double ls_dist;      // large-small centre distance / R_large (mean of the two)
  double ss_dist;      // small-small centre distance / R_large
};

Layout layoutOf(const TargetGeometry& t) {
  const Pattern* large = t.largePattern();
  const Pattern* s[2] = {nullptr, nullptr};
  int n = 0;
  for (const Pattern& p : t.patterns) {
    if (p.role == PatternRole::kSmall && n < 2) s[n++] = &p;
  }
  Layout l{0.5, 1.8, 1.8};
  if (large == nullptr || n < 2) return l;
  l.small_ratio = 0.5 * (s[0]->radius_m + s[1]->radius_m) / large->radius_m;
  l.ls_dist =
      0.5 *
      ((s[0]->centre_m - large->centre_m).norm() + (s[1]->centre_m - large->centre_m).norm()) /
      large->radius_m;
  l.ss_dist = (s[0]->centre_m - s[1]->centre_m).norm() / large->radius_m;
  return l;
}

double dist(const Landmark& a, const Landmark& b) {
  return std::hypot(double{a.x} - double{b.x}, double{a.y} - double{b.y});
}

// |log(measured / expected)| if within [1/tol, tol], else infinity.
double logCost(double measured, double expected, double tol, double max_above = 1e9) {
  if (!(measured > 0.0) || !(expected > 0.0)) return std::numeric_limits<double>::infinity();
  const double r = measured / expected;
  if (r > tol || r < 1.0 / tol || r > max_above) return std::numeric_limits<double>::infinity();
  return std::abs(std::log(r));
}

}  // namespace

void assignRoles(const TargetGeometry& target, LandmarkList& lm, const RoleTolerances& tol) {
  const Layout lay = layoutOf(target);
  const int n = lm.count;
  for (int i = 0; i < n; ++i) lm[i].role = LandmarkRole::kUnknown;
  const double inf = std::numeric_limits<double>::infinity();

  // Triples: large L, smalls S1 < S2.
  double best = inf;
  int bl = -1;
  int bs1 = -1;
  int bs2 = -1;
  for (int l = 0; l < n; ++l) {
    const double rl = double{lm[l].radius_px};
    if (!(rl > 0.0)) continue;
    for (int a = 0; a < n; ++a) {
      if (a == l) continue;
      for (int b = a + 1; b < n; ++b) {
        if (b == l) continue;
        const double c =
            logCost(double{lm[a].radius_px} / rl, lay.small_ratio, tol.radius_ratio) +
            logCost(double{lm[b].radius_px} / rl, lay.small_ratio, tol.radius_ratio) +
            logCost(dist(lm[l], lm[a]) / rl, lay.ls_dist, tol.distance_ratio, tol.distance_max) +
            logCost(dist(lm[l], lm[b]) / rl, lay.ls_dist, tol.distance_ratio, tol.distance_max) +
            logCost(dist(lm[a], lm[b]) / rl, lay.ss_dist, tol.distance_ratio, tol.distance_max);
        if (c < best) {
          best = c;
          bl = l;
          bs1 = a;
          bs2 = b;
        }
      }
    }
  }
  if (bl >= 0) {
    lm[bl].role = LandmarkRole::kLarge;
    lm[bs1].role = LandmarkRole::kSmall;
    lm[bs2].role = LandmarkRole::kSmall;
    return;
  }

  // Pairs: large-small (radius ratio tells them apart), else small-small (equal radii at the
  // small-small spacing; two large patterns cannot exist).
  int pl = -1;
  int ps = -1;
  bool both_small = false;
  best = inf;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (a == b || !(lm[a].radius_px > 0.0F)) continue;
      const double ra = double{lm[a].radius_px};
      const double c =
          logCost(double{lm[b].radius_px} / ra, lay.small_ratio, tol.radius_ratio) +
          logCost(dist(lm[a], lm[b]) / ra, lay.ls_dist, tol.distance_ratio, tol.distance_max);
      if (c < best) {
        best = c;
        pl = a;
        ps = b;
        both_small = false;
      }
      // Small-small: spacing in small radii is ss_dist / small_ratio.
      if (b > a) {
        const double cs = logCost(double{lm[b].radius_px} / ra, 1.0, tol.radius_ratio) +
                          logCost(dist(lm[a], lm[b]) / ra, lay.ss_dist / lay.small_ratio,
                                  tol.distance_ratio, tol.distance_max);
        // Prefer the large-small reading when both fit: it is the stronger hypothesis.
        if (cs + 0.5 < best) {
          best = cs + 0.5;
          pl = a;
          ps = b;
          both_small = true;
        }
      }
    }
  }
  if (pl >= 0) {
    lm[pl].role = both_small ? LandmarkRole::kSmall : LandmarkRole::kLarge;
    lm[ps].role = LandmarkRole::kSmall;
  }
}

}  // namespace ssl::detect
