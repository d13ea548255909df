// telemetryOf: the telemetry row (TelemetryRecord) of one controller record.
#pragma once

#include <cstdint>

#include "service_messages.hpp"
#include "sim/sim_world.hpp"
#include "telemetry.hpp"

namespace ssl::auv_homing {

// The row of `record`, its time from t0_ns. `world` (hal: sim; else null) gives the true
// target position, sampled while the world may be stepping (for plots); without one the
// true_* columns are NaN, as are the target's when it is not tracked.
auv_homing::TelemetryRecord telemetryOf(const auv_homing::ControlRecord& record, std::int64_t t0_ns,
                                        const sim::SimWorld* world);

}  // namespace ssl::auv_homing
