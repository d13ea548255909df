// TrackStatus names.
#include "tracking/track_estimate.hpp"

namespace ssl::tracking {

const char* toString(TrackStatus status) {
  switch (status) {
    case TrackStatus::kNoTarget:
      return "no_target";
    case TrackStatus::kTentative:
      return "tentative";
    case TrackStatus::kTracking:
      return "tracking";
    case TrackStatus::kLost:
      return "lost";
  }
  return "?";
}

}  // namespace ssl::tracking
