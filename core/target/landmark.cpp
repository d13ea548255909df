// Landmark helpers.
#include "target/landmark.hpp"

namespace ssl {

const char* toString(LandmarkRole role) {
  switch (role) {
    case LandmarkRole::kLarge:
      return "large";
    case LandmarkRole::kSmall:
      return "small";
    case LandmarkRole::kUnknown:
      break;
  }
  return "unknown";
}

}  // namespace ssl
