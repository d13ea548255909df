// DepthSensor: pressure -> depth with the configured density and surface pressure.
#include "hal/vehicle/depth_sensor.hpp"

#include <cmath>
#include <limits>

#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/msg/static_temperature.hpp"

namespace ssl::hal {

using dronecan::msg::StaticPressure;
using dronecan::msg::StaticTemperature;

Status DepthSensor::validate(const DepthConfig& c) {
  if (!(c.water_density_kg_m3 >= 900.0 && c.water_density_kg_m3 <= 1100.0)) {
    return Error{"depth.water_density_kg_m3: not in 900..1100"};
  }
  if (!(c.surface_pressure_pa >= 50'000.0 && c.surface_pressure_pa <= 120'000.0)) {
    return Error{"depth.surface_pressure_pa: not in 50000..120000"};
  }
  if (!(c.gravity_m_s2 > 9.7 && c.gravity_m_s2 < 9.9)) return Error{"depth.gravity_m_s2: not ~9.8"};
  if (!(c.min_pressure_pa < c.max_pressure_pa)) return Error{"depth: min_pressure >= max_pressure"};
  return {};
}

DepthSensor::DepthSensor(dronecan::DroneCanNode& node, const DepthConfig& config)
    : config_(config),
      temperature_k_(std::numeric_limits<double>::quiet_NaN()),
      check_(config.check) {
  latest_.temperature_k = temperature_k_;
  (void)node.subscribe(StaticPressure::kType, *this);
  (void)node.subscribe(StaticTemperature::kType, *this);
}

bool DepthSensor::zeroAtLatest() {
  if (!hasSample()) return false;
  config_.surface_pressure_pa = latest_.pressure_pa;
  latest_.depth_m = 0.0;
  return true;
}

void DepthSensor::onTransfer(const dronecan::RxTransfer& transfer) {
  if (config_.node_id != 0 && transfer.source_node_id != config_.node_id) {
    ++counters_.other_node;
    return;
  }
  if (transfer.data_type_id == StaticTemperature::kType.id) {
    StaticTemperature t;
    if (!StaticTemperature::decode(transfer.payload, t)) {
      ++counters_.decode_errors;
      return;
    }
    if (std::isfinite(t.static_temperature_k) && t.static_temperature_k > 0.0f) {
      temperature_k_ = t.static_temperature_k;
      latest_.temperature_k = temperature_k_;
    }
    return;
  }
  if (transfer.data_type_id != StaticPressure::kType.id) return;
  StaticPressure p;
  if (!StaticPressure::decode(transfer.payload, p)) {
    ++counters_.decode_errors;
    return;
  }
  const double pa = p.static_pressure_pa;
  if (!std::isfinite(pa) || pa < config_.min_pressure_pa || pa > config_.max_pressure_pa) {
    ++counters_.invalid;
    return;
  }
  const double rho_g = config_.water_density_kg_m3 * config_.gravity_m_s2;
  latest_.t_ns = transfer.t_ns;
  latest_.pressure_pa = pa;
  latest_.depth_m = (pa - config_.surface_pressure_pa) / rho_g;
  const double var = p.static_pressure_variance_pa2;
  latest_.depth_variance_m2 = std::isfinite(var) && var >= 0.0 ? var / (rho_g * rho_g) : 0.0;
  latest_.temperature_k = temperature_k_;
  ++counters_.samples;
  check_.onReceived(transfer.t_ns);
}

}  // namespace ssl::hal
