// NodeMonitor: tracks the NodeStatus heartbeats of the other nodes (online, health, restarts).
#pragma once

#include <array>
#include <cstdint>

#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/node.hpp"

namespace ssl::hal::dronecan {

// Subscribe it to msg::NodeStatus::kType. A node is online while its last heartbeat is
// younger than the specification's OFFLINE_TIMEOUT (3 s).
class NodeMonitor final : public TransferHandler {
 public:
  struct Entry {
    bool seen = false;
    msg::NodeStatus status;
    std::int64_t t_last_ns = 0;
    std::uint32_t restarts = 0;  // uptime went backwards
  };

  void onTransfer(const RxTransfer& transfer) override;

  [[nodiscard]] bool isOnline(std::uint8_t node_id, std::int64_t now_ns) const;
  [[nodiscard]] const Entry& entry(std::uint8_t node_id) const { return nodes_[node_id & 0x7Fu]; }
  [[nodiscard]] std::uint64_t decodeErrors() const { return decode_errors_; }

 private:
  std::array<Entry, 128> nodes_{};
  std::uint64_t decode_errors_ = 0;
};

}  // namespace ssl::hal::dronecan
