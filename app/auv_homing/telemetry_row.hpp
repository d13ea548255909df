// telemetryOf: the telemetry row (TelemetryRecord) of one controller record, for the service's
// telemetry file and the scenario runner's alike.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "service_messages.hpp"
#include "telemetry.hpp"

namespace ssl::auv_homing {

// The row of `record`, its time from t0_ns. The target's columns are NaN unless the tracker
// is tracking it, the latency's until one is measured; the true_* columns come from
// `true_target_body_m` (the simulator's truth, in the body frame), NaN without it.
TelemetryRecord telemetryOf(const ControlRecord& record, std::int64_t t0_ns,
                            const std::optional<Eigen::Vector3d>& true_target_body_m);

}  // namespace ssl::auv_homing
