// Limits of the vehicle that several layers size their fixed arrays by (core/control's
// allocator, hal's Thrusters, the simulator's vehicle, the service's handoffs and telemetry).
// One definition, so that they cannot disagree.
#pragma once

namespace ssl {

// The most thrusters a vehicle may have: 8 covers the usual AUV and ROV layouts (BlueROV2
// Heavy has 8). The allocator's matrices and every per-thruster array are this size.
inline constexpr int kMaxThrusters = 8;

}  // namespace ssl
