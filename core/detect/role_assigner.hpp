// Role assignment: which detected landmarks are the target's large and small patterns.
#pragma once

#include "target/landmark.hpp"
#include "target/target.hpp"

namespace ssl::detect {

// Tolerances for matching landmarks to the target layout. The apparent radii and distances
// shrink by up to cos(tilt) along one axis (the radius estimate is a median over rays, so it
// sits between the ellipse's axes); the defaults accept tilts up to ~60 degrees.
struct RoleTolerances {
  float radius_ratio = 1.6F;    // measured/expected radius ratio accepted in [1/x, x]
  float distance_ratio = 2.2F;  // measured/expected centre distance (in large radii), [1/x, x]
  float distance_max = 1.35F;   // but never more than this above the expected distance
};

// Looks for the best set of landmarks consistent with the target: a large pattern with two
// small ones (radius ratio and spacing from the geometry), else a large-small pair, else two
// small ones with the small-small spacing. Those get kLarge / kSmall; all others (and a lone
// landmark, whose role the image alone cannot tell) stay kUnknown.
void assignRoles(const TargetGeometry& target, LandmarkList& landmarks,
                 const RoleTolerances& tol = {});

}  // namespace ssl::detect
