// ThreadsSection: auv-homing.yaml's `threads:` (each thread's policy, mlockall, require_rt).
#pragma once

#include "auv_homing/thread_policy.hpp"

namespace ssl::config {

struct ThreadsSection {
  auv_homing::ThreadPolicy vision{"vision"};
  // Every helper thread's (vision.helper_threads).
  auv_homing::ThreadPolicy vision_helper{"vision_helper"};
  auv_homing::ThreadPolicy tracker{"tracker"};
  auv_homing::ThreadPolicy control{"control"};
  auv_homing::ThreadPolicy can{"can"};
  auv_homing::ThreadPolicy telemetry{"telemetry"};
  bool lock_memory = true;  // mlockall at start-up
  // true: refuse to start when a thread policy or mlockall cannot be applied; false: log
  // what could not be done and carry on (a desktop, unprivileged).
  bool require_rt = false;
};

}  // namespace ssl::config
