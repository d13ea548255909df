// NodeMonitor: one entry per node id, updated from each NodeStatus transfer.
#include "hal/dronecan/node_monitor.hpp"

namespace ssl::hal::dronecan {

void NodeMonitor::onTransfer(const RxTransfer& transfer) {
  if (transfer.data_type_id != msg::NodeStatus::kType.id || transfer.source_node_id == 0) return;
  msg::NodeStatus status;
  if (!msg::NodeStatus::decode(transfer.payload, status)) {
    ++decode_errors_;
    return;
  }
  Entry& e = nodes_[transfer.source_node_id & 0x7Fu];
  if (e.seen && status.uptime_sec < e.status.uptime_sec) ++e.restarts;
  e.seen = true;
  e.status = status;
  e.t_last_ns = transfer.t_ns;
}

bool NodeMonitor::isOnline(std::uint8_t node_id, std::int64_t now_ns) const {
  const Entry& e = nodes_[node_id & 0x7Fu];
  return e.seen && now_ns - e.t_last_ns <= msg::NodeStatus::kOfflineTimeoutNs;
}

}  // namespace ssl::hal::dronecan
