// CollisionSensor: KeyValue filter by key and node, threshold with hysteresis.
#include "hal/vehicle/collision_sensor.hpp"

#include <algorithm>
#include <cmath>

#include "hal/dronecan/msg/key_value.hpp"

namespace ssl::hal {

using dronecan::msg::KeyValue;

Status CollisionSensor::validate(const CollisionConfig& c) {
  if (c.key[0] == '\0') return Error{"collision.key: empty"};
  if (!(c.release_v < c.contact_v)) return Error{"collision: release_v must be below contact_v"};
  return {};
}

CollisionSensor::CollisionSensor(dronecan::DroneCanNode& node, const CollisionConfig& config)
    : config_(config), check_(config.check) {
  (void)node.subscribe(KeyValue::kType, *this);
}

std::string_view CollisionSensor::key() const {
  const auto end = std::find(config_.key.begin(), config_.key.end(), '\0');
  return {config_.key.data(), static_cast<std::size_t>(end - config_.key.begin())};
}

void CollisionSensor::onTransfer(const dronecan::RxTransfer& transfer) {
  KeyValue kv;
  if (!KeyValue::decode(transfer.payload, kv)) {
    ++counters_.decode_errors;
    return;
  }
  if (kv.keyView() != key()) {
    ++counters_.other_key;
    return;
  }
  if (config_.node_id != 0 && transfer.source_node_id != config_.node_id) {
    ++counters_.other_node;
    return;
  }
  if (!std::isfinite(kv.value)) {
    ++counters_.invalid;
    return;
  }
  voltage_v_ = kv.value;
  last_ns_ = transfer.t_ns;
  ++counters_.samples;
  check_.onReceived(transfer.t_ns);
  if (!contact_ && kv.value >= config_.contact_v) {
    contact_ = true;
    contact_since_ns_ = transfer.t_ns;
    ++counters_.contacts;
  } else if (contact_ && kv.value < config_.release_v) {
    contact_ = false;
  }
}

}  // namespace ssl::hal
