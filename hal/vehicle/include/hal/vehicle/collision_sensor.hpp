// CollisionSensor: the frontal contact sensor's ADC voltage, from a DroneCAN debug.KeyValue.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "base/result.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/rx_check.hpp"

namespace ssl::hal {

// The ADC node broadcasts uavcan.protocol.debug.KeyValue (16370) with the key below and the
// voltage in volts as the value: a standard message any DroneCAN tool decodes, and with a
// key of up to 3 characters a single frame. Contact is declared above contact_v and
// released below release_v (hysteresis, so noise at the threshold does not chatter).
struct CollisionConfig {
  std::uint8_t node_id = 0;                // the ADC node; 0 accepts any node
  std::array<char, 8> key{'c', 'o', 'l'};  // NUL-padded; up to 8 characters
  float contact_v = 1.0f;
  float release_v = 0.8f;
  RxCheckConfig check{20'000'000, 100'000'000, 1.5};  // 50 Hz, 100 ms
};

struct CollisionCounters {
  std::uint64_t samples = 0;
  std::uint64_t decode_errors = 0;
  std::uint64_t invalid = 0;    // non-finite value
  std::uint64_t other_key = 0;  // KeyValue with another key (other debug traffic)
  std::uint64_t other_node = 0;
  std::uint64_t contacts = 0;  // contact onsets
};

class CollisionSensor final : public dronecan::TransferHandler {
 public:
  static Status validate(const CollisionConfig& config);

  CollisionSensor(dronecan::DroneCanNode& node, const CollisionConfig& config);

  [[nodiscard]] bool contact() const { return contact_; }
  [[nodiscard]] std::int64_t contactSinceNs() const { return contact_since_ns_; }
  [[nodiscard]] float voltage() const { return voltage_v_; }
  [[nodiscard]] std::int64_t lastNs() const { return last_ns_; }
  [[nodiscard]] const RxCheck& rxCheck() const { return check_; }
  [[nodiscard]] const CollisionCounters& counters() const { return counters_; }

  void onTransfer(const dronecan::RxTransfer& transfer) override;

 private:
  [[nodiscard]] std::string_view key() const;

  CollisionConfig config_;
  bool contact_ = false;
  std::int64_t contact_since_ns_ = 0;
  float voltage_v_ = 0.0f;
  std::int64_t last_ns_ = 0;
  RxCheck check_;
  CollisionCounters counters_;
};

}  // namespace ssl::hal
