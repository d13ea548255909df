// Wrench: a 6-DOF force/torque demand in the vehicle frame, and its axis names.
#pragma once

#include <Eigen/Core>

namespace ssl::control {

// Vehicle (body) frame: x forward, y right (starboard), z down; the SNAME / Fossen order
// [X Y Z K M N]: surge, sway and heave forces (N), roll, pitch and yaw torques (N m). Positive
// heave pushes the vehicle down (deeper); positive yaw torque turns it to the right (yaw
// increases, seen from above).
using Wrench = Eigen::Matrix<double, 6, 1>;

enum Axis : int { kSurge = 0, kSway = 1, kHeave = 2, kRoll = 3, kPitch = 4, kYaw = 5 };

inline constexpr int kAxes = 6;

// Lower-case axis name ("surge"...), for messages and telemetry headers.
[[nodiscard]] inline const char* axisName(int axis) noexcept {
  constexpr const char* kNames[kAxes] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  return axis >= 0 && axis < kAxes ? kNames[axis] : "?";
}

}  // namespace ssl::control
